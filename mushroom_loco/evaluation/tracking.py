"""Tracking metrics of a deployed policy (APEX, Table 2): velocity RMS error against the
command and base-height RMS error against the reference, measured with the action prior off.

``TrackingEvaluator`` runs the deterministic policy on its own batched env for a fixed number of
steps from fresh episodes. A world that falls stays down for the rest of the window: its velocity
error counts as if it stood still (the command's norm, as APEX's "motion imitation" rows that do
not move report the command itself), its height no longer counts, and its survival time is its
episode length.
"""

from __future__ import annotations

import numpy as np

from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.motion.reference import ReferenceMotion


class TrackingEvaluator:
    """Velocity / height tracking of a policy on ``env`` over ``n_steps`` control steps.

    Args:
        env (BatchedLocoEnv): the evaluation worlds (its generators advance with every evaluation,
            so a seeded run evaluates identically when repeated or resumed);
        n_steps (int, 500): steps per evaluation (10 s at 50 Hz);
        imitation_group (str, "imitation"): the reward group whose terms are reported per step;
        forward_metric (bool, False): also ``vel_x_rms``, the APEX authors' Table 2 error
            (``play.py``): the forward velocity against the command only, over the steps after
            ``skip_steps`` (a fallen world counts its whole command, as in ``vel_rms``);
        skip_steps (int, 0): the start-up steps ``vel_x_rms`` leaves out (the authors skip 100).
    """

    def __init__(
        self,
        env: BatchedLocoEnv,
        n_steps: int = 500,
        imitation_group: str = "imitation",
        forward_metric: bool = False,
        skip_steps: int = 0,
    ) -> None:
        if n_steps < 1:
            raise ValueError(f"TrackingEvaluator needs n_steps >= 1, got {n_steps}")
        if not 0 <= skip_steps < n_steps:
            raise ValueError(f"TrackingEvaluator needs 0 <= skip_steps < n_steps, got {skip_steps}")
        self.env, self.n_steps = env, int(n_steps)
        self.forward_metric, self.skip_steps = bool(forward_metric), int(skip_steps)
        core = env.core
        self.reference = next((h for h in core.hooks if isinstance(h, ReferenceMotion)), None)
        self.imitation_terms = tuple(core.reward.groups.get(imitation_group, {}))
        self._lin_vel = core._idx.lin_vel

    def __call__(self, agent) -> dict[str, float]:
        """Metrics of ``agent`` (its ``draw_action`` on (N, obs) batches, made deterministic here)."""
        env, core = self.env, self.env.core
        env.set_training_progress(action_prior_weight=0.0)  # deployment: no prior
        was_deterministic = agent.deterministic
        agent.deterministic = True
        obs, _ = env.reset()
        n = env.n_worlds
        alive = np.ones(n, dtype=bool)
        length = np.zeros(n, dtype=int)
        vel_sq, height_sq, n_height = 0.0, 0.0, 0
        forward_sq = 0.0
        speed_sum, command_sum = 0.0, 0.0
        terms = dict.fromkeys(self.imitation_terms, 0.0)
        steps_done = 0
        for _ in range(self.n_steps):
            steps_done += 1
            actions = np.asarray(agent.draw_action(obs)).reshape(n, -1)
            obs, _, absorbing, info = env.step(actions, mask=alive)
            command = core.goal[:, :2]
            view = core.view()  # one view of the step for every term below
            velocity = view.to_heading(core.qvel[:, self._lin_vel])[:, :2]
            error = np.where(alive, np.sum((velocity - command) ** 2, axis=1), np.sum(command**2, axis=1))
            vel_sq += error.sum()
            if steps_done > self.skip_steps:
                forward_sq += np.where(alive, (velocity[:, 0] - command[:, 0]) ** 2, command[:, 0] ** 2).sum()
            speed_sum += velocity[alive, 0].sum()
            command_sum += command[alive, 0].sum()
            if self.reference is not None:
                target = self.reference.base_height[self.reference.scored_frame]
                height = view.base_height  # above the ground under the base (terrain)
                height_sq += np.sum((height[alive] - target[alive]) ** 2)
                n_height += int(alive.sum())
            for name in terms:
                terms[name] += info[f"reward_{name}"][alive].sum()
            length += alive
            alive &= ~(absorbing | info["timeout"])
            if not alive.any():
                break
        vel_sq += (self.n_steps - steps_done) * np.sum(core.goal[:, :2] ** 2)  # all fell: stand still
        forward_sq += (self.n_steps - max(steps_done, self.skip_steps)) * np.sum(core.goal[:, 0] ** 2)
        agent.deterministic = was_deterministic
        steps = max(int(length.sum()), 1)
        metrics = {
            "vel_rms": float(np.sqrt(vel_sq / (n * self.n_steps))),
            "height_rms": float(np.sqrt(height_sq / n_height)) if n_height else float("nan"),
            "episode_length": float(length.mean()),
            "fall_rate": float(np.mean(length < self.n_steps)),
            "forward_speed": float(speed_sum / steps),
            "command_speed": float(command_sum / steps),
        }
        if self.forward_metric:
            metrics["vel_x_rms"] = float(np.sqrt(forward_sq / (n * (self.n_steps - self.skip_steps))))
        metrics.update({f"eval_{name}": float(value / steps) for name, value in terms.items()})
        return metrics

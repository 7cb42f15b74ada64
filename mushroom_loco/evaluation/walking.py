"""Does it walk? The thesis's R (eq. 5.1) beside what R cannot see.

R = Σ_t exp(−‖v* − v_t‖²) over at most 1000 steps; a robot that stays put on the straight task
still scores 1000·exp(−0.51²) ≈ 771, so R is reported with the forward speed along the goal
direction, the touchdown frequency per foot (rising edges of the foot contacts per second; the
MPC expert trots at ≈ 2.2) and the trunk height. ``WalkingEvaluator`` runs the deterministic
policy on its own batched env; a world counts until its first fall (then its R stops growing).
``gait_statistics`` gives the same numbers for a dataset's contacts, so policy and expert are
measured alike; ``gait.py`` adds duty factor, double steps and periodicity (and ``R_gait``).
"""

from __future__ import annotations

import numpy as np

from mushroom_loco.environments.core.batched import BatchedLocoEnv

MIN_AIR_TIME = 0.03  # s a foot must have been off the ground for its next contact to be a touchdown
# gait.gait_metrics
GAIT_KEYS = ("duty_factor", "double_step_fraction", "periodicity", "gait_period_s", "steps_per_stride")


def touchdowns_per_second(contacts: np.ndarray, dt: float, min_air_time: float = MIN_AIR_TIME) -> np.ndarray:
    """(n_feet,) touchdowns per second of (T, n_feet) contact flags: contacts that follow at least
    ``min_air_time`` in the air (⌈min_air_time / dt⌉ steps), so contact chatter — a foot that
    bounces off for one control step — is not counted as a step; a real double step is."""
    contacts = np.asarray(contacts, dtype=bool)
    if contacts.ndim != 2 or len(contacts) < 2:
        raise ValueError(f"expected (T >= 2, n_feet) contact flags, got shape {contacts.shape}")
    min_steps = max(1, int(np.ceil(min_air_time / dt - 1e-9)))
    air = np.zeros(contacts.shape[1], dtype=int)  # steps in the air so far
    touchdowns = np.zeros(contacts.shape[1], dtype=int)
    for row in contacts:
        touchdowns += row & (air >= min_steps)
        air = np.where(row, 0, air + 1)
    return touchdowns / (len(contacts) * dt)


def gait_statistics(dataset, contacts: np.ndarray | None = None) -> dict[str, object]:
    """Touchdown frequency per foot (mean over trajectories) and duty factor of a dataset, from its
    ``contacts`` or from ``contacts`` given (T, n_feet) for its rows (e.g. ``reference_contacts``)."""
    contacts_all = dataset.contacts if contacts is None else np.asarray(contacts, dtype=bool)
    if contacts_all is None:
        raise ValueError("the dataset stores no foot contacts; pass contacts=")
    rates, duty = [], []
    for part in dataset.trajectory_slices():
        contacts = contacts_all[part]
        rates.append(touchdowns_per_second(contacts, dataset.dt))
        duty.append(np.mean(contacts, axis=0))
    return {
        "touchdowns_per_s": np.mean(rates, axis=0).round(3).tolist(),
        "duty_factor": np.mean(duty, axis=0).round(3).tolist(),
    }


class WalkingEvaluator:
    """R, episode length, forward speed, touchdowns per foot and trunk height of a policy.

    Args:
        env (BatchedLocoEnv): the evaluation worlds (their generators advance with every call, so
            a seeded run evaluates identically when repeated or resumed);
        n_steps (int, 1000): steps per evaluation (the thesis's horizon);
        record_world (int, None): keep world ``record_world``'s foot heights and contacts of the
            last call in ``self.recording`` (for plots);
        deterministic (bool, True): evaluate the policy's mean; False samples its actions (the
            thesis evaluated and picked its agents on the stochastic policy);
        expert_touchdowns (float, None): the demonstrations' touchdowns per second per foot; given,
            the metrics add ``cadence_ratio`` and ``R_cadence`` (``gait.cadence_score``).
    """

    def __init__(
        self,
        env: BatchedLocoEnv,
        n_steps: int = 1000,
        record_world: int | None = None,
        deterministic: bool = True,
        expert_touchdowns: float | None = None,
    ) -> None:
        if n_steps < 2:
            raise ValueError(f"WalkingEvaluator needs n_steps >= 2, got {n_steps}")
        self.env, self.n_steps, self.record_world = env, int(n_steps), record_world
        self.deterministic = bool(deterministic)
        self.expert_touchdowns = expert_touchdowns
        core = env.core
        self._lin_vel, self._z = core._idx.lin_vel, core._z
        self._heading_goal = bool(getattr(core, "_heading_goal", False))
        self.recording: dict[str, np.ndarray] = {}

    def __call__(self, agent) -> dict[str, float]:
        """Metrics of ``agent`` (its ``draw_action`` on (N, obs) batches, deterministic or not as
        set here; the agent's own flag is restored afterwards)."""
        env, core = self.env, self.env.core
        was_deterministic = agent.deterministic
        agent.deterministic = self.deterministic
        obs, _ = env.reset()
        n = env.n_worlds
        alive = np.ones(n, dtype=bool)
        length = np.zeros(n, dtype=int)
        r_sum, speed_sum, height_sum = np.zeros(n), np.zeros(n), np.zeros(n)
        contacts = np.zeros((self.n_steps + 1, n, len(core.robot.feet)), dtype=bool)
        contacts[0] = core.view().foot_contacts
        heights = np.zeros((self.n_steps, n, len(core.robot.feet)))  # every world's feet, for the gait
        for t in range(self.n_steps):
            actions = np.asarray(agent.draw_action(obs)).reshape(n, -1)
            obs, _, absorbing, info = env.step(actions, mask=alive)
            view = core.view()
            direction = core.target_velocity / np.maximum(
                np.linalg.norm(core.target_velocity, axis=1, keepdims=True), 1e-9
            )
            velocity = core.qvel[:, self._lin_vel]
            # the goal's frame: the world (A1 directions) or the heading (velocity commands)
            velocity = (view.to_heading(velocity) if self._heading_goal else velocity)[:, :2]
            r_sum += np.where(alive, info["tracking_reward"], 0.0)
            speed_sum += np.where(alive, np.sum(velocity * direction, axis=1), 0.0)
            height_sum += np.where(alive, core.qpos[:, self._z], 0.0)
            contacts[t + 1] = view.foot_contacts & alive[:, None]
            heights[t] = view.site_positions(core.robot.feet)[..., 2]
            length += alive
            alive &= ~(absorbing | info["timeout"])
            if not alive.any():
                break
        agent.deterministic = was_deterministic
        steps = np.maximum(length, 1)
        rates = np.stack(
            [touchdowns_per_second(contacts[: length[i] + 1, i], core.dt) for i in range(n) if length[i] >= 1]
        )
        if self.record_world is not None:
            w = self.record_world
            self.recording = {
                "feet_z": heights[: length[w], w],
                "contacts": contacts[1 : length[w] + 1, w],
                "dt": np.asarray(core.dt),
            }
        from mushroom_loco.evaluation.gait import cadence_score, gait_metrics, gait_score, mean_gait_metrics

        metrics = {
            "R": float(r_sum.mean()),
            "R_min": float(r_sum.min()),
            "episode_length": float(length.mean()),
            "fall_rate": float(np.mean(length < self.n_steps)),
            "forward_speed": float(np.mean(speed_sum / steps)),
            "base_height": float(np.mean(height_sum / steps)),
            "touchdowns_per_s": float(rates.mean()),
        }
        metrics.update(
            {
                f"touchdowns_per_s_{foot.split('_')[0]}": float(r)
                for foot, r in zip(core.robot.feet, rates.mean(0))
            }
        )
        gaits = [
            gait_metrics(contacts[1 : length[i] + 1, i], heights[: length[i], i], core.dt)
            for i in range(n)
            if length[i] >= 2
        ]
        gait = mean_gait_metrics(gaits)
        metrics.update({key: gait[key] for key in GAIT_KEYS if key in gait})
        metrics["R_gait"] = gait_score(metrics["R"], gait) if gait else 0.0
        if getattr(self, "expert_touchdowns", None) is not None:  # evaluators pickled before: none
            metrics["cadence_ratio"], metrics["R_cadence"] = cadence_score(
                metrics["R_gait"], gait.get("touchdowns_per_s", float("nan")), self.expert_touchdowns
            )
        return metrics

"""The MAP study's metrics (Table 1 and section 4) of a deployed G1 policy against its
time-aligned reference: episode length, body-position error, pose (joint) error, root position and
velocity error, end-effector (feet and hands) error; for the steering task also the velocity and
heading errors against the command.

``MapEvaluator`` runs the deterministic policy on its own batched env from fresh episodes (RSI as in
training) for ``n_steps``. A world counts until its first fall (or pose-error termination); errors
are means over the steps the worlds were up. Body positions come from forward kinematics of every
body of the robot; the reference's are the clip's at each world's frame, moved to the world's
reference root (``ReferenceTracking``: the root xy anchored where the episode started).
"""

from __future__ import annotations

import mujoco
import numpy as np

from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.motion.tracking import ReferenceTracking

ERRORS = (
    "body_pos_error",
    "body_pos_error_local",
    "pose_error",
    "root_pos_error",
    "root_vel_error",
    "end_effector_error",
)


def body_positions(model: mujoco.MjModel, qpos: np.ndarray, body_ids: np.ndarray) -> np.ndarray:
    """(n, B, 3) world positions of ``body_ids`` for states ``qpos`` (n, nq), by forward kinematics."""
    data = mujoco.MjData(model)
    out = np.empty((len(qpos), len(body_ids), 3))
    for i, row in enumerate(qpos):
        data.qpos[:] = row
        mujoco.mj_kinematics(model, data)
        out[i] = data.xpos[body_ids]
    return out


class MapEvaluator:
    """MAP's tracking metrics of a policy on ``env`` (a ``UnitreeG1`` batched env) over ``n_steps``.

    Args:
        env (BatchedLocoEnv): the evaluation worlds; their wrist forces (if any) are the test forces;
        n_steps (int, 300): control steps (10 s at 30 Hz); MAP's Table 1 lengths run past 10 s, so
            longer windows are an option (the env's horizon is raised to match).
    """

    def __init__(self, env: BatchedLocoEnv, n_steps: int = 300) -> None:
        if n_steps < 1:
            raise ValueError(f"MapEvaluator needs n_steps >= 1, got {n_steps}")
        self.env, self.n_steps = env, int(n_steps)
        core = env.core
        core.horizon = max(core.horizon, self.n_steps)
        tracking = next((h for h in core.hooks if isinstance(h, ReferenceTracking)), None)
        if tracking is None:
            raise ValueError("MapEvaluator needs an env that tracks a reference (UnitreeG1 publishes one)")
        self.tracking = tracking
        model, robot = core.model, core.robot
        self._bodies = np.arange(1, model.nbody)  # every body but the world
        clip = tracking.reference.clip
        self._reference_bodies = body_positions(model, clip.qpos, self._bodies)
        names = [model.body(b).name for b in self._bodies]
        key = [names.index(b) for b in (*robot.foot_bodies, *robot.hand_bodies)]
        self._key = np.asarray(key)
        self._steering = "steering_velocity" in core.reward.weights

    def __call__(self, agent) -> dict[str, float]:
        """Metrics of ``agent`` (its ``draw_action`` on (N, obs) batches, made deterministic here)."""
        env, core, tracking = self.env, self.env.core, self.tracking
        was_deterministic = agent.deterministic
        agent.deterministic = True
        obs, _ = env.reset()
        n = env.n_worlds
        alive = np.ones(n, dtype=bool)
        length = np.zeros(n, dtype=int)
        sums = dict.fromkeys(ERRORS + ("velocity_error", "heading_error"), 0.0)
        names = tuple(core.model.body(b).name for b in self._bodies)
        idx = core._idx
        for _ in range(self.n_steps):
            actions = np.asarray(agent.draw_action(obs)).reshape(n, -1)
            obs, _, absorbing, info = env.step(actions, mask=alive)
            alive &= ~absorbing  # errors of the steps the worlds are up
            length += alive
            if alive.any():
                self._accumulate(sums, core.view(), names, idx, alive, tracking)
            alive &= ~info["timeout"]
            if not alive.any():
                break
        agent.deterministic = was_deterministic
        steps = max(int(length.sum()), 1)
        metrics = {name: float(sums[name] / steps) for name in ERRORS}
        metrics["episode_length"] = float(length.mean() * core.dt)  # s, as MAP's Table 1
        metrics["fall_rate"] = float(np.mean(length < self.n_steps))
        if self._steering:
            metrics["velocity_error"] = float(sums["velocity_error"] / steps)
            metrics["heading_error"] = float(sums["heading_error"] / steps)
        return metrics

    def _accumulate(self, sums, view, names, idx, alive, tracking) -> None:
        frame = tracking.reference.frame[alive]
        reference = self._reference_bodies[frame].copy()
        reference[..., :2] += tracking.offset[alive][:, None, :]
        robot = view.body_positions(names)[alive]
        root = view.qpos[alive][:, idx.base_pos]
        reference_root = tracking.root_position(frame, tracking.offset[alive])
        local = (reference - reference_root[:, None]) - (robot - root[:, None])
        sums["body_pos_error"] += np.linalg.norm(reference - robot, axis=-1).mean(axis=1).sum()
        sums["body_pos_error_local"] += np.linalg.norm(local, axis=-1).mean(axis=1).sum()
        sums["end_effector_error"] += np.linalg.norm(local[:, self._key], axis=-1).mean(axis=1).sum()
        joints = view.qpos[alive][:, idx.joint_pos]
        sums["pose_error"] += np.abs(tracking.joint_pos[frame] - joints).mean(axis=1).sum()
        sums["root_pos_error"] += np.linalg.norm(reference_root - root, axis=-1).sum()
        velocity = view.qvel[alive][:, idx.lin_vel]
        sums["root_vel_error"] += np.linalg.norm(tracking.lin_vel[frame] - velocity, axis=-1).sum()
        if self._steering:
            target = view.goal[alive, 2:3] * view.goal[alive, :2]
            sums["velocity_error"] += np.linalg.norm(velocity[:, :2] - target, axis=-1).sum()
            heading = view.rpy[alive, 2]
            wanted = np.arctan2(view.goal[alive, 1], view.goal[alive, 0])
            sums["heading_error"] += np.abs(np.angle(np.exp(1j * (heading - wanted)))).sum()

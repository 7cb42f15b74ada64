"""Initial-state distributions: where each episode starts.

``DefaultPose`` stands the robot at its spec pose; ``DatasetStates`` draws a state of a
demonstration from the first 45 % of a random trajectory (thesis, 4.3), so the
discriminator sees expert states from the first step and enough expert future remains.
Both can rotate the start about z by a random yaw (the ``8dir_any_yaw`` task).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal
from mushroom_loco.kinematics.layout import StateLayout
from mushroom_loco.rotations import quat_multiply, yaw_quaternion


@dataclass
class InitialState:
    qpos: np.ndarray
    qvel: np.ndarray
    goal: np.ndarray | None = None


def rotate_state_yaw(state: InitialState, layout: StateLayout, angle: float) -> InitialState:
    """Rotate a state about world z: base position and world-frame velocity turn, body-frame
    angular velocity and joints stay, the goal direction turns with the world."""
    c, s = np.cos(angle), np.sin(angle)
    rot = np.array([[c, -s], [s, c]])
    qpos, qvel = state.qpos.copy(), state.qvel.copy()
    qpos[layout.base_pos[:2]] = rot @ qpos[layout.base_pos[:2]]
    qpos[layout.base_quat] = quat_multiply(yaw_quaternion(angle), qpos[layout.base_quat])
    qvel[layout.base_lin_vel[:2]] = rot @ qvel[layout.base_lin_vel[:2]]
    goal = None if state.goal is None else DirectionSpeedGoal.rotate(state.goal, angle)
    return InitialState(qpos, qvel, goal)


class DefaultPose:
    """Standing at the spec's default pose, at rest; optional uniform random yaw."""

    def __init__(self, default_qpos: np.ndarray, nv: int, random_yaw: bool = False) -> None:
        self._qpos = np.asarray(default_qpos, dtype=float)
        self._nv = nv
        self.random_yaw = random_yaw

    def sample(self, rng: np.random.Generator, layout: StateLayout) -> InitialState:
        state = InitialState(self._qpos.copy(), np.zeros(self._nv))
        if self.random_yaw:
            state = rotate_state_yaw(state, layout, rng.uniform(-np.pi, np.pi))
        return state


class DatasetStates:
    """A state drawn from the first ``fraction`` of a random demonstration trajectory.

    ``dataset`` is a ``mushroom_loco.datasets.TrajectoryDataset`` of the env's robot; its goals
    (if stored, and ``with_goals``) become the episode's goal; without, the goal space draws one
    (a goal of the caller's asked from walking starts).
    """

    def __init__(
        self, dataset, fraction: float = 0.45, random_yaw: bool = False, with_goals: bool = True
    ) -> None:
        if not 0.0 < fraction <= 1.0:
            raise ValueError(f"fraction must be in (0, 1], got {fraction}")
        self.dataset = dataset
        self.fraction = fraction
        self.random_yaw = random_yaw
        self.with_goals = with_goals
        starts, ends = dataset.split_points[:-1], dataset.split_points[1:]
        self._starts = starts
        self._counts = np.maximum(1, np.floor((ends - starts) * fraction).astype(int))

    def sample(self, rng: np.random.Generator, layout: StateLayout) -> InitialState:
        traj = rng.integers(len(self._starts))
        row = self._starts[traj] + rng.integers(self._counts[traj])
        goals = self.dataset.goals if getattr(self, "with_goals", True) else None
        state = InitialState(
            self.dataset.qpos[row].copy(),
            self.dataset.qvel[row].copy(),
            None if goals is None else goals[row].copy(),
        )
        if self.random_yaw:
            state = rotate_state_yaw(state, layout, rng.uniform(-np.pi, np.pi))
        return state

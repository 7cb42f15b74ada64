"""The observation, assembled from named parts so that a dataset state turns into exactly
the vector the environment returns (``obs_from_state``), which is what discriminators see.

Parts (thesis, seed 002, eq. 4.1 plus the goal of eq. 4.3; x and y are left out so the gait
does not depend on where the robot is):
  base_height   base z in the world (1)
  base_rpy      roll, pitch, yaw of the base (3)
  joint_pos     hinge positions in spec order
  base_lin_vel  base linear velocity, world frame (MuJoCo's free-joint convention) (3)
  base_ang_vel  base angular velocity, body frame (MuJoCo's free-joint convention) (3)
  joint_vel     hinge velocities in spec order
  goal          the goal vector (e.g. cos θ, sin θ, speed)
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from mushroom_loco.environments.state import StateLayout, as_index, quat_to_rpy

PartFn = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]

DEFAULT_PARTS = ("base_height", "base_rpy", "joint_pos", "base_lin_vel", "base_ang_vel", "joint_vel", "goal")


class Observation:
    """Builds observations from (qpos, qvel, goal), batched over any leading dimensions."""

    def __init__(self, layout: StateLayout, goal_dim: int, parts: tuple[str, ...] = DEFAULT_PARTS) -> None:
        n_joints = len(layout.joint_pos)
        sizes = {
            "base_height": 1,
            "base_rpy": 3,
            "joint_pos": n_joints,
            "base_lin_vel": 3,
            "base_ang_vel": 3,
            "joint_vel": n_joints,
            "goal": goal_dim,
        }
        unknown = [p for p in parts if p not in sizes]
        if unknown:
            raise ValueError(f"unknown observation parts {unknown}; expected a subset of {sorted(sizes)}")
        self.parts = tuple(parts)
        self._layout = layout
        z, quat = as_index(layout.base_pos[2:3]), as_index(layout.base_quat)
        joint_pos, joint_vel = as_index(layout.joint_pos), as_index(layout.joint_vel)
        lin_vel, ang_vel = as_index(layout.base_lin_vel), as_index(layout.base_ang_vel)
        self._fns: dict[str, PartFn] = {
            "base_height": lambda q, v, g: q[..., z],
            "base_rpy": lambda q, v, g: quat_to_rpy(q[..., quat]),
            "joint_pos": lambda q, v, g: q[..., joint_pos],
            "base_lin_vel": lambda q, v, g: v[..., lin_vel],
            "base_ang_vel": lambda q, v, g: v[..., ang_vel],
            "joint_vel": lambda q, v, g: v[..., joint_vel],
            "goal": lambda q, v, g: g,
        }
        self.slices: dict[str, slice] = {}
        start = 0
        for part in self.parts:
            self.slices[part] = slice(start, start + sizes[part])
            start += sizes[part]
        self.dim = start
        self.goal_dim = goal_dim

    def __call__(self, qpos: np.ndarray, qvel: np.ndarray, goal: np.ndarray | None = None) -> np.ndarray:
        qpos = np.asarray(qpos, dtype=float)
        qvel = np.asarray(qvel, dtype=float)
        lead = qpos.shape[:-1]
        if qpos.shape[-1] != self._layout.nq or qvel.shape[:-1] != lead or qvel.shape[-1] != self._layout.nv:
            raise ValueError(
                f"expected qpos (..., {self._layout.nq}) and qvel (..., {self._layout.nv}) with the same "
                f"leading shape, got {qpos.shape} and {qvel.shape}"
            )
        if "goal" in self.slices:
            if goal is None:
                raise ValueError(f"this observation includes a goal of size {self.goal_dim}; pass goal=")
            goal = np.asarray(goal, dtype=float)
            if goal.shape != lead + (self.goal_dim,):
                goal = np.broadcast_to(goal, lead + (self.goal_dim,))
        out = np.empty(lead + (self.dim,))
        for part in self.parts:
            out[..., self.slices[part]] = self._fns[part](qpos, qvel, goal)
        return out

    def mask(self, parts: tuple[str, ...]) -> np.ndarray:
        """Boolean mask over the observation that keeps the named parts (for discriminators)."""
        keep = np.zeros(self.dim, dtype=bool)
        for part in parts:
            if part not in self.slices:
                raise ValueError(f"observation has no part {part!r}; it has {list(self.parts)}")
            keep[self.slices[part]] = True
        return keep

"""Where each robot quantity lives in ``qpos``/``qvel``, read from the compiled model by name
(quaternion maths: :mod:`mushroom_loco.rotations`)."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from mushroom_loco.robots import RobotSpec
from mushroom_loco.robots.spec import FREE_NQ, FREE_NV


@dataclass(frozen=True)
class StateLayout:
    """Index arrays into qpos/qvel: the free joint and the hinges in the spec's order."""

    base_pos: np.ndarray  # qpos indices of x, y, z
    base_quat: np.ndarray  # qpos indices of qw, qx, qy, qz
    base_lin_vel: np.ndarray  # qvel indices of the world-frame linear velocity
    base_ang_vel: np.ndarray  # qvel indices of the body-frame angular velocity
    joint_pos: np.ndarray  # qpos indices of the hinges
    joint_vel: np.ndarray  # qvel indices of the hinges
    nq: int
    nv: int

    @classmethod
    def from_model(cls, model: mujoco.MjModel, robot: RobotSpec) -> StateLayout:
        base = model.body(robot.base_body)
        free = model.jnt_type == mujoco.mjtJoint.mjJNT_FREE
        free_ids = [j for j in range(model.njnt) if free[j] and model.jnt_bodyid[j] == base.id]
        if len(free_ids) != 1:
            raise ValueError(
                f"model of {robot.name!r}: body {robot.base_body!r} needs exactly one free joint"
            )
        qadr, vadr = model.jnt_qposadr[free_ids[0]], model.jnt_dofadr[free_ids[0]]
        joints = [model.joint(name) for name in robot.joint_names]
        return cls(
            base_pos=np.arange(qadr, qadr + 3),
            base_quat=np.arange(qadr + 3, qadr + 7),
            base_lin_vel=np.arange(vadr, vadr + 3),
            base_ang_vel=np.arange(vadr + 3, vadr + 6),
            joint_pos=np.array([int(j.qposadr[0]) for j in joints]),
            joint_vel=np.array([int(j.dofadr[0]) for j in joints]),
            nq=model.nq,
            nv=model.nv,
        )

    @classmethod
    def floating_base(cls, n_joints: int) -> StateLayout:
        """The free joint first, then ``n_joints`` hinges in spec order: the dataset format's
        layout, and what :meth:`from_model` gives for a model of one floating-base robot."""
        return cls(
            base_pos=np.arange(0, 3),
            base_quat=np.arange(3, FREE_NQ),
            base_lin_vel=np.arange(0, 3),
            base_ang_vel=np.arange(3, FREE_NV),
            joint_pos=np.arange(FREE_NQ, FREE_NQ + n_joints),
            joint_vel=np.arange(FREE_NV, FREE_NV + n_joints),
            nq=FREE_NQ + n_joints,
            nv=FREE_NV + n_joints,
        )


def as_index(indices: np.ndarray) -> slice | np.ndarray:
    """A slice where the indices are contiguous (cheaper to index with), else the array."""
    indices = np.asarray(indices)
    if len(indices) and np.array_equal(indices, np.arange(indices[0], indices[0] + len(indices))):
        return slice(int(indices[0]), int(indices[0]) + len(indices))
    return indices

"""Where each robot quantity lives in ``qpos``/``qvel``, read from the compiled model by name,
and the quaternion maths every piece shares (MuJoCo order w, x, y, z)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from mushroom_loco.robots import RobotSpec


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


def quat_to_rpy(quat: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw (intrinsic z-y-x) of quaternions (..., 4) in w, x, y, z order.

    One implementation (scalar ``math``) for single states, batches and datasets alike, so a
    batched world, a single env and a dataset row give bit-identical observations; for one
    state per control step it is also ~10x cheaper than numpy ufuncs.
    """
    if quat.ndim == 1:
        return np.array(_rpy_scalar(*quat.tolist()))
    flat = quat.reshape(-1, 4).tolist()
    return np.array([_rpy_scalar(*q) for q in flat]).reshape(quat.shape[:-1] + (3,))


def _rpy_scalar(w: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(min(1.0, max(-1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def roll_pitch(quat: np.ndarray) -> tuple[float, float]:
    """Roll and pitch of one quaternion, as floats (the fall check's hot path)."""
    roll, pitch, _ = _rpy_scalar(*quat.tolist())
    return roll, pitch


def as_index(indices: np.ndarray) -> slice | np.ndarray:
    """A slice where the indices are contiguous (cheaper to index with), else the array."""
    indices = np.asarray(indices)
    if len(indices) and np.array_equal(indices, np.arange(indices[0], indices[0] + len(indices))):
        return slice(int(indices[0]), int(indices[0]) + len(indices))
    return indices


def quat_to_matrix(quat: np.ndarray) -> np.ndarray:
    """3×3 rotation matrix of a unit quaternion (w, x, y, z), via MuJoCo's own function."""
    out = np.zeros(9)
    mujoco.mju_quat2Mat(out, np.asarray(quat, dtype=float))
    return out.reshape(3, 3)

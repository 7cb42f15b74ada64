"""Every quaternion and rotation helper of the package, quaternions in MuJoCo's scalar-first
(w, x, y, z) order.

SciPy and PyBullet are scalar-last; :func:`wxyz_to_xyzw` / :func:`xyzw_to_wxyz` are the only
place the two conventions meet, so a forgotten reorder cannot hide elsewhere. Euler angles are
roll, pitch, yaw with R = R_z(yaw) R_y(pitch) R_x(roll) (extrinsic x-y-z = intrinsic z-y-x).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation


def wxyz_to_xyzw(q: np.ndarray) -> np.ndarray:
    """MuJoCo (w, x, y, z) -> SciPy/PyBullet (x, y, z, w), along the last axis."""
    return np.roll(np.asarray(q), -1, axis=-1)


def xyzw_to_wxyz(q: np.ndarray) -> np.ndarray:
    """SciPy/PyBullet (x, y, z, w) -> MuJoCo (w, x, y, z), along the last axis."""
    return np.roll(np.asarray(q), 1, axis=-1)


def quat_conjugate(q: np.ndarray) -> np.ndarray:
    """Conjugate (the inverse rotation of a unit quaternion), broadcasting."""
    return np.asarray(q) * np.array([1.0, -1.0, -1.0, -1.0])


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product ``a ⊗ b`` (rotation ``b`` first, then ``a``), broadcasting."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=-1,
    )


def quat_to_rotvec(q: np.ndarray) -> np.ndarray:
    """Rotation vector (axis * angle, angle in [0, pi]) of unit quaternions.

    Uses the shorter of the two equivalent rotations (q and -q), and a series expansion
    near zero angle so that tiny per-step rotations keep full precision.
    """
    q = np.asarray(q, dtype=np.float64)
    q = np.where(q[..., :1] < 0.0, -q, q)
    w = q[..., 0]
    v = q[..., 1:]
    s = np.linalg.norm(v, axis=-1)
    angle = 2.0 * np.arctan2(s, w)
    small = s < 1e-8
    # angle / s -> 2 / w as s -> 0 (w ~ 1 there, since the quaternion is unit).
    scale = np.where(small, 2.0 / np.where(small, w, 1.0), angle / np.where(small, 1.0, s))
    return v * scale[..., None]


def yaw_quaternion(angle: float) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation by ``angle`` about the world z axis."""
    return np.array([np.cos(angle / 2.0), 0.0, 0.0, np.sin(angle / 2.0)])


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


def quat_to_matrix(quat: np.ndarray, normalize: bool = False) -> np.ndarray:
    """3×3 rotation matrix of a quaternion (w, x, y, z), via MuJoCo's own function.

    normalize (bool, False): divide by the norm first (quaternions read from another simulator,
    which are unit only to its float precision); MuJoCo's function assumes a unit quaternion.
    """
    quat = np.asarray(quat, dtype=float)
    if normalize:
        quat = quat / np.linalg.norm(quat)
    out = np.zeros(9)
    mujoco.mju_quat2Mat(out, quat)
    return out.reshape(3, 3)


def rotation_matrix_z(angle: float) -> np.ndarray:
    """3×3 rotation by ``angle`` about the world z axis."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_to_matrix(rpy: np.ndarray) -> np.ndarray:
    """R = R_z(yaw) R_y(pitch) R_x(roll) (extrinsic x-y-z), the inverse of :func:`quat_to_rpy`."""
    return Rotation.from_euler("xyz", np.asarray(rpy, dtype=float)).as_matrix()

"""Conversions every importer needs: quaternions without sign flips, and velocities that agree with
the positions (central differences in our qvel convention)."""

from __future__ import annotations

import numpy as np

from mushroom_loco.datasets.format import DatasetError
from mushroom_loco.datasets.validation import finite_difference_velocity

# Below this norm a stored orientation is not a rounded unit quaternion but a missing one (zeros).
MIN_QUATERNION_NORM = 0.5


def continuous_quaternions(
    quat: np.ndarray, split_points: np.ndarray, name: str = "qpos.quaternion"
) -> np.ndarray:
    """Unit quaternions, w >= 0 on each trajectory's first row, then no sign flip from row to row.

    A row whose norm is not finite or below ``MIN_QUATERNION_NORM`` is a :class:`DatasetError` on
    ``name`` (the file's quaternion columns) giving the row, not NaNs found later.
    """
    norms = np.linalg.norm(quat, axis=1)
    bad = np.flatnonzero(~np.isfinite(norms) | (norms < MIN_QUATERNION_NORM))
    if bad.size:
        raise DatasetError(
            name,
            f"row {int(bad[0])} has a quaternion of norm {norms[bad[0]]:.3g}, expected a unit quaternion "
            f"({bad.size} rows off)",
        )
    quat = quat / norms[:, None]
    for a, b in zip(split_points[:-1], split_points[1:]):
        if quat[a, 0] < 0.0:
            quat[a] = -quat[a]
        for t in range(a + 1, b):
            if quat[t] @ quat[t - 1] < 0.0:
                quat[t] = -quat[t]
    return quat


def central_velocity(qpos: np.ndarray, split_points: np.ndarray, frequency: float) -> np.ndarray:
    """qvel of each trajectory as the mean of the steps before and after each row (one-sided at
    the ends): v_t = (d_{t-1,t} + d_{t,t+1}) / 2, d = :func:`finite_difference_velocity`.

    For the body-frame angular velocity both steps are expressed in frame t: the rotation vector
    of q_{t-1}^-1 q_t is unchanged by the rotation it describes, so frame t-1 and frame t agree.
    """
    qvel = np.empty((len(qpos), qpos.shape[1] - 1))
    for a, b in zip(split_points[:-1], split_points[1:]):
        steps = finite_difference_velocity(qpos[a:b], frequency)
        qvel[a] = steps[0]
        qvel[b - 1] = steps[-1]
        qvel[a + 1 : b - 1] = 0.5 * (steps[:-1] + steps[1:])
    return qvel

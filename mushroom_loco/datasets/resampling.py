"""Changing the sampling frequency of a dataset (e.g. 500 Hz simulation logs -> 100 Hz control).

Each trajectory is interpolated on its own, so nothing is smeared across a split point.
Cubic splines keep smooth signals accurate to O(dt^4); orientations use a rotation spline
so quaternions stay unit-norm and the interpolation follows the shortest path.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

from mushroom_loco.kinematics.layout import StateLayout, as_index
from mushroom_loco.robots.spec import FREE_NQ
from mushroom_loco.rotations import wxyz_to_xyzw, xyzw_to_wxyz

from .format import DatasetError, TrajectoryDataset
from .validation import validate

# Arrays interpolated with a cubic spline (qpos is handled apart for its quaternion).
_SPLINE_FIELDS = ("qvel", "actions", "goals", "feet_pos")


def resample(dataset: TrajectoryDataset, frequency: float) -> TrajectoryDataset:
    """Return a copy of ``dataset`` sampled at ``frequency`` Hz.

    Trajectory of n rows lasts ``(n - 1) / f_old`` seconds; the new samples are at
    ``k / frequency`` for every k whose time is within that duration (so the end is kept
    when it falls on the new grid). Contacts take the value of the nearest old sample.
    """
    validate(dataset, velocity_tolerance=None)
    f_new = float(frequency)
    if not (math.isfinite(f_new) and f_new > 0):
        raise DatasetError(
            "metadata.frequency", f"target frequency must be a positive number of Hz, got {frequency!r}"
        )
    f_old = dataset.frequency

    pieces: dict[str, list[np.ndarray]] = {name: [] for name in dataset.row_arrays()}
    lengths = []
    for sl in dataset.trajectory_slices():
        n = sl.stop - sl.start
        duration = (n - 1) / f_old
        # Index-based grid (not arange with a float step) so times are exact multiples of 1/f_new.
        n_new = int(math.floor(duration * f_new + 1e-6)) + 1
        t_new = np.minimum(np.arange(n_new) / f_new, duration)
        t_old = np.arange(n) / f_old
        for name, arr in dataset.row_arrays().items():
            pieces[name].append(_resample_field(name, arr[sl], t_old, t_new, f_old))
        lengths.append(n_new)

    metadata = dict(dataset.metadata)
    history = list(metadata.get("resampled_from", []))
    history.append({"frequency": f_old, "method": "cubic_spline"})
    metadata["resampled_from"] = history
    metadata["frequency"] = f_new
    arrays = {name: np.concatenate(chunks, axis=0) for name, chunks in pieces.items()}
    return TrajectoryDataset(
        split_points=np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64),
        metadata=metadata,
        action_mode=dataset.action_mode,
        **arrays,
    )


def _resample_field(
    name: str, values: np.ndarray, t_old: np.ndarray, t_new: np.ndarray, f_old: float
) -> np.ndarray:
    if len(t_old) == 1:  # a single sample has no duration: it stays a single sample
        return values.copy()
    if name == "contacts":
        nearest = np.clip(np.rint(t_new * f_old).astype(np.int64), 0, len(t_old) - 1)
        return values[nearest]
    if name == "qpos":
        return _resample_qpos(values, t_old, t_new)
    return _spline(values, t_old, t_new).astype(values.dtype, copy=False)


def _spline(values: np.ndarray, t_old: np.ndarray, t_new: np.ndarray) -> np.ndarray:
    return CubicSpline(t_old, values, axis=0)(t_new)


def _resample_qpos(qpos: np.ndarray, t_old: np.ndarray, t_new: np.ndarray) -> np.ndarray:
    layout = StateLayout.floating_base(qpos.shape[1] - FREE_NQ)
    pos, quat, joints = (as_index(i) for i in (layout.base_pos, layout.base_quat, layout.joint_pos))
    out = np.empty((len(t_new), qpos.shape[1]))
    out[:, pos] = _spline(qpos[:, pos], t_old, t_new)
    out[:, joints] = _spline(qpos[:, joints], t_old, t_new)
    out[:, quat] = interpolate_quaternions(qpos[:, quat], t_old, t_new)
    return out


def interpolate_quaternions(quats: np.ndarray, t_old: np.ndarray, t_new: np.ndarray) -> np.ndarray:
    """Unit (w, x, y, z) quaternions at ``t_new`` from a C2 rotation spline through ``quats``.

    The sign of each output follows the nearest input quaternion, so a series without
    sign flips stays without sign flips (q and -q are the same rotation).
    """
    spline = RotationSpline(t_old, Rotation.from_quat(wxyz_to_xyzw(quats)))
    out = xyzw_to_wxyz(spline(t_new).as_quat())
    out /= np.linalg.norm(out, axis=1, keepdims=True)
    nearest = np.clip(np.searchsorted(t_old, t_new), 0, len(t_old) - 1)
    flip = np.sum(out * quats[nearest], axis=1) < 0
    out[flip] *= -1.0
    return out

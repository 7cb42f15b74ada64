"""Checks that a :class:`TrajectoryDataset` follows the format and is physically plausible.

Shape and metadata checks catch mechanical mistakes; the velocity check catches the
silent ones (wrong frequency, wrong angular-velocity frame, rows out of order) by
comparing ``qvel`` with finite differences of ``qpos``.
"""

from __future__ import annotations

import json
import math
from typing import Any, Protocol

import numpy as np

from mushroom_loco.kinematics.layout import StateLayout, as_index
from mushroom_loco.robots.spec import FREE_NQ, FREE_NV
from mushroom_loco.rotations import quat_conjugate, quat_multiply, quat_to_rotvec

from .format import (
    ACTION_MODES,
    FORMAT_VERSION,
    REQUIRED_METADATA,
    DatasetError,
    TrajectoryDataset,
)

QUATERNION_NORM_TOLERANCE = 1e-5
VELOCITY_GROUPS = ("base linear", "base angular", "joints")
# Added to the RMS of the reference velocity so that a robot standing still does not divide by 0.
VELOCITY_FLOOR = 1e-3


class RobotLike(Protocol):
    """What validation needs from a robot spec (``mushroom_loco.robots.RobotSpec`` fits)."""

    name: str
    joint_names: tuple[str, ...]
    nq: int
    nv: int


def validate(
    dataset: TrajectoryDataset,
    robot: RobotLike | None = None,
    frequency: float | None = None,
    velocity_tolerance: float | None = 0.3,
) -> None:
    """Raise :class:`DatasetError` on the first problem found; return None if the dataset is valid.

    Args:
        robot: when given, robot name, joint names and nq/nv must match it.
        frequency: when given, the metadata frequency must equal it (Hz).
        velocity_tolerance: bound on the relative RMS mismatch between ``qvel`` and finite
            differences of ``qpos`` (see :func:`velocity_consistency`); None skips the check.
    """
    _check_arrays(dataset)
    _check_split_points(dataset.split_points, len(dataset))
    _check_metadata(dataset)
    _check_optional(dataset)
    if robot is not None:
        _check_robot(dataset, robot)
    if frequency is not None:
        expected = float(frequency)
        if not math.isclose(dataset.frequency, expected, rel_tol=1e-9):
            raise DatasetError(
                "metadata.frequency",
                f"dataset is sampled at {dataset.frequency} Hz but {expected} Hz was required; "
                f"resample it with mushroom_loco.datasets.resample(dataset, {expected})",
            )
    _check_finite(dataset)
    _check_quaternions(dataset.qpos, dataset.layout)
    if velocity_tolerance is not None:
        _check_velocities(dataset, float(velocity_tolerance))


# --- structure ---------------------------------------------------------------------------------


def _check_arrays(ds: TrajectoryDataset) -> None:
    for name in ("qpos", "qvel"):
        arr = getattr(ds, name)
        if not isinstance(arr, np.ndarray):
            raise DatasetError(name, f"expected a numpy array, got {type(arr).__name__}")
        if arr.dtype != np.float64:
            raise DatasetError(
                name, f"expected dtype float64, got {arr.dtype}; convert with .astype(np.float64)"
            )
        if arr.ndim != 2:
            raise DatasetError(name, f"expected a 2-d array (samples, dims), got shape {arr.shape}")
    n, nq = ds.qpos.shape
    if nq < FREE_NQ:
        raise DatasetError(
            "qpos",
            "expected shape (N, 7 + n_joints) (free joint x y z qw qx qy qz, then hinges), "
            f"got {ds.qpos.shape}",
        )
    n_joints = nq - FREE_NQ
    if n == 0:
        raise DatasetError("qpos", "dataset has no samples")
    if ds.qvel.shape[0] != n:
        raise DatasetError("qvel", f"expected {n} rows like qpos, got shape {ds.qvel.shape}")
    if ds.qvel.shape[1] != FREE_NV + n_joints:
        # qpos and qvel disagree on the joint count: the metadata joint list says which one is wrong.
        names = ds.metadata.get("joint_names") if isinstance(ds.metadata, dict) else None
        if isinstance(names, (list, tuple)) and ds.qvel.shape[1] == FREE_NV + len(names):
            raise DatasetError(
                "qpos",
                f"expected shape ({n}, {FREE_NQ + len(names)}) = (N, 7 + n_joints) for the {len(names)} "
                f"joints in metadata, got {ds.qpos.shape}",
            )
        raise DatasetError(
            "qvel",
            f"expected shape ({n}, {FREE_NV + n_joints}) = (N, 6 + n_joints) to match qpos {ds.qpos.shape}, "
            f"got {ds.qvel.shape}",
        )


def _check_split_points(split_points: Any, n: int) -> None:
    sp = split_points
    if not isinstance(sp, np.ndarray) or sp.ndim != 1 or not np.issubdtype(sp.dtype, np.integer):
        desc = f"{getattr(sp, 'dtype', type(sp).__name__)} {getattr(sp, 'shape', '')}"
        raise DatasetError("split_points", f"expected a 1-d int64 array, got {desc}")
    if sp.size < 2:
        raise DatasetError(
            "split_points", f"expected [0, ..., {n}] with at least 2 entries, got {sp.tolist()}"
        )
    if sp[0] != 0 or sp[-1] != n:
        raise DatasetError(
            "split_points",
            f"must start at 0 and end at the number of samples ({n}), got first={sp[0]} last={sp[-1]}",
        )
    bad = np.flatnonzero(np.diff(sp) <= 0)
    if bad.size:
        i = int(bad[0])
        raise DatasetError(
            "split_points",
            f"must be strictly increasing (no empty trajectories): entries {i} and {i + 1} "
            f"are {sp[i]} and {sp[i + 1]}",
        )


def _check_metadata(ds: TrajectoryDataset) -> None:
    md = ds.metadata
    if not isinstance(md, dict):
        raise DatasetError("metadata", f"expected a dict, got {type(md).__name__}")
    for key in REQUIRED_METADATA:
        if key not in md:
            raise DatasetError(f"metadata.{key}", f"required metadata key {key!r} is missing")
    version = md["format_version"]
    if isinstance(version, bool) or not isinstance(version, int) or version != FORMAT_VERSION:
        raise DatasetError(
            "metadata.format_version",
            f"this code reads format_version {FORMAT_VERSION}, got {version!r}",
        )
    for key in ("robot", "source"):
        if not isinstance(md[key], str) or not md[key]:
            raise DatasetError(f"metadata.{key}", f"expected a non-empty string, got {md[key]!r}")
    freq = md["frequency"]
    if isinstance(freq, bool) or not isinstance(freq, (int, float)) or not math.isfinite(freq) or freq <= 0:
        raise DatasetError("metadata.frequency", f"expected a positive number of Hz, got {freq!r}")
    names = md["joint_names"]
    if not isinstance(names, (list, tuple)) or not all(isinstance(x, str) for x in names):
        raise DatasetError("joint_names", f"metadata joint_names must be a list of str, got {names!r}")
    n_joints = ds.qpos.shape[1] - FREE_NQ
    if len(names) != n_joints:
        raise DatasetError(
            "joint_names",
            f"metadata lists {len(names)} joints but qpos has {n_joints} hinge columns (nq = 7 + n_joints)",
        )
    if len(set(names)) != len(names):
        raise DatasetError("joint_names", f"joint names must be unique, got {list(names)}")
    goal_names = md.get("goal_names")
    if goal_names is not None and (
        not isinstance(goal_names, (list, tuple)) or not all(isinstance(x, str) for x in goal_names)
    ):
        raise DatasetError("metadata.goal_names", f"expected a list of str, got {goal_names!r}")
    if "generator" in md and not isinstance(md["generator"], dict):
        raise DatasetError(
            "metadata.generator", f"expected a dict of settings, got {type(md['generator']).__name__}"
        )
    try:
        json.dumps(md, allow_nan=False)
    except (TypeError, ValueError) as err:
        raise DatasetError(
            "metadata",
            f"must be JSON-serializable to be saved ({err}); use plain int/float/str/list/dict "
            "(numpy scalars: call .item())",
        ) from None


def _check_optional(ds: TrajectoryDataset) -> None:
    n = len(ds)
    expected_ndim = {"actions": 2, "goals": 2, "feet_pos": 3, "contacts": 2}
    for name, ndim in expected_ndim.items():
        arr = getattr(ds, name)
        if arr is None:
            continue
        if not isinstance(arr, np.ndarray):
            raise DatasetError(name, f"expected a numpy array or None, got {type(arr).__name__}")
        if arr.ndim != ndim or arr.shape[0] != n:
            raise DatasetError(
                name, f"expected a {ndim}-d array with {n} rows (one per sample), got {arr.shape}"
            )
        if name == "contacts":
            if arr.dtype != np.bool_:
                raise DatasetError(name, f"expected dtype bool (in contact or not), got {arr.dtype}")
        elif not np.issubdtype(arr.dtype, np.floating):
            raise DatasetError(name, f"expected a floating dtype, got {arr.dtype}")
    if ds.feet_pos is not None and ds.feet_pos.shape[2] != 3:
        raise DatasetError(
            "feet_pos", f"expected shape (N, n_feet, 3) in world frame, got {ds.feet_pos.shape}"
        )
    if ds.feet_pos is not None and ds.contacts is not None and ds.feet_pos.shape[1] != ds.contacts.shape[1]:
        raise DatasetError(
            "contacts",
            f"has {ds.contacts.shape[1]} feet but feet_pos has {ds.feet_pos.shape[1]}",
        )
    if ds.action_mode is not None:
        if ds.action_mode not in ACTION_MODES:
            raise DatasetError("action_mode", f"expected one of {ACTION_MODES}, got {ds.action_mode!r}")
        if ds.actions is None:
            raise DatasetError(
                "action_mode", "action_mode is set but there are no actions; drop one or add the other"
            )
    goal_names = ds.metadata.get("goal_names")
    if goal_names is not None and ds.goals is not None and len(goal_names) != ds.goals.shape[1]:
        raise DatasetError(
            "metadata.goal_names",
            f"lists {len(goal_names)} names but goals has {ds.goals.shape[1]} columns",
        )


def _check_robot(ds: TrajectoryDataset, robot: RobotLike) -> None:
    if ds.robot != robot.name:
        raise DatasetError(
            "metadata.robot",
            f"dataset was recorded for robot {ds.robot!r} but robot {robot.name!r} was required",
        )
    expected = tuple(robot.joint_names)
    got = ds.joint_names
    if got != expected:
        if len(got) != len(expected):
            detail = f"{len(got)} joints instead of {len(expected)}"
        else:
            i = next(k for k, (a, b) in enumerate(zip(got, expected, strict=True)) if a != b)
            detail = f"first difference at column {i}: {got[i]!r} instead of {expected[i]!r}"
            if set(got) == set(expected):
                detail += " (same joints in another order: reorder the qpos/qvel columns to the spec's order)"
        raise DatasetError("joint_names", f"joint names differ from robot {robot.name!r}: {detail}")
    if ds.qpos.shape[1] != robot.nq:
        raise DatasetError(
            "qpos", f"robot {robot.name!r} has nq={robot.nq}, qpos has {ds.qpos.shape[1]} columns"
        )
    if ds.qvel.shape[1] != robot.nv:
        raise DatasetError(
            "qvel", f"robot {robot.name!r} has nv={robot.nv}, qvel has {ds.qvel.shape[1]} columns"
        )


def _check_finite(ds: TrajectoryDataset) -> None:
    for name, arr in ds.row_arrays().items():
        if not np.issubdtype(arr.dtype, np.floating):
            continue
        bad = ~np.isfinite(arr)
        if bad.any():
            row = int(np.argwhere(bad)[0][0])
            raise DatasetError(
                name,
                f"{int(bad.sum())} NaN/inf values (first at row {row}); the simulation probably "
                "diverged there: cut the trajectory before it",
            )


def _check_quaternions(qpos: np.ndarray, layout: StateLayout) -> None:
    norms = np.linalg.norm(qpos[:, as_index(layout.base_quat)], axis=1)
    bad = np.abs(norms - 1.0) > QUATERNION_NORM_TOLERANCE
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise DatasetError(
            "qpos",
            f"base quaternion (columns 3:7, w x y z) not unit norm at {int(bad.sum())} rows "
            f"(row {row}: norm {norms[row]:.6g}); "
            "normalize with q / np.linalg.norm(q, axis=1, keepdims=True)",
        )


# --- velocity consistency ----------------------------------------------------------------------


def finite_difference_velocity(qpos: np.ndarray, frequency: float) -> np.ndarray:
    """Velocities between consecutive rows of one trajectory, in qvel's convention, shape (n - 1, nv).

    Base linear: world-frame position difference; base angular: body-frame rotation vector
    of ``q_t^-1 ⊗ q_t+1`` (MuJoCo's free-joint convention); joints: plain difference.
    """
    qpos = np.asarray(qpos, dtype=np.float64)
    layout = StateLayout.floating_base(qpos.shape[1] - FREE_NQ)
    pos, quat, joints = (as_index(i) for i in (layout.base_pos, layout.base_quat, layout.joint_pos))
    fd = np.empty((max(len(qpos) - 1, 0), layout.nv))
    fd[:, as_index(layout.base_lin_vel)] = np.diff(qpos[:, pos], axis=0)
    fd[:, as_index(layout.base_ang_vel)] = quat_to_rotvec(
        quat_multiply(quat_conjugate(qpos[:-1, quat]), qpos[1:, quat])
    )
    fd[:, as_index(layout.joint_vel)] = np.diff(qpos[:, joints], axis=0)
    return fd * float(frequency)


def _velocity_groups(layout: StateLayout) -> dict[str, np.ndarray]:
    """qvel indices of each group whose consistency is checked apart."""
    return {
        "base linear": layout.base_lin_vel,
        "base angular": layout.base_ang_vel,
        "joints": layout.joint_vel,
    }


def _velocity_errors(ds: TrajectoryDataset) -> list[tuple[int, str, float, float]]:
    """(trajectory, group, relative RMS error, best-fit scale fd ≈ scale * v_mid) for each checkable pair."""
    qpos, qvel = ds.qpos, ds.qvel
    # All consecutive pairs at once; pairs that straddle a split point are dropped.
    fd_all = finite_difference_velocity(qpos, ds.frequency)
    vmid_all = 0.5 * (qvel[:-1] + qvel[1:])
    out = []
    sp = ds.split_points
    for i in range(ds.n_trajectories):
        start, stop = int(sp[i]), int(sp[i + 1])
        if stop - start < 3:
            continue
        fd, vmid = fd_all[start : stop - 1], vmid_all[start : stop - 1]
        for group, indices in _velocity_groups(ds.layout).items():
            if not len(indices):
                continue
            cols = as_index(indices)
            e = fd[:, cols] - vmid[:, cols]
            v = vmid[:, cols]
            ref = math.sqrt(float(np.mean(v * v)))
            err = math.sqrt(float(np.mean(e * e))) / (ref + VELOCITY_FLOOR)
            vv = float(np.sum(v * v))
            scale = float(np.sum(fd[:, cols] * v)) / vv if vv > 0 else float("nan")
            out.append((i, group, err, scale))
    return out


def velocity_consistency(dataset: TrajectoryDataset) -> dict[str, float]:
    """Worst relative RMS error per velocity group over all trajectories of >= 3 rows.

    error = ||fd - v_mid||_rms / (||v_mid||_rms + 1e-3), with fd the finite difference of
    qpos between rows t, t+1 times the frequency and v_mid = (qvel[t] + qvel[t+1]) / 2.
    The midpoint makes the check second-order accurate, so clean data scores ~ (w dt)^2.
    """
    worst = {group: 0.0 for group in VELOCITY_GROUPS}
    for _, group, err, _ in _velocity_errors(dataset):
        worst[group] = max(worst[group], err)
    return worst


def _check_velocities(ds: TrajectoryDataset, tolerance: float) -> None:
    if not tolerance > 0:
        raise ValueError(f"velocity_tolerance must be > 0 or None, got {tolerance}")
    for traj, group, err, scale in _velocity_errors(ds):
        if err < tolerance:
            continue
        hints = [
            "the frequency in metadata may be wrong (a physics step of 1 ms with a clock of 2 ms doubles it)",
        ]
        if group == "base angular":
            hints.append(
                "qvel[3:6] must be the BODY-frame angular velocity and quaternions scalar-first (w x y z)"
            )
        if group == "base linear":
            hints.append("qvel[0:3] must be the WORLD-frame linear velocity")
        hints.append("trajectories may be glued together without a split point, or rows out of order")
        raise DatasetError(
            "qvel",
            f"{group} velocity of trajectory {traj} disagrees with finite differences of qpos: relative RMS "
            f"error {err:.3g} >= tolerance {tolerance:g} (finite differences ≈ {scale:.3g} × qvel). "
            "Possible causes: " + "; ".join(hints) + ".",
        )

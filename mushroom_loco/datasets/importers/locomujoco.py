"""Importer of LocoMuJoCo v0.4 A1 trajectories (NPZ of named 1-D arrays) into a :class:`TrajectoryDataset`.

LocoMuJoCo: Al-Hafez et al., "LocoMuJoCo: A Comprehensive Imitation Learning Benchmark for
Locomotion" (2023); robfiras/loco-mujoco, MIT. Its "UnitreeA1.simple.real" mini dataset
(``loco_mujoco/datasets/quadrupeds/real/mini_datasets/walk_straight.npz``) holds MPC walks of the
A1 at 500 Hz (the thesis's expert data; tests/data/locomujoco_a1_walk_straight.npz).

Layout: one float64 array per joint, ``q_<joint>`` (position) and ``dq_<joint>`` (velocity), one
entry per sample, plus ``split_points`` (trajectory boundaries) and the goal ``dir_arrow`` (N, 9) /
``goal_speed`` (N,). Keys our robot lacks are ignored, as LocoMuJoCo's loader does. The root is not
a free joint but, in ``unitree_a1_torque.xml``, a trunk body at (0, 0, 0.43) carrying in this order

- slides ``trunk_tx``, ``trunk_ty``, ``trunk_tz`` along world x, y, z (the body has no rotation), so
  the trunk origin is (tx, ty, **0.43 + tz**): tz is an offset from the XML height, not a height
  (the file's tz of -0.18 ... -0.16 is a trunk at 0.25 ... 0.27 m);
- hinges ``trunk_list`` (x), ``trunk_tilt`` (y), ``trunk_rotation`` (z), each about the axis already
  turned by the ones before it: R = R_x(list) R_y(tilt) R_z(rotation), intrinsic x-y-z. (An earlier
  revision of the XML had rotation first; on walk_straight.npz the two orders differ by < 1e-4 rad.)

Leg joints are named as ours (``FR_hip_joint`` ...) with the same axes; the file stores them FR,
FL, RR, RL like our spec, but they are matched by name. The file's ``dq`` are the simulator's:
dq[t] = (q[t] - q[t-1]) · 500 (semi-implicit Euler; to 1e-14 for slides and leg joints, 0.1-0.3 %
for the root hinges), half a sample behind q[t]. qvel is therefore recomputed as central
differences of qpos (world linear, body angular, joints); the file's dq only serve to check the
sampling rate. The goal becomes ``goals`` = (cos θ, sin θ, speed) (``DirectionSpeedGoal``'s
layout), θ the heading of the arrow's axis (column 3 of the row-major ``dir_arrow``, as the
revision of LocoMuJoCo's ``mat2angle_xy`` that multiplies by a permutation does): 0 for
walk_straight.npz, whose trunk walks along +x, at the nominal ``goal_speed`` 0.51 m/s (the MPC
walks at 0.2). ``feet_pos`` is the forward kinematics of our model (the file has no feet).
"""

from __future__ import annotations

import math
import os
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from mushroom_loco.datasets.format import FORMAT_VERSION, DatasetError, TrajectoryDataset
from mushroom_loco.datasets.importers.amp_for_hardware import resolve_robot
from mushroom_loco.datasets.importers.motion_math import central_velocity, continuous_quaternions
from mushroom_loco.datasets.resampling import resample
from mushroom_loco.datasets.validation import validate
from mushroom_loco.environments.state import StateLayout
from mushroom_loco.environments.view import StateView
from mushroom_loco.robots import RobotSpec
from mushroom_loco.rotations import xyzw_to_wxyz

FREQUENCY = 500.0  # Hz: traj_data_freq of LocoMuJoCo's "real" datasets
GOAL_NAMES = (
    "cos_direction",
    "sin_direction",
    "speed",
)  # mushroom_loco.environments.goals.DirectionSpeedGoal
RATE_TOLERANCE = 0.1  # |best-fit dq / (Δq · source_frequency) - 1|; measured 1e-14 on walk_straight.npz
GROUND_TOLERANCE = 0.02  # m: median height of the lowest foot centre above the foot radius


@dataclass(frozen=True)
class LocoMujocoRoot:
    """How one LocoMuJoCo model moves its base: three world slides, then three hinges in chain order."""

    slides: tuple[str, str, str]  # along world x, y, z
    hinges: tuple[str, str, str]  # in the XML's (kinematic chain) order
    hinge_axes: str  # SciPy intrinsic sequence of the hinges' axes, e.g. "XYZ"
    body_height: float  # z of the root body in the XML: where the z slide is zero
    xml: str  # the model file, for messages


ROOTS: dict[str, LocoMujocoRoot] = {
    "a1": LocoMujocoRoot(
        slides=("trunk_tx", "trunk_ty", "trunk_tz"),
        hinges=("trunk_list", "trunk_tilt", "trunk_rotation"),
        hinge_axes="XYZ",
        body_height=0.43,
        xml="loco_mujoco/environments/data/quadrupeds/unitree_a1_torque.xml",
    ),
}
"""LocoMuJoCo root of each of our robots that has a LocoMuJoCo model."""
LOCOMUJOCO_A1_TRUNK_HEIGHT = ROOTS["a1"].body_height


def read_locomujoco_npz(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Every array of the file, read without pickle; an unreadable file is a :class:`DatasetError`."""
    path = Path(path)
    try:
        archive = np.load(path, allow_pickle=False)
    except (zipfile.BadZipFile, ValueError, OSError, EOFError) as err:
        raise DatasetError("file", f"{path} is not a readable .npz archive ({err})") from None
    if not isinstance(archive, np.lib.npyio.NpzFile):
        raise DatasetError("file", f"{path} holds a single array, expected an .npz of named arrays")
    out = {}
    with archive:
        for key in archive.files:
            try:
                out[key] = archive[key]
            except ValueError as err:
                raise DatasetError(key, f"{path}: cannot read {key!r} without pickle ({err})") from None
            except (zipfile.BadZipFile, zlib.error, OSError, EOFError) as err:
                raise DatasetError("file", f"{path} is corrupt: cannot read {key!r} ({err})") from None
    return out


def load_locomujoco_npz(
    path: str | os.PathLike[str],
    robot: str | RobotSpec = "a1",
    frequency: float | None = None,
    source_frequency: float = FREQUENCY,
    source: str | None = None,
) -> TrajectoryDataset:
    """Read a LocoMuJoCo trajectory file as a validated dataset (see the module docstring).

    Args:
        path (path-like): the ``.npz`` file.
        robot (str or RobotSpec, "a1"): one of ``ROOTS``; its joints are read as ``q_<name>``.
        frequency (float, None): resample to this rate (Hz); None keeps ``source_frequency``.
        source_frequency (float, 500): the file's rate; checked against its dq.
        source (str, None): ``metadata["source"]``; None names the file and its licence.
    """
    path = Path(path)
    spec = resolve_robot(robot)
    if spec.name not in ROOTS:
        raise DatasetError(
            "robot", f"no LocoMuJoCo root layout for robot {spec.name!r}; known: {', '.join(ROOTS)}"
        )
    root = ROOTS[spec.name]
    raw = read_locomujoco_npz(path)
    names = root.slides + root.hinges + tuple(spec.joint_names)
    q, dq = _joint_arrays(raw, names, spec, path)
    n = len(q[names[0]])
    split_points = _split_points(raw, n, path)
    dq_scale = _check_rate(q, dq, root.slides + tuple(spec.joint_names), split_points, source_frequency, path)

    base_pos = np.stack([q[root.slides[0]], q[root.slides[1]], root.body_height + q[root.slides[2]]], axis=1)
    angles = np.stack([q[name] for name in root.hinges], axis=1)
    quat = xyzw_to_wxyz(Rotation.from_euler(root.hinge_axes, angles).as_quat())
    qpos = np.concatenate(
        [
            base_pos,
            continuous_quaternions(quat, split_points),
            np.stack([q[j] for j in spec.joint_names], 1),
        ],
        axis=1,
    )
    qvel = central_velocity(qpos, split_points, source_frequency)
    model = mujoco.MjModel.from_xml_path(str(spec.mjcf_path))
    view = StateView(StateLayout.from_model(model, spec), spec, model, qpos, qvel)
    feet_pos = view.site_positions(spec.feet).copy()
    plausibility = _check_plausible(qpos, feet_pos, spec, root, path)

    goals = _goals(raw, n, path)
    metadata = {
        "format_version": FORMAT_VERSION,
        "robot": spec.name,
        "joint_names": list(spec.joint_names),
        "frequency": float(source_frequency),
        "source": source or f"LocoMuJoCo v0.4 (robfiras/loco-mujoco) {path.name}, MIT",
        "locomujoco": {
            "file": path.name,
            "root_joints": list(root.slides + root.hinges),
            "hinge_axes": root.hinge_axes,
            "trunk_height_offset": root.body_height,
            "dq_scale": dq_scale,
            "ignored_keys": sorted(
                set(raw) - {f"{p}_{name}" for name in names for p in ("q", "dq")} - _EXTRAS
            ),
            **plausibility,
        },
    }
    if goals is not None:
        metadata["goal_names"] = list(GOAL_NAMES)
    dataset = TrajectoryDataset(
        qpos=qpos, qvel=qvel, split_points=split_points, goals=goals, feet_pos=feet_pos, metadata=metadata
    )
    validate(dataset, robot=spec)
    if frequency is not None and not math.isclose(float(frequency), float(source_frequency), rel_tol=1e-9):
        dataset = resample(dataset, float(frequency))
        validate(dataset, robot=spec)
    return dataset


_EXTRAS = {"split_points", "dir_arrow", "goal_speed"}


def _joint_arrays(
    raw: dict[str, np.ndarray], names: tuple[str, ...], spec: RobotSpec, path: Path
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """q and dq of every named joint: 1-d, finite, all of one length."""
    q: dict[str, np.ndarray] = {}
    dq: dict[str, np.ndarray] = {}
    n = None
    for name in names:
        for prefix, out in (("q", q), ("dq", dq)):
            key = f"{prefix}_{name}"
            if key not in raw:
                raise DatasetError(
                    key,
                    f"{path} has no array {key!r}; a LocoMuJoCo {spec.name} file has q_ and dq_ of the root "
                    f"joints {list(names[:6])} and of the joints {list(spec.joint_names)}",
                )
            arr = raw[key]
            if arr.ndim != 1 or not np.issubdtype(arr.dtype, np.number):
                raise DatasetError(
                    key, f"{path}: expected a 1-d array of numbers, got {arr.dtype} {arr.shape}"
                )
            if n is None:
                n = len(arr)
            if len(arr) != n:
                raise DatasetError(key, f"{path}: {len(arr)} samples, expected {n} like {names[0]!r}")
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                raise DatasetError(key, f"{path}: {bad.size} NaN/inf values, the first at sample {bad[0]}")
            out[name] = arr.astype(np.float64)
    if not n or n < 2:
        raise DatasetError(names[0], f"{path} has {n} samples; a trajectory needs at least 2")
    return q, dq


def _split_points(raw: dict[str, np.ndarray], n: int, path: Path) -> np.ndarray:
    if "split_points" not in raw:
        return np.array([0, n], dtype=np.int64)
    sp = raw["split_points"]
    if (
        sp.ndim != 1
        or not np.issubdtype(sp.dtype, np.integer)
        or len(sp) < 2
        or sp[0] != 0
        or sp[-1] != n
        or np.any(np.diff(sp) < 2)
    ):
        raise DatasetError(
            "split_points",
            f"{path}: expected increasing integer sample indices from 0 to {n} (trajectories of >= 2 "
            f"samples), got {sp.dtype} {sp.tolist()}",
        )
    return sp.astype(np.int64)


def _check_rate(
    q: dict[str, np.ndarray],
    dq: dict[str, np.ndarray],
    names: tuple[str, ...],
    split_points: np.ndarray,
    frequency: float,
    path: Path,
) -> float:
    """Best-fit scale of the file's dq against (q[t] - q[t-1]) · frequency over slides and leg joints.

    1 at the right rate (dq is the simulator's backward difference); a file at another rate, or
    read with the wrong ``source_frequency``, scales by their ratio.
    """
    inside = np.ones(len(q[names[0]]), dtype=bool)
    inside[split_points[:-1]] = False  # dq at a trajectory's first sample looks back past its start
    fd = np.stack([np.diff(q[name], prepend=np.nan) * frequency for name in names], axis=1)[inside]
    stored = np.stack([dq[name] for name in names], axis=1)[inside]
    denom = float(np.sum(fd * fd))
    scale = float(np.sum(fd * stored) / denom) if denom > 0 else float("nan")
    if not abs(scale - 1.0) < RATE_TOLERANCE:
        raise DatasetError(
            "source_frequency",
            f"{path}: the file's dq ≈ {scale:.3g} × the differences of q at {frequency:g} Hz, expected 1; "
            f"the file looks sampled at ≈ {scale * frequency:.4g} Hz: pass source_frequency=that rate",
        )
    return scale


def _check_plausible(
    qpos: np.ndarray, feet: np.ndarray, spec: RobotSpec, root: LocoMujocoRoot, path: Path
) -> dict[str, float]:
    """The lowest foot must stand on the ground (median over samples): a wrong trunk-height offset
    or hinge order lifts or sinks every foot."""
    radius = spec.legs.foot_radius if spec.legs is not None else 0.0
    lowest = float(np.median(feet[..., 2].min(axis=1)))
    if abs(lowest - radius) > GROUND_TOLERANCE:
        raise DatasetError(
            root.slides[2],
            f"{path}: with the trunk at {root.body_height} + {root.slides[2]} (the trunk body's height in "
            f"{root.xml}) the lowest foot centre is at a median {lowest:.3f} m, expected the foot radius "
            f"{radius} m ± {GROUND_TOLERANCE}: not a {spec.name} walking on flat ground in this layout?",
        )
    return {
        "base_height_range": [float(qpos[:, 2].min()), float(qpos[:, 2].max())],
        "lowest_foot_median": lowest,
    }


def _goals(raw: dict[str, np.ndarray], n: int, path: Path) -> np.ndarray | None:
    """(cos θ, sin θ, speed) per sample from ``dir_arrow`` and ``goal_speed``; None without both."""
    if "dir_arrow" not in raw or "goal_speed" not in raw:
        return None
    arrow, speed = raw["dir_arrow"], raw["goal_speed"]
    if arrow.shape != (n, 9):
        raise DatasetError("dir_arrow", f"{path}: expected ({n}, 9) row-major rotations, got {arrow.shape}")
    if speed.shape != (n,):
        raise DatasetError("goal_speed", f"{path}: expected ({n},) speeds, got {speed.shape}")
    for key, arr in (("dir_arrow", arrow), ("goal_speed", speed)):
        if not np.all(np.isfinite(arr)):
            raise DatasetError(key, f"{path}: NaN/inf values")
    theta = np.arctan2(arrow[:, 5], arrow[:, 2])
    return np.stack([np.cos(theta), np.sin(theta), speed.astype(np.float64)], axis=1)

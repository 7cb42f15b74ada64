"""Importer of LocoMuJoCo v0.4 A1 and early-G1 trajectories (NPZ of named 1-D arrays) into a
:class:`TrajectoryDataset`.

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

**Unitree G1** (``robot="g1"``; "UnitreeG1.walk.real", ``.../humanoids/real/mini_datasets/
02-constspeed_UnitreeG1.npz``, 500 Hz, tests/data/locomujoco_g1_walk.npz). LocoMuJoCo's
``unitree_g1/g1.xml`` is the *early* G1 (torso_joint, elbow pitch/roll, no wrists), not our 29-DoF
rev 1.0, so the import is a small retarget:

- root: pelvis body at (0, 0, 0.755) with slides ``pelvis_tx`` (world x), ``pelvis_tz`` (world
  **y**), ``pelvis_ty`` (world **z**: height 0.755 + q), then hinges ``pelvis_tilt`` (axis **-y**),
  ``pelvis_list`` (x), ``pelvis_rotation`` (z) in that chain order: R = R_y(-tilt) R_x(list)
  R_z(rotation), SciPy intrinsic "YXZ" with the tilt negated (checked against their joint chain
  replayed in MuJoCo to 1e-16; tests/test_importers_g1.py);
- legs: ``<side>_{hip_pitch,hip_roll,hip_yaw,knee,ankle_pitch,ankle_roll}_joint`` have the same
  names, axes (y, x, z, y, y, x) and signs as ours (the right hip roll range is mirrored in both),
  so no sign flips; on the walk the knee is 0.02 ... 1.07 rad (bent = positive, like ours) and hip
  pitch swings about -0.16 (forward = negative). Their link frames are not ours, though: the old hip
  pitch link is pitched by -20° (ours: the roll link by -10°), the knee by +29.2°, the ankle by
  -9.2°, so at zero angles their thigh leans 9.0° forward and their shank 9.2° back: the old zero
  pose is an 18° crouch. ``leg_mapping="kinematic"`` (default) adds ``G1_LEG_OFFSETS`` (derived
  from those frames in ``_g1_leg_offsets``: hip pitch -0.157, knee +0.317, ankle pitch -0.160 rad)
  so that thigh, shank and foot keep their directions; on the walk this halves the error of our
  feet relative to the pelvis against their model's (after removing the mean: rms 4.9 mm, max
  14 mm; ``"angles"``, a plain copy: rms 12 mm, max 31 mm). Our hip-pitch-to-knee distance is 3 cm
  longer (0.337 vs 0.307 m; shanks 0.300 both);
- waist: ``torso_joint`` (z, at the pelvis origin like ours) is our ``waist_yaw_joint``; waist roll
  and pitch are 0 (the file's ``lumbar_extension``/``lumbar_bending`` have no joint in their model);
- arms: their 5-DoF arms do not map onto ours; every arm joint is set to the constant ``arm_pose``
  ("home": the spec's default pose; or 14 values, left arm then right arm in spec order, or a dict
  by joint name);
- height: their legs and soles differ from ours, so the pelvis is shifted vertically by
  ``metadata["locomujoco"]["height_shift"]`` such that the lowest point of our soles (the foot
  capsules' bottoms, = foot site z when flat) touches z = 0 in the median frame (a shift beyond
  ``MAX_HEIGHT_SHIFT`` is a DatasetError: not a G1 walk in this layout). Measured on the walk:
  +0.0324 m (lowest sole -15.5 mm ... +6.4 mm over the frames).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from mushroom_loco.datasets.format import FORMAT_VERSION, DatasetError, TrajectoryDataset
from mushroom_loco.datasets.importers.amp_for_hardware import resolve_robot
from mushroom_loco.datasets.importers.motion_math import central_velocity, continuous_quaternions
from mushroom_loco.datasets.io import read_npz_arrays
from mushroom_loco.datasets.resampling import resample
from mushroom_loco.datasets.validation import validate
from mushroom_loco.kinematics.layout import StateLayout
from mushroom_loco.kinematics.view import StateView
from mushroom_loco.robots import RobotSpec
from mushroom_loco.robots.g1.spec import ARM_JOINTS, LEG_JOINTS, SIDES
from mushroom_loco.rotations import xyzw_to_wxyz

FREQUENCY = 500.0  # Hz: traj_data_freq of LocoMuJoCo's "real" datasets
GOAL_NAMES = (
    "cos_direction",
    "sin_direction",
    "speed",
)  # mushroom_loco.environments.mdp.goals.DirectionSpeedGoal
RATE_TOLERANCE = 0.1  # |best-fit dq / (Δq · source_frequency) - 1|; measured 1e-14 on walk_straight.npz
GROUND_TOLERANCE = 0.02  # m: median height of the lowest foot centre above the foot radius
MAX_HEIGHT_SHIFT = 0.1  # m: G1 root shift that puts the lowest sole on the floor; measured +0.030
JOINT_RANGE_TOLERANCE = 0.2  # rad beyond our joint range that is not a small retargeting overshoot


@dataclass(frozen=True)
class LocoMujocoRoot:
    """How one LocoMuJoCo model moves its base: three world slides, then three hinges in chain order."""

    slides: tuple[str, str, str]  # along world x, y, z
    hinges: tuple[str, str, str]  # in the XML's (kinematic chain) order
    hinge_axes: str  # SciPy intrinsic sequence of the hinges' axes, e.g. "XYZ"
    body_height: float  # z of the root body in the XML: where the z slide is zero
    xml: str  # the model file, for messages
    hinge_signs: tuple[float, float, float] = (1.0, 1.0, 1.0)  # -1 for a hinge about a negative axis


ROOTS: dict[str, LocoMujocoRoot] = {
    "a1": LocoMujocoRoot(
        slides=("trunk_tx", "trunk_ty", "trunk_tz"),
        hinges=("trunk_list", "trunk_tilt", "trunk_rotation"),
        hinge_axes="XYZ",
        body_height=0.43,
        xml="loco_mujoco/environments/data/quadrupeds/unitree_a1_torque.xml",
    ),
    "g1": LocoMujocoRoot(
        slides=("pelvis_tx", "pelvis_tz", "pelvis_ty"),  # world x, y, z: their tz is lateral, ty up
        hinges=("pelvis_tilt", "pelvis_list", "pelvis_rotation"),
        hinge_axes="YXZ",
        body_height=0.755,
        xml="loco_mujoco/environments/data/unitree_g1/g1.xml",
        hinge_signs=(-1.0, 1.0, 1.0),  # pelvis_tilt turns about -y
    ),
}
"""LocoMuJoCo root of each of our robots that has a LocoMuJoCo model."""
LOCOMUJOCO_A1_TRUNK_HEIGHT = ROOTS["a1"].body_height
LOCOMUJOCO_G1_PELVIS_HEIGHT = ROOTS["g1"].body_height

G1_JOINT_SOURCES: dict[str, str] = {
    **{f"{side}_{j}_joint": f"{side}_{j}_joint" for side in SIDES for j in LEG_JOINTS},
    "waist_yaw_joint": "torso_joint",
}
"""Our G1 joint -> the early-G1 joint of the LocoMuJoCo file it is read from; all others are posed."""
G1_ARM_JOINTS: tuple[str, ...] = tuple(f"{side}_{j}_joint" for side in SIDES for j in ARM_JOINTS)
"""The 14 arm joints that ``arm_pose`` sets, in spec order (left arm, then right arm)."""
LEG_MAPPINGS = ("kinematic", "angles")

# Link frames of the early G1's leg in LocoMuJoCo's g1.xml (left side; pitch about y, rad) and ours,
# for the zero-pose offsets: (x, z) offsets in the sagittal plane (m).
_OLD_HIP_PITCH_FRAME = 2 * math.atan2(-0.17365, 0.984807)  # left_hip_pitch_link quat: -20°
_OLD_THIGH = ((0.0, 0.0), (0.01966, -0.1241), (-0.078292, -0.177225))  # roll, yaw, knee bodies
_OLD_KNEE_FRAME = 2 * math.atan2(0.252052, 0.967714)  # left_knee_link quat: +29.2°
_OLD_ANKLE_FRAME = 2 * math.atan2(-0.0801788, 0.99678)  # left_ankle_pitch_link quat: -9.2°


def read_locomujoco_npz(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Every array of the file, read without pickle; an unreadable file is a :class:`DatasetError`."""
    return read_npz_arrays(path)


def load_locomujoco_npz(
    path: str | os.PathLike[str],
    robot: str | RobotSpec = "a1",
    frequency: float | None = None,
    source_frequency: float = FREQUENCY,
    source: str | None = None,
    arm_pose: str | Sequence[float] | Mapping[str, float] = "home",
    leg_mapping: str = "kinematic",
) -> TrajectoryDataset:
    """Read a LocoMuJoCo trajectory file as a validated dataset (see the module docstring).

    Args:
        path (path-like): the ``.npz`` file.
        robot (str or RobotSpec, "a1"): one of ``ROOTS``; the A1's joints are read as ``q_<name>``,
            the G1's through ``G1_JOINT_SOURCES``.
        frequency (float, None): resample to this rate (Hz); None keeps ``source_frequency``.
        source_frequency (float, 500): the file's rate; checked against its dq.
        source (str, None): ``metadata["source"]``; None names the file and its licence.
        arm_pose ("home", 14 values or {joint: value}): G1 only: the constant pose of the arm joints
            (``G1_ARM_JOINTS``), which the early G1's arms cannot give; "home" is the spec's default
            pose, a dict overrides "home" for the joints it names.
        leg_mapping ("kinematic" or "angles"): G1 only: add ``G1_LEG_OFFSETS`` to the leg angles so
            that thigh, shank and foot point as in the early G1 (default), or copy the angles.
    """
    path = Path(path)
    spec = resolve_robot(robot)
    if spec.name not in ROOTS:
        raise DatasetError(
            "robot", f"no LocoMuJoCo root layout for robot {spec.name!r}; known: {', '.join(ROOTS)}"
        )
    root = ROOTS[spec.name]
    raw = read_locomujoco_npz(path)
    if spec.name == "g1":
        dataset = _load_g1(raw, path, spec, root, source_frequency, source, arm_pose, leg_mapping)
        if frequency is not None and not math.isclose(
            float(frequency), float(source_frequency), rel_tol=1e-9
        ):
            dataset = resample(dataset, float(frequency))
            validate(dataset, robot=spec)
        return dataset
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
    raw: dict[str, np.ndarray],
    names: tuple[str, ...],
    spec: RobotSpec,
    path: Path,
    joints: tuple[str, ...] | None = None,
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """q and dq of every named joint: 1-d, finite, all of one length (``joints``: the file's
    non-root joints, for the message; default the robot's)."""
    joints = tuple(spec.joint_names) if joints is None else joints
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
                    f"joints {list(names[:6])} and of the joints {list(joints)}",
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


# --- the early Unitree G1 ---------------------------------------------------------------------


def _sagittal_angle(x: float, z: float) -> float:
    """Rotation about y that turns -z into the direction (x, z): 0 straight down, > 0 backwards."""
    return math.atan2(-x, -z)


def _pitch(angle: float, x: float, z: float) -> tuple[float, float]:
    """(x, z) rotated by ``angle`` about y."""
    c, s = math.cos(angle), math.sin(angle)
    return x * c + z * s, -x * s + z * c


def _g1_leg_offsets() -> dict[str, float]:
    """Offsets our = file + offset for hip pitch, knee and ankle pitch such that the thigh (hip-pitch
    axis to knee), the shank and the foot of our G1 point where the early G1's do for the same file
    angles (sagittal plane; their roll and yaw axes then differ from ours by 1°)."""
    from mushroom_loco.robots.g1 import spec as g1

    old_x = sum(x for x, _ in _OLD_THIGH)
    old_z = sum(z for _, z in _OLD_THIGH)
    old_thigh = _OLD_HIP_PITCH_FRAME + _sagittal_angle(old_x, old_z)
    x, z = _pitch(
        -g1.HIP_TILT,
        g1.HIP_ROLL_TO_HIP_YAW[0] + g1.HIP_YAW_TO_KNEE[0],
        g1.HIP_ROLL_TO_HIP_YAW[2] + g1.HIP_YAW_TO_KNEE[2],
    )
    our_thigh = _sagittal_angle(g1.HIP_PITCH_TO_HIP_ROLL[0] + x, g1.HIP_PITCH_TO_HIP_ROLL[2] + z)
    hip = old_thigh - our_thigh
    old_shank = _OLD_HIP_PITCH_FRAME + _OLD_KNEE_FRAME  # their shank runs along its frame's -z
    our_shank = -g1.HIP_TILT + g1.HIP_TILT  # ours too (KNEE_TO_ANKLE_PITCH is along -z)
    knee = old_shank - our_shank - hip
    ankle = _OLD_ANKLE_FRAME  # both feet are flat at zero: their frames' pitches sum to 0
    return {"hip_pitch": hip, "knee": knee, "ankle_pitch": ankle}


G1_LEG_OFFSETS: dict[str, float] = _g1_leg_offsets()
"""Added to the file's leg angles by ``leg_mapping="kinematic"`` (hip_pitch -0.157, knee +0.317,
ankle_pitch -0.160 rad), per joint kind, both sides."""


def _load_g1(
    raw: dict[str, np.ndarray],
    path: Path,
    spec: RobotSpec,
    root: LocoMujocoRoot,
    source_frequency: float,
    source: str | None,
    arm_pose: str | Sequence[float] | Mapping[str, float],
    leg_mapping: str,
) -> TrajectoryDataset:
    """The early-G1 file on our 29-DoF G1 (see the module docstring), validated, at the file's rate."""
    missing = sorted(set(G1_JOINT_SOURCES) - set(spec.joint_names))
    if missing:
        raise DatasetError("robot", f"robot {spec.name!r} lacks the G1 joints {missing}")
    if leg_mapping not in LEG_MAPPINGS:
        raise DatasetError("leg_mapping", f"expected one of {LEG_MAPPINGS}, got {leg_mapping!r}")
    arms = _arm_pose(arm_pose, spec)
    sources = tuple(dict.fromkeys(G1_JOINT_SOURCES.values()))
    names = root.slides + root.hinges + sources
    q, dq = _joint_arrays(raw, names, spec, path, joints=sources)
    n = len(q[names[0]])
    split_points = _split_points(raw, n, path)
    dq_scale = _check_rate(q, dq, root.slides + sources, split_points, source_frequency, path)

    offsets = G1_LEG_OFFSETS if leg_mapping == "kinematic" else {}
    joints = np.zeros((n, spec.n_joints))
    for j, name in enumerate(spec.joint_names):
        if name in G1_JOINT_SOURCES:
            kind = name.removeprefix("left_").removeprefix("right_").removesuffix("_joint")
            joints[:, j] = q[G1_JOINT_SOURCES[name]] + offsets.get(kind, 0.0)
        elif name in arms:
            joints[:, j] = arms[name]
    base_pos = np.stack([q[root.slides[0]], q[root.slides[1]], root.body_height + q[root.slides[2]]], axis=1)
    angles = np.stack([q[name] for name in root.hinges], axis=1) * np.asarray(root.hinge_signs)
    quat = xyzw_to_wxyz(Rotation.from_euler(root.hinge_axes, angles).as_quat())
    qpos = np.concatenate([base_pos, continuous_quaternions(quat, split_points), joints], axis=1)

    model = mujoco.MjModel.from_xml_path(str(spec.mjcf_path))
    lowest = sole_heights(model, spec, qpos).min(axis=1)
    shift = -float(np.median(lowest))
    if not abs(shift) <= MAX_HEIGHT_SHIFT:
        raise DatasetError(
            f"q_{root.slides[2]}",
            f"{path}: with the pelvis at {root.body_height} + {root.slides[2]} (the pelvis body's height in "
            f"{root.xml}) our G1's lowest sole is at a median {-shift:.3f} m, more than {MAX_HEIGHT_SHIFT} m "
            f"off the floor: not a G1 walking on flat ground in this layout?",
        )
    qpos[:, 2] += shift
    lowest += shift
    excess, worst = _range_excess(qpos[:, 7:], spec)
    if excess > JOINT_RANGE_TOLERANCE:
        raise DatasetError(
            f"q_{G1_JOINT_SOURCES.get(worst, worst)}",
            f"{path}: mapped onto our {worst} it leaves the joint range by {excess:.3f} rad "
            f"(> {JOINT_RANGE_TOLERANCE}): not an early-G1 file, or leg_mapping={leg_mapping!r} is wrong?",
        )
    qvel = central_velocity(qpos, split_points, source_frequency)
    view = StateView(StateLayout.from_model(model, spec), spec, model, qpos, qvel)
    feet_pos = view.site_positions(spec.feet).copy()
    metadata = {
        "format_version": FORMAT_VERSION,
        "robot": spec.name,
        "joint_names": list(spec.joint_names),
        "frequency": float(source_frequency),
        "source": source or f"LocoMuJoCo v0.4 (robfiras/loco-mujoco) {path.name}, early Unitree G1, MIT",
        "locomujoco": {
            "file": path.name,
            "model": "early Unitree G1 (torso_joint, 5-DoF arms); legs and waist yaw retargeted",
            "root_joints": list(root.slides + root.hinges),
            "hinge_axes": root.hinge_axes,
            "hinge_signs": list(root.hinge_signs),
            "root_body_height": root.body_height,
            "height_shift": shift,
            "dq_scale": dq_scale,
            "joint_sources": dict(G1_JOINT_SOURCES),
            "leg_mapping": leg_mapping,
            "leg_offsets": dict(offsets),
            "arm_pose": {name: float(value) for name, value in arms.items()},
            "zero_joints": [
                name for name in spec.joint_names if name not in G1_JOINT_SOURCES and name not in arms
            ],
            "ignored_keys": sorted(
                set(raw) - {f"{p}_{name}" for name in names for p in ("q", "dq")} - _EXTRAS
            ),
            "base_height_range": [float(qpos[:, 2].min()), float(qpos[:, 2].max())],
            "lowest_sole": {
                "median": float(np.median(lowest)),
                "min": float(lowest.min()),
                "max": float(lowest.max()),
            },
            "joint_range_excess": {"max": excess, "joint": worst},
        },
    }
    dataset = TrajectoryDataset(
        qpos=qpos, qvel=qvel, split_points=split_points, feet_pos=feet_pos, metadata=metadata
    )
    validate(dataset, robot=spec)
    return dataset


def _arm_pose(arm_pose: str | Sequence[float] | Mapping[str, float], spec: RobotSpec) -> dict[str, float]:
    """Arm joint -> constant angle from ``arm_pose`` ("home", 14 values in spec order, or a dict)."""
    home = {name: float(spec.default_pose[spec.joint_names.index(name)]) for name in G1_ARM_JOINTS}
    if isinstance(arm_pose, str):
        if arm_pose != "home":
            raise DatasetError(
                "arm_pose", f"expected 'home', 14 values or a dict by joint name, got {arm_pose!r}"
            )
        pose = home
    elif isinstance(arm_pose, Mapping):
        unknown = sorted(set(arm_pose) - set(G1_ARM_JOINTS))
        if unknown:
            raise DatasetError(
                "arm_pose", f"{unknown} are not arm joints; expected some of {list(G1_ARM_JOINTS)}"
            )
        pose = {**home, **{k: float(v) for k, v in arm_pose.items()}}
    else:
        values = np.asarray(arm_pose, dtype=np.float64).ravel()
        if values.shape != (len(G1_ARM_JOINTS),):
            raise DatasetError(
                "arm_pose", f"expected {len(G1_ARM_JOINTS)} values ({list(G1_ARM_JOINTS)}), got {values.size}"
            )
        pose = dict(zip(G1_ARM_JOINTS, values.tolist(), strict=True))
    for name, value in pose.items():
        low, high = spec.joint_ranges[spec.joint_names.index(name)]
        if not (math.isfinite(value) and low <= value <= high):
            raise DatasetError("arm_pose", f"{name} = {value!r} is outside its range [{low}, {high}]")
    return pose


def _range_excess(joints: np.ndarray, spec: RobotSpec) -> tuple[float, str]:
    """Largest distance (rad) of any joint beyond its range, and that joint ("" if none is beyond)."""
    beyond = np.maximum(spec.joint_low - joints, joints - spec.joint_high).max(axis=0)
    j = int(np.argmax(beyond))
    return (float(beyond[j]), spec.joint_names[j]) if beyond[j] > 0 else (0.0, "")


def sole_heights(model: mujoco.MjModel, spec: RobotSpec, qpos: np.ndarray) -> np.ndarray:
    """(N, n_feet) height of the lowest point of each foot's capsules (the sole) by our FK."""
    bodies = [model.body(name).id for name in spec.foot_bodies]
    capsules = [
        [
            g
            for g in range(model.ngeom)
            if model.geom_bodyid[g] == b and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE
        ]
        for b in bodies
    ]
    data = mujoco.MjData(model)
    out = np.empty((len(qpos), len(bodies)))
    for i, row in enumerate(qpos):
        data.qpos[:] = row
        mujoco.mj_kinematics(model, data)
        for k, geoms in enumerate(capsules):
            z = data.geom_xpos[geoms, 2]
            half = model.geom_size[geoms, 1] * data.geom_xmat[geoms, 8]  # axis z component x half length
            out[i, k] = float(np.min(np.minimum(z - half, z + half) - model.geom_size[geoms, 0]))
    return out

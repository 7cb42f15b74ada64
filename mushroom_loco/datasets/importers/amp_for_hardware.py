"""Importer of the AMP_for_hardware A1 reference motions (JSON ``.txt``) into a :class:`TrajectoryDataset`.

AMP_for_hardware: Escontrela et al., "Adversarial Motion Priors Make Good Substitutes for Complex
Reward Functions" (2022); motions in ``datasets/mocap_motions_a1/``, ``datasets/mocap_motions/`` and
``datasets/hopturn/`` of that repository, retargeted with PyBullet IK from the AI4Animation dog mocap.
The code is BSD-3-Clause but the mocap is **CC BY-NC 4.0**: this project ships none of the files
(tests synthesize files in the same layout); users point the importer at their own download.

A file is a JSON object: ``FrameDuration`` (s), ``LoopMode`` ("Wrap"), ``MotionWeight``,
``EnableCycleOffsetPosition``/``Rotation`` and ``Frames``, a list of 61-value frames
(``AMP_FIELDS``, the order of rsl_rl's ``AMPLoader``):

==================  =====  ============================================================================
``root_pos``        0-2    trunk origin in the world (m); x, y shifted so that frame 0 is at (0, 0)
``root_rot``        3-6    trunk orientation, scalar-LAST (x, y, z, w) as PyBullet writes it; neither
                           unit nor sign-standardised in the file
``joint_pos``       7-18   12 joint angles (rad), 4 legs × (hip abduction, thigh, calf), the Unitree
                           URDF axes (x, y, y) = our MJCF's, so no sign changes
``toe_pos_local``   19-30  foot centres in the TRUNK frame relative to the trunk origin (m): the FK
                           of ``joint_pos``, same leg order
``linear_vel``      31-33  trunk-frame forward difference R_i^T (p_i+1 - p_i) / FrameDuration
``angular_vel``     34-36  trunk-frame forward difference log(R_i^T R_i+1) / FrameDuration
``joint_vel``       37-48  (q_i+1 - q_i) / FrameDuration
``toe_vel_local``   49-60  forward difference of ``toe_pos_local``
==================  =====  ============================================================================

The root is not the same in every folder either: ``mocap_motions_a1/`` stores the trunk origin, the
legacy ``mocap_motions/`` and ``hopturn/`` the trunk's centre of mass (PyBullet reports a base
link's inertial frame) of the Unitree A1 URDF, (0.012728, 0.002186, 0.000515) m in the trunk frame,
and their ``toe_pos_local`` are relative to it — read as an origin, every foot misses by that
constant 1.29 cm. ``root="auto"`` picks the reading whose FK fits, ``"com"`` subtracts the offset.
Joint angles past the robot's range (a legacy knee 0.27 rad beyond its stop) are kept as the file
has them, reported in the metadata and warned about.

The leg order is not in the file: ``mocap_motions_a1/`` uses Isaac Gym's FL, FR, RL, RR; the
legacy ``mocap_motions/`` and ``hopturn/`` use PyBullet's FR, FL, RR, RL (their loader reordered
them). ``leg_order="auto"`` lets forward kinematics decide: only the right order puts our model's
feet where the file's ``toe_pos_local`` are. A foot read from another leg misses by 0.26 m
(left/right) to 0.45 m; the files' own FK residual is < 1e-4 m for ``mocap_motions_a1/`` and ~1.3 cm
for the legacy folders (made with another model); our Go2 with the A1's angles is 2-3 cm off.

Conversion: qpos = (root_pos, quaternion as w x y z, normalized and sign-continuous, joints by name
into the spec's order); qvel = central finite differences of qpos at 1 / FrameDuration (world
linear, body angular, joints), so it agrees with the positions at every frame and is immune to the
files' angular-velocity artefacts at quaternion hemisphere flips (``right_turn1``, ``rightturn0``).
The file's own velocities are only compared with forward differences of its positions, to catch a
FrameDuration that does not belong to the frames. ``feet_pos`` = root_pos + R · toe_pos_local, the
file's feet in the world.
"""

from __future__ import annotations

import json
import math
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from mushroom_loco.datasets.format import FORMAT_VERSION, DatasetError, TrajectoryDataset
from mushroom_loco.datasets.importers.motion_math import central_velocity, continuous_quaternions
from mushroom_loco.datasets.resampling import resample
from mushroom_loco.datasets.validation import validate
from mushroom_loco.kinematics.layout import StateLayout
from mushroom_loco.kinematics.view import StateView
from mushroom_loco.registry import UnknownNameError
from mushroom_loco.robots import RobotSpec, get_robot
from mushroom_loco.robots.spec import FREE_NQ
from mushroom_loco.rotations import wxyz_to_xyzw, xyzw_to_wxyz

AMP_FIELDS: tuple[tuple[str, int], ...] = (
    ("root_pos", 3),
    ("root_rot", 4),
    ("joint_pos", 12),
    ("toe_pos_local", 12),
    ("linear_vel", 3),
    ("angular_vel", 3),
    ("joint_vel", 12),
    ("toe_vel_local", 12),
)
"""(name, width) of each block of a frame, in frame order."""
AMP_FRAME_WIDTH = sum(width for _, width in AMP_FIELDS)  # 61


def _column_names() -> tuple[str, ...]:
    names: list[str] = []
    for block, width in AMP_FIELDS:
        if block == "root_pos":
            names += [f"root_pos.{c}" for c in "xyz"]
        elif block == "root_rot":
            names += [f"root_rot.{c}" for c in "xyzw"]
        elif width == 12:
            parts = ("hip", "thigh", "calf") if block.startswith("joint") else ("x", "y", "z")
            names += [f"{block}.leg{k}.{part}" for k in range(4) for part in parts]
        else:
            names += [f"{block}.{c}" for c in "xyz"]
    return tuple(names)


AMP_COLUMNS: tuple[str, ...] = _column_names()
"""Name of each of the 61 frame values (``joint_pos.leg1.thigh``: leg slot 1 of the file's leg order)."""
_BLOCK_START = {name: sum(w for _, w in AMP_FIELDS[:i]) for i, (name, _) in enumerate(AMP_FIELDS)}

LEG_ORDERS: dict[str, tuple[str, ...]] = {
    "isaac": ("FL", "FR", "RL", "RR"),  # mocap_motions_a1/
    "pybullet": ("FR", "FL", "RR", "RL"),  # mocap_motions/, hopturn/
}
"""Leg order of the 4 leg slots in the known files, by the simulator that wrote them."""
LEG_PARTS = ("hip", "thigh", "calf")
ROOT_OFFSETS: dict[str, tuple[float, float, float]] = {
    "origin": (0.0, 0.0, 0.0),  # mocap_motions_a1/: the trunk origin
    "com": (0.012728, 0.002186, 0.000515),  # mocap_motions/, hopturn/: the A1 URDF's trunk CoM
}
"""Where the file's root sits in the trunk frame, by reading (m)."""
JOINT_LIMIT_TOLERANCE = 0.01  # rad past a joint's range before a warning (the files round to 1e-5)

REQUIRED_KEYS = ("FrameDuration", "Frames")
FK_TOLERANCE = 0.03  # m, worst foot; mocap_motions_a1 < 1e-4, legacy ~0.013, a wrong leg order >= 0.26
FILE_VELOCITY_TOLERANCE = 0.25  # relative RMS of the file's velocities vs forward differences
AMP_FOLDERS = ("mocap_motions_a1", "mocap_motions", "hopturn")
LICENCE_NOTE = "mocap CC BY-NC 4.0 (AI4Animation via AMP_for_hardware): non-commercial, do not redistribute"


@dataclass
class AmpMotion:
    """The parsed content of one motion file; ``frames`` (N, 61) in file order."""

    frames: np.ndarray
    frame_duration: float
    loop_mode: str | None = None
    motion_weight: float | None = None
    extras: dict[str, Any] = field(default_factory=dict)

    def block(self, name: str) -> np.ndarray:
        """Columns of one of ``AMP_FIELDS`` (e.g. ``"joint_pos"``), shape (N, width)."""
        start = _BLOCK_START[name]
        return self.frames[:, start : start + dict(AMP_FIELDS)[name]]


def read_amp_motion(path: str | os.PathLike[str]) -> AmpMotion:
    """Parse a motion file; every problem raises :class:`DatasetError` whose ``field`` is the JSON key
    (``"FrameDuration"``, ``"Frames"``), a column of ``AMP_COLUMNS`` or ``"file"``."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        raise DatasetError("file", f"{path} is not a UTF-8 text file ({err})") from None
    try:
        motion = json.loads(text)
    except json.JSONDecodeError as err:
        raise DatasetError(
            "file", f"{path} is not valid JSON ({err}); truncated? expected an AMP_for_hardware motion"
        ) from None
    if not isinstance(motion, dict):
        raise DatasetError("file", f"{path} holds a JSON {type(motion).__name__}, expected an object")
    for key in REQUIRED_KEYS:
        if key not in motion:
            raise DatasetError(
                key,
                f"{path} has no key {key!r}; an AMP_for_hardware motion has {', '.join(REQUIRED_KEYS)} "
                f"(and LoopMode, MotionWeight); found {sorted(motion)}",
            )
    duration = motion["FrameDuration"]
    if not _is_number(duration) or not math.isfinite(duration):
        raise DatasetError("FrameDuration", f"{path}: expected seconds per frame, got {duration!r}")
    if duration <= 0:
        raise DatasetError("FrameDuration", f"{path}: must be > 0 s, got {duration!r}")
    frames = _parse_frames(motion["Frames"], path)
    weight = motion.get("MotionWeight")
    return AmpMotion(
        frames=frames,
        frame_duration=float(duration),
        loop_mode=motion.get("LoopMode"),
        motion_weight=float(weight) if _is_number(weight) else None,
        extras={
            k: v
            for k, v in motion.items()
            if k not in ("Frames", "FrameDuration", "LoopMode", "MotionWeight")
        },
    )


def _parse_frames(frames: Any, path: Path) -> np.ndarray:
    if not isinstance(frames, list) or not frames:
        raise DatasetError("Frames", f"{path}: expected a non-empty list of {AMP_FRAME_WIDTH}-value frames")
    if len(frames) < 2:
        raise DatasetError("Frames", f"{path} has a single frame; velocities need at least 2")
    out = np.empty((len(frames), AMP_FRAME_WIDTH))
    layout = ", ".join(f"{name} {width}" for name, width in AMP_FIELDS)
    for i, frame in enumerate(frames):
        if not isinstance(frame, list):
            raise DatasetError("Frames", f"{path}: frame {i} is a {type(frame).__name__}, expected a list")
        if len(frame) != AMP_FRAME_WIDTH:
            where = f"no value for {AMP_COLUMNS[len(frame)]!r} onward" if len(frame) < AMP_FRAME_WIDTH else ""
            raise DatasetError(
                "Frames",
                f"{path}: frame {i} of {len(frames)} has {len(frame)} values, expected {AMP_FRAME_WIDTH} "
                f"({layout}){'; ' + where if where else ''}",
            )
        for j, value in enumerate(frame):
            if not _is_number(value):
                raise DatasetError(AMP_COLUMNS[j], f"{path}: frame {i}: {value!r} is not a number")
            if not math.isfinite(value):
                raise DatasetError(AMP_COLUMNS[j], f"{path}: frame {i}: {value!r} is not finite")
            out[i, j] = value
    return out


def load_amp_motion(
    path: str | os.PathLike[str],
    robot: str | RobotSpec = "a1",
    frequency: float | None = None,
    leg_order: str | tuple[str, ...] = "auto",
    fk_tolerance: float = FK_TOLERANCE,
    source: str | None = None,
    root: str = "auto",
) -> TrajectoryDataset:
    """Read an AMP_for_hardware motion as a validated dataset (see the module docstring).

    Args:
        path (path-like): the ``.txt`` (JSON) motion file.
        robot (str or RobotSpec, "a1"): quadruped with joints ``{leg}_{hip,thigh,calf}_joint`` and
            foot sites ``{leg}_foot_site``; its MJCF gives the FK check.
        frequency (float, None): resample to this rate (Hz); None keeps the file's 1 / FrameDuration.
        leg_order ("auto", "isaac", "pybullet" or 4 leg names): leg of each of the file's 4 leg slots;
            "auto" picks the known order whose FK fits the file's foot positions best.
        fk_tolerance (float, 0.03): worst allowed distance (m) between our FK of the imported joints and
            the file's ``toe_pos_local``; a larger miss means a wrong robot or layout.
        source (str, None): ``metadata["source"]``; None names the file and its licence.
        root ("auto", "origin" or "com"): where the file's root sits on the trunk (``ROOT_OFFSETS``);
            "auto" picks the reading whose FK fits the file's foot positions best.
    """
    path = Path(path)
    spec = resolve_robot(robot)
    motion = read_amp_motion(path)
    file_frequency = 1.0 / motion.frame_duration
    model = mujoco.MjModel.from_xml_path(str(spec.mjcf_path))

    errors = {
        (legs, reading): _fk_errors(spec, model, motion, legs, ROOT_OFFSETS[reading])
        for legs in _candidate_orders(leg_order)
        for reading in _candidate_roots(root)
    }
    order, reading = min(errors, key=lambda key: float(np.median(errors[key])))
    fk_error = errors[order, reading]
    if fk_error.max() > fk_tolerance:
        tried = "; ".join(
            f"{_order_label(legs)}, root at the {name}: max {e.max():.4f} m, median {np.median(e):.4f} m"
            for (legs, name), e in errors.items()
        )
        worst = int(np.unravel_index(np.argmax(fk_error), fk_error.shape)[0])
        raise DatasetError(
            "toe_pos_local",
            f"{path}: forward kinematics of {spec.name!r} with the file's joint angles misses its foot "
            f"positions by more than {fk_tolerance} m (worst frame {worst}); leg orders tried: {tried}. "
            f"Expected an {spec.name} motion in AMP_for_hardware layout ({AMP_FRAME_WIDTH} values a frame)",
        )

    quat = _unit_quaternions(motion.block("root_rot"), path)
    root_pos = motion.block("root_pos")
    rotation = Rotation.from_quat(wxyz_to_xyzw(quat)).as_matrix()
    base_pos = root_pos - rotation @ np.asarray(ROOT_OFFSETS[reading])
    joints = motion.block("joint_pos")[:, _joint_columns(spec, order)]
    limit_excess = _joint_limit_excess(spec, joints, path)
    qpos = np.concatenate([base_pos, quat, joints], axis=1)
    split_points = np.array([0, len(qpos)], dtype=np.int64)
    velocity_mismatch = _check_file_velocities(motion, quat, path)

    toe = motion.block("toe_pos_local")[:, _foot_columns(spec, order)]
    toe = toe.reshape(len(qpos), len(spec.feet), 3)
    feet_pos = root_pos[:, None, :] + np.einsum("nij,nkj->nki", rotation, toe)

    folder = path.parent.name
    name = f"{folder}/{path.name}" if folder in AMP_FOLDERS else path.name
    dataset = TrajectoryDataset(
        qpos=qpos,
        qvel=central_velocity(qpos, split_points, file_frequency),
        split_points=split_points,
        feet_pos=feet_pos,
        metadata={
            "format_version": FORMAT_VERSION,
            "robot": spec.name,
            "joint_names": list(spec.joint_names),
            "frequency": file_frequency,
            "source": source or f"AMP_for_hardware (Escontrela et al.) datasets/{name}; {LICENCE_NOTE}",
            "amp_for_hardware": {
                "file": path.name,
                "frame_duration": motion.frame_duration,
                "frames": len(qpos),
                "loop_mode": motion.loop_mode,
                "motion_weight": motion.motion_weight,
                "leg_order": list(order),
                "root": reading,
                "joint_limit_excess": limit_excess,
                "fk_error_max": float(fk_error.max()),
                "fk_error_median": float(np.median(fk_error)),
                "file_velocity_mismatch": velocity_mismatch,
                **{key: value for key, value in motion.extras.items() if _is_json_scalar(value)},
            },
        },
    )
    validate(dataset, robot=spec)
    if frequency is not None and not math.isclose(float(frequency), file_frequency, rel_tol=1e-9):
        dataset = resample(dataset, float(frequency))
        validate(dataset, robot=spec)
    return dataset


def resolve_robot(robot: str | RobotSpec) -> RobotSpec:
    """The spec of ``robot``; an unknown name is a :class:`DatasetError` on ``robot`` (what a motion
    cannot be mapped onto), listing the known robots."""
    if isinstance(robot, RobotSpec):
        return robot
    try:
        return get_robot(robot)
    except UnknownNameError as err:
        raise DatasetError("robot", str(err)) from None


def _candidate_orders(leg_order: str | tuple[str, ...]) -> list[tuple[str, ...]]:
    if leg_order == "auto":
        return list(LEG_ORDERS.values())
    if isinstance(leg_order, str) and leg_order in LEG_ORDERS:
        return [LEG_ORDERS[leg_order]]
    legs = tuple(leg_order.replace(",", " ").split()) if isinstance(leg_order, str) else tuple(leg_order)
    if sorted(legs) != sorted(LEG_ORDERS["isaac"]):
        raise DatasetError(
            "leg_order",
            f"expected 'auto', one of {sorted(LEG_ORDERS)} or the 4 legs FL FR RL RR in file order, "
            f"got {leg_order!r}",
        )
    return [legs]


def _candidate_roots(root: str) -> list[str]:
    if root == "auto":
        return list(ROOT_OFFSETS)
    if root not in ROOT_OFFSETS:
        raise DatasetError("root", f"expected 'auto' or one of {sorted(ROOT_OFFSETS)}, got {root!r}")
    return [root]


def _joint_limit_excess(spec: RobotSpec, joints: np.ndarray, path: Path) -> dict[str, float]:
    """Largest angle (rad) by which each joint leaves the robot's range, for the joints that do; warns
    past ``JOINT_LIMIT_TOLERANCE`` (the data is kept: clipping would move the file's feet)."""
    low, high = np.asarray(spec.joint_ranges).T
    excess = np.maximum(np.maximum(joints - high, low - joints), 0.0)
    worst = excess.max(axis=0)
    out = {name: float(worst[j]) for j, name in enumerate(spec.joint_names) if worst[j] > 0.0}
    if worst.max() > JOINT_LIMIT_TOLERANCE:
        j = int(np.argmax(worst))
        frames = int(np.count_nonzero(excess[:, j] > JOINT_LIMIT_TOLERANCE))
        warnings.warn(
            f"{path}: {spec.joint_names[j]} leaves its range [{low[j]:.3f}, {high[j]:.3f}] rad by up to "
            f"{worst[j]:.3f} rad (frame {int(np.argmax(excess[:, j]))}, {frames} frames); kept as the file "
            "has it (metadata amp_for_hardware.joint_limit_excess)",
            stacklevel=3,
        )
    return out


def _order_label(legs: tuple[str, ...]) -> str:
    names = [name for name, order in LEG_ORDERS.items() if order == legs]
    return f"{names[0]} ({' '.join(legs)})" if names else " ".join(legs)


def _unit_quaternions(xyzw: np.ndarray, path: Path) -> np.ndarray:
    """(N, 4) w x y z, normalized (the files are unit only to their 5 decimals) and sign-continuous."""
    norms = np.linalg.norm(xyzw, axis=1)
    if (bad := np.flatnonzero(norms < 0.5)).size:
        raise DatasetError(
            "root_rot.w",
            f"{path}: frame {int(bad[0])} has root_rot of norm {norms[bad[0]]:.3g}, expected a unit "
            "quaternion (x, y, z, w)",
        )
    return continuous_quaternions(xyzw_to_wxyz(xyzw), np.array([0, len(xyzw)], dtype=np.int64))


def _joint_columns(spec: RobotSpec, order: tuple[str, ...]) -> list[int]:
    """Column (within the 12-wide ``joint_pos`` block) of each of the robot's joints, in spec order."""
    _check_quadruped(spec)
    return [
        3 * order.index(name.split("_")[0]) + LEG_PARTS.index(name.split("_")[1]) for name in spec.joint_names
    ]


def _foot_columns(spec: RobotSpec, order: tuple[str, ...]) -> list[int]:
    """Columns (within the 12-wide ``toe_pos_local`` block) of x, y, z of each foot site, in spec order."""
    _check_quadruped(spec)
    return [3 * order.index(site.split("_")[0]) + axis for site in spec.feet for axis in range(3)]


def _check_quadruped(spec: RobotSpec) -> None:
    legs = LEG_ORDERS["isaac"]
    expected = [f"{leg}_{part}_joint" for leg in legs for part in LEG_PARTS]
    missing = sorted(set(expected) - set(spec.joint_names))
    feet_legs = sorted(site.split("_")[0] for site in spec.feet)
    if missing or len(spec.joint_names) != len(expected) or feet_legs != sorted(legs):
        raise DatasetError(
            "robot",
            f"robot {spec.name!r} is not a quadruped with the 12 joints "
            "{FL,FR,RL,RR}_{hip,thigh,calf}_joint and one foot site per leg that an AMP_for_hardware "
            f"frame holds; missing joints: {missing}, "
            f"foot sites: {list(spec.feet)}",
        )


def _fk_errors(
    spec: RobotSpec,
    model: mujoco.MjModel,
    motion: AmpMotion,
    order: tuple[str, ...],
    root_offset: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> np.ndarray:
    """(N, 4) distance between our FK (trunk frame) and the file's toe_pos_local, legs read in ``order``,
    the file's root at ``root_offset`` on the trunk."""
    n = len(motion.frames)
    qpos = np.zeros((n, spec.nq))
    qpos[:, 3] = 1.0  # identity base: site positions are trunk-frame positions
    qpos[:, FREE_NQ:] = motion.block("joint_pos")[:, _joint_columns(spec, order)]
    view = StateView(StateLayout.from_model(model, spec), spec, model, qpos, np.zeros((n, spec.nv)))
    fk = view.site_positions(spec.feet)
    toe = motion.block("toe_pos_local")[:, _foot_columns(spec, order)]
    toe = toe.reshape(n, len(spec.feet), 3) + np.asarray(root_offset)
    return np.linalg.norm(fk - toe, axis=-1)


def _check_file_velocities(motion: AmpMotion, quat: np.ndarray, path: Path) -> dict[str, float]:
    """Relative RMS mismatch of the file's linear and joint velocities against forward differences of
    its positions at FrameDuration (frames 0 .. N-2; the last frame's velocity points past the file).

    A mismatch beyond ``FILE_VELOCITY_TOLERANCE`` means that FrameDuration is not the frames' spacing
    (or the columns are not in the AMP layout); the best-fit scale tells by how much.
    """
    dt = motion.frame_duration
    rotation = Rotation.from_quat(wxyz_to_xyzw(quat[:-1])).as_matrix()
    expected = {
        "linear_vel": np.einsum("nji,nj->ni", rotation, np.diff(motion.block("root_pos"), axis=0)) / dt,
        "joint_vel": np.diff(motion.block("joint_pos"), axis=0) / dt,
    }
    out = {}
    for block, fd in expected.items():
        stored = motion.block(block)[:-1]
        ref = math.sqrt(float(np.mean(stored * stored)))
        err = math.sqrt(float(np.mean((stored - fd) ** 2))) / (ref + 1e-3)
        out[block] = err
        if err > FILE_VELOCITY_TOLERANCE:
            scale = float(np.sum(fd * stored) / max(float(np.sum(fd * fd)), 1e-12))
            implied = f"{dt / scale:.4g} s" if scale > 0 else "none"
            raise DatasetError(
                "FrameDuration",
                f"{path}: the file's {block} disagree with forward differences of its positions at "
                f"FrameDuration {dt} s (relative RMS {err:.3g} > {FILE_VELOCITY_TOLERANCE}; stored ≈ "
                f"{scale:.3g} × differences: the frame duration they imply is {implied})",
            )
    return out


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _is_json_scalar(value: Any) -> bool:
    return (
        value is None
        or isinstance(value, (bool, int, str))
        or (isinstance(value, float) and math.isfinite(value))
    )

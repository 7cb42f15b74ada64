"""Importer of Unitree's LAFAN1 retargeted G1 motions (CSV) into a :class:`TrajectoryDataset`.

Data: Hugging Face ``unitreerobotics/LAFAN1_Retargeting_Dataset``, ``g1/*.csv``: the Ubisoft La
Forge LAFAN1 mocap (Harvey et al., "Robust Motion In-betweening", 2020) retargeted by Unitree onto
the 29-DoF G1 (``g1_29dof_rev_1_0``). LAFAN1 is **CC BY-NC-ND 4.0** (non-commercial, no derivatives):
this project ships none of the files and its tests synthesize files in the same layout; users
point the importer at their own download.

Layout: one frame per line at **30 FPS**, 36 comma-separated floats (6 decimals), **no header**, no
trailing newline after the last frame (both are accepted):

=========  =======================================================================================
0-2        pelvis (root) position in the world (m)
3-6        pelvis orientation, scalar-LAST ``qx qy qz qw`` (Pinocchio's free-flyer order)
7-35       the 29 joint angles (rad) in ``LAFAN1_JOINTS`` order, the URDF's axes (= our MJCF's)
=========  =======================================================================================

Conversion: qpos = (position, quaternion as w x y z, normalized and sign-continuous, joints matched
by name into the spec's order: the file's order happens to be our spec's, but a reordered spec
still reads right); qvel = central differences of qpos at 30 Hz (world linear, body angular,
joints); ``feet_pos`` = forward kinematics of our G1's foot sites. Errors name the part:
``"file"`` (empty, unreadable), ``"columns"`` (wrong width, a header row), a column of
``LAFAN1_COLUMNS`` (a cell that is not a finite number), ``"qpos.quaternion"`` (norm off by more
than ``QUATERNION_NORM_TOLERANCE``) and ``"joints"`` (an angle more than ``JOINT_RANGE_TOLERANCE``
beyond our range: columns shifted, or another robot's file).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import mujoco
import numpy as np

from mushroom_loco.datasets.format import FORMAT_VERSION, DatasetError, TrajectoryDataset
from mushroom_loco.datasets.importers.amp_for_hardware import resolve_robot
from mushroom_loco.datasets.importers.motion_math import central_velocity, continuous_quaternions
from mushroom_loco.datasets.resampling import resample
from mushroom_loco.datasets.validation import validate
from mushroom_loco.kinematics.layout import StateLayout
from mushroom_loco.kinematics.view import StateView
from mushroom_loco.robots import RobotSpec
from mushroom_loco.rotations import xyzw_to_wxyz

FREQUENCY = 30.0  # Hz: the dataset README's 30 FPS
LAFAN1_JOINTS: tuple[str, ...] = tuple(
    f"{name}_joint"
    for name in (
        *(f"left_{j}" for j in ("hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll")),
        *(f"right_{j}" for j in ("hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll")),
        "waist_yaw",
        "waist_roll",
        "waist_pitch",
        *(
            f"{side}_{j}"
            for side in ("left", "right")
            for j in (
                "shoulder_pitch",
                "shoulder_roll",
                "shoulder_yaw",
                "elbow",
                "wrist_roll",
                "wrist_pitch",
                "wrist_yaw",
            )
        ),
    )
)
"""The 29 joints of columns 7-35, in file order (the dataset README's)."""
ROOT_COLUMNS = ("root_x", "root_y", "root_z", "root_qx", "root_qy", "root_qz", "root_qw")
LAFAN1_COLUMNS: tuple[str, ...] = ROOT_COLUMNS + LAFAN1_JOINTS
"""Name of each of the 36 columns."""
N_COLUMNS = len(LAFAN1_COLUMNS)  # 36

QUATERNION_NORM_TOLERANCE = 1e-3  # | |q| - 1 |; the files: < 7e-7 (6 decimals)
JOINT_RANGE_TOLERANCE = 0.2  # rad beyond our joint range: more is a layout error, not retargeting slack
LICENCE_NOTE = "LAFAN1 (Ubisoft La Forge) CC BY-NC-ND 4.0: non-commercial, do not redistribute"


def read_lafan1_csv(path: str | os.PathLike[str]) -> np.ndarray:
    """The (N, 36) float64 frames of a file; every problem is a :class:`DatasetError` (see the
    module docstring for the fields)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        raise DatasetError("file", f"{path} is not a UTF-8 text file ({err})") from None
    lines = text.rstrip().splitlines()  # no trailing newline in Unitree's files; tolerate one
    if not lines:
        raise DatasetError("file", f"{path} is empty; expected frames of {N_COLUMNS} comma-separated values")
    frames = np.empty((len(lines), N_COLUMNS))
    for i, line in enumerate(lines):
        cells = [cell.strip() for cell in line.split(",")]
        if i == 0 and any(_is_name(cell) for cell in cells):
            raise DatasetError(
                "columns",
                f"{path}: row 1 looks like a header ({line[:80]!r}); LAFAN1 retarget files have none: "
                f"every row is a frame of {N_COLUMNS} numbers (remove the header)",
            )
        if len(cells) != N_COLUMNS:
            raise DatasetError(
                "columns",
                f"{path}: row {i + 1} has {len(cells)} values, expected {N_COLUMNS} (root x y z, quaternion "
                f"qx qy qz qw, then the 29 G1 joint angles); not a LAFAN1 G1 file?",
            )
        for j, cell in enumerate(cells):
            try:
                value = float(cell)
            except ValueError:
                raise DatasetError(
                    LAFAN1_COLUMNS[j], f"{path}: row {i + 1}, column {j}: {cell!r} is not a number"
                ) from None
            if not math.isfinite(value):
                raise DatasetError(
                    LAFAN1_COLUMNS[j], f"{path}: row {i + 1}, column {j}: {cell!r} is not finite"
                )
            frames[i, j] = value
    return frames


def load_lafan1_csv(
    path: str | os.PathLike[str],
    robot: str | RobotSpec = "g1",
    frequency: float | None = None,
    source: str | None = None,
) -> TrajectoryDataset:
    """Read a LAFAN1 retarget CSV as a validated dataset (see the module docstring).

    Args:
        path (path-like): the ``.csv`` file.
        robot (str or RobotSpec, "g1"): a robot with the 29 joints of ``LAFAN1_JOINTS``.
        frequency (float, None): resample to this rate (Hz); None keeps the file's 30 Hz.
        source (str, None): ``metadata["source"]``; None names the file and its licence.
    """
    path = Path(path)
    spec = resolve_robot(robot)
    missing = [name for name in spec.joint_names if name not in LAFAN1_JOINTS]
    if missing:
        raise DatasetError(
            "robot",
            f"robot {spec.name!r} has joints a LAFAN1 G1 file lacks: {missing}; expected the 29-DoF G1",
        )
    frames = read_lafan1_csv(path)
    if len(frames) < 2:
        raise DatasetError("file", f"{path} has a single frame; velocities need at least 2")
    split_points = np.array([0, len(frames)], dtype=np.int64)

    xyzw = frames[:, 3:7]
    norms = np.linalg.norm(xyzw, axis=1)
    norm_error = np.abs(norms - 1.0)
    if (bad := np.flatnonzero(norm_error > QUATERNION_NORM_TOLERANCE)).size:
        raise DatasetError(
            "qpos.quaternion",
            f"{path}: row {int(bad[0]) + 1} has a root quaternion (columns 3-6, qx qy qz qw) of norm "
            f"{norms[bad[0]]:.6g}, expected 1 ± {QUATERNION_NORM_TOLERANCE} ({bad.size} rows off)",
        )
    columns = [7 + LAFAN1_JOINTS.index(name) for name in spec.joint_names]
    joints = frames[:, columns]
    _check_ranges(joints, spec, path)
    quat = continuous_quaternions(xyzw_to_wxyz(xyzw), split_points)
    qpos = np.concatenate([frames[:, :3], quat, joints], axis=1)
    qvel = central_velocity(qpos, split_points, FREQUENCY)
    model = mujoco.MjModel.from_xml_path(str(spec.mjcf_path))
    view = StateView(StateLayout.from_model(model, spec), spec, model, qpos, qvel)
    feet_pos = view.site_positions(spec.feet).copy()

    beyond = np.maximum(spec.joint_low - joints, joints - spec.joint_high).max(axis=0)
    worst = int(np.argmax(beyond))
    up = 1.0 - 2.0 * (quat[:, 1] ** 2 + quat[:, 2] ** 2)  # body z . world z (R[2, 2] of w x y z)
    dataset = TrajectoryDataset(
        qpos=qpos,
        qvel=qvel,
        split_points=split_points,
        feet_pos=feet_pos,
        metadata={
            "format_version": FORMAT_VERSION,
            "robot": spec.name,
            "joint_names": list(spec.joint_names),
            "frequency": FREQUENCY,
            "source": source or f"Unitree LAFAN1_Retargeting_Dataset {path.name}; {LICENCE_NOTE}",
            "lafan1": {
                "file": path.name,
                "frames": len(qpos),
                "quaternion_norm_error_max": float(norm_error.max()),
                "joint_range_excess": {
                    "max": float(max(beyond[worst], 0.0)),
                    "joint": spec.joint_names[worst] if beyond[worst] > 0 else "",
                },
                "base_height_range": [float(qpos[:, 2].min()), float(qpos[:, 2].max())],
                "lowest_foot_median": float(np.median(feet_pos[..., 2].min(axis=1))),
                "pelvis_up_median": float(np.median(up)),
            },
        },
    )
    validate(dataset, robot=spec)
    if frequency is not None and not math.isclose(float(frequency), FREQUENCY, rel_tol=1e-9):
        dataset = resample(dataset, float(frequency))
        validate(dataset, robot=spec)
    return dataset


def _is_name(cell: str) -> bool:
    """A header cell: letters that are not a float spelling (nan, inf, 1e-3)."""
    try:
        float(cell)
    except ValueError:
        return any(c.isalpha() for c in cell)
    return False


def _check_ranges(joints: np.ndarray, spec: RobotSpec, path: Path) -> None:
    """Angles far outside our ranges mean the columns are not where the layout says."""
    beyond = np.maximum(spec.joint_low - joints, joints - spec.joint_high)
    if beyond.max() > JOINT_RANGE_TOLERANCE:
        row, j = np.unravel_index(int(np.argmax(beyond)), beyond.shape)
        low, high = spec.joint_ranges[j]
        column = 7 + LAFAN1_JOINTS.index(spec.joint_names[j])
        raise DatasetError(
            "joints",
            f"{path}: row {int(row) + 1}: {spec.joint_names[j]} (column {column}) "
            f"is {joints[row, j]:.4f} rad, {beyond[row, j]:.3f} beyond its range [{low}, {high}] (tolerance "
            f"{JOINT_RANGE_TOLERANCE}); are the columns shifted? Expected x y z qx qy qz qw, then "
            f"{', '.join(LAFAN1_JOINTS[:3])}, ...",
        )

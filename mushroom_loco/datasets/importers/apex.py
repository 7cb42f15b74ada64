"""Importer of the APEX authors' quadruped reference motions (CSV) into a :class:`TrajectoryDataset`.

APEX: Sood et al., "APEX: Action Priors Enable Efficient Exploration for Skill Imitation on
Articulated Robots", arXiv:2505.10022 (2025); data in ``imitation_data/`` of marmotlab/APEX (MIT,
© 2024 MARMot Lab @ NUS-ME). APEX reads the files with pandas, one row per 50 Hz policy step, and
slices them by column position; this importer checks the header by name instead.

Layout (40 columns; 52-column files append ``APEX_WORLD_FOOT_COLUMNS``), legs 1-4 = FL, FR, RL, RR:

=========================  ===================================================================
``vx vy vz wx wy wz``      base linear / angular velocity, BODY frame (m/s, rad/s); kept only
                           for comparison: qvel is recomputed from qpos (they are not exact
                           derivatives of the stored poses)
``base1 shoulder1 elbow1``  joint angles of leg k (hip abduction, thigh, calf) in rad, with the
``... elbow4``             Go2 URDF's axes (hip +x, thigh and calf +y), the same as our MJCF
``com_vx com_vy com_wz``   velocity command (m/s, m/s, rad/s), stored as ``goals``
``height``                 base-origin height above the ground (m)
``e1x ... e4z``            foot centres relative to the base origin in the heading frame (m)
``com_x com_y``            base x, y in the world (m); named ``x_pos y_pos`` in 52-column files
``quat_x ... quat_w``      base orientation, scalar-last
``e1x_wf ... e4z_wf``      (52 columns only) world foot centres, used as a cross-check
=========================  ===================================================================

The heading frame is APEX's ``quat_apply_yaw``: the base quaternion with its x, y parts zeroed and
renormalized (the twist about world z), which is not the same as the Euler yaw when the base rolls
or pitches.

Conversion: qpos = (com_x, com_y, height, quaternion as w x y z, normalized and sign-continuous,
joints reordered by name into the robot spec's order). qvel is central finite differences of qpos
at 50 Hz (world-frame linear, body-frame angular, joints), so the dataset passes ``validate``'s
velocity check. A jump of the base by more than ``RESET_DISTANCE`` in one step is a reset (the
clips loop) and starts a new trajectory; trajectories shorter than ``MIN_TRAJECTORY_ROWS`` are
dropped and listed in ``metadata["apex"]["dropped_rows"]`` (every 1001-row file of the APEX repo
ends with one such row, whose foot columns are not in the heading frame).
``feet_pos`` = (com_x, com_y, height) + R_heading · e_k, the CSV's own (retargeting target) feet,
which differ from the forward kinematics of the joints by the retargeting's IK residual.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from mushroom_loco.datasets.format import FORMAT_VERSION, DatasetError, TrajectoryDataset
from mushroom_loco.datasets.importers.motion_math import central_velocity, continuous_quaternions
from mushroom_loco.datasets.io import save_dataset
from mushroom_loco.datasets.validation import validate
from mushroom_loco.robots import RobotSpec, get_robot
from mushroom_loco.rotations import xyzw_to_wxyz

APEX_LEGS = ("FL", "FR", "RL", "RR")
"""Leg k + 1 of the CSV columns (``base1``, ``e1x``, ...) is ``APEX_LEGS[k]``."""
APEX_LEG_JOINTS = (("base", "hip"), ("shoulder", "thigh"), ("elbow", "calf"))
"""(CSV column prefix, our joint name part) per leg joint: ``base2`` is ``FR_hip_joint``."""

APEX_COLUMNS: tuple[str, ...] = (
    ("vx", "vy", "vz", "wx", "wy", "wz")
    + tuple(f"{prefix}{k}" for k in range(1, 5) for prefix, _ in APEX_LEG_JOINTS)
    + ("com_vx", "com_vy", "com_wz", "height")
    + tuple(f"e{k}{axis}" for k in range(1, 5) for axis in "xyz")
    + ("com_x", "com_y", "quat_x", "quat_y", "quat_z", "quat_w")
)
"""The 40 columns of every Go2 file, in file order (see the module docstring for their meaning)."""
APEX_WORLD_FOOT_COLUMNS: tuple[str, ...] = tuple(f"e{k}{axis}_wf" for k in range(1, 5) for axis in "xyz")
"""Columns 40-51 of the 52-column files: world foot centres."""
COLUMN_ALIASES = {"x_pos": "com_x", "y_pos": "com_y"}
"""Header names of the 52-column files for the base x, y columns."""
GOAL_COLUMNS = ("com_vx", "com_vy", "com_wz")

FREQUENCY = 50.0  # Hz: one row per APEX env step (sim dt 0.005 s × decimation 4)
RESET_DISTANCE = 0.5  # m of horizontal base motion in one row (25 m/s) that can only be a reset
MIN_TRAJECTORY_ROWS = 3  # shorter pieces between resets are dropped
WORLD_FOOT_TOLERANCE = 1e-3  # m between the *_wf columns and (base + R_heading e_k); files agree to 1e-6
APEX_FOLDERS = ("animal_mocap", "gait_switch", "walk_these_ways", "others")  # of APEX's imitation_data/


def read_apex_columns(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """The columns of an APEX CSV by name (``APEX_COLUMNS`` plus, if present, the world-foot ones).

    Every value must be a finite number. The one tolerated gap: in a 52-column file a row may carry
    only the first 40 values (``gait_switch/amble_pronk_pace_trot_canter.csv`` does from row 1200 on);
    its world-foot entries are NaN, as pandas gives APEX. Raises :class:`DatasetError` whose
    ``field`` is the offending column (or ``"header"`` / ``"file"``).
    """
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as f:
            rows = [row for row in csv.reader(f) if row]
    except UnicodeDecodeError as err:
        raise DatasetError("file", f"{path} is not a UTF-8 text file ({err}); expected an APEX CSV") from None
    if not rows:
        raise DatasetError("header", f"{path} is empty; expected the header line {','.join(APEX_COLUMNS)}")
    if _all_numbers(rows[0]):
        raise DatasetError(
            "header",
            f"{path} has no header line (its first row is {len(rows[0])} numbers); an APEX CSV starts with "
            f"{','.join(APEX_COLUMNS[:3])},...{_headerless_hint(len(rows[0]))}",
        )
    names = _check_header([name.strip() for name in rows[0]], path)
    n_cols = len(names)
    if len(rows) == 1:
        raise DatasetError("file", f"{path} has a header but no data rows")
    values = np.full((len(rows) - 1, n_cols), np.nan)
    for i, row in enumerate(rows[1:]):
        if len(row) != n_cols and not (n_cols > len(APEX_COLUMNS) and len(row) == len(APEX_COLUMNS)):
            if len(row) > n_cols:
                raise DatasetError(
                    "header", f"data row {i} of {path} has {len(row)} values for {n_cols} columns"
                )
            raise DatasetError(
                names[len(row)],
                f"data row {i} of {path} has {len(row)} values for {n_cols} columns: no value for "
                f"{names[len(row)]!r} onward (a column missing from the data but not from the header?)",
            )
        for j, text in enumerate(row):
            try:
                value = float(text)
            except ValueError:
                raise DatasetError(names[j], f"data row {i} of {path}: {text!r} is not a number") from None
            if not math.isfinite(value):
                raise DatasetError(names[j], f"data row {i} of {path}: {text!r} is not finite")
            values[i, j] = value
    return {name: values[:, j] for j, name in enumerate(names)}


def _all_numbers(row: list[str]) -> bool:
    try:
        [float(cell) for cell in row]
    except ValueError:
        return False
    return True


def _headerless_hint(n_columns: int) -> str:
    """Point a headerless file at the importer that reads it (LAFAN1's G1 CSVs have 36 columns)."""
    from mushroom_loco.datasets.importers.lafan1 import N_COLUMNS as LAFAN1_COLUMNS

    if n_columns == LAFAN1_COLUMNS:
        return f"; {n_columns} columns without a header is a LAFAN1 G1 motion: use --format lafan1"
    return "; for another format pass --format (mushroom-loco import --list)"


def _check_header(header: list[str], path: Path) -> list[str]:
    """Header names with the aliases resolved; raise naming the first column that does not fit."""
    names = [COLUMN_ALIASES.get(name, name) for name in header]
    with_world_feet = any(name in APEX_WORLD_FOOT_COLUMNS for name in names)
    expected = list(APEX_COLUMNS) + list(APEX_WORLD_FOOT_COLUMNS if with_world_feet else ())
    for j, want in enumerate(expected):
        got = names[j] if j < len(names) else None
        if got == want:
            continue
        if want not in names:
            raise DatasetError(
                want, f"column {want!r} (column {j}) is missing from the header of {path} (found {got!r})"
            )
        raise DatasetError(
            want, f"header of {path} has {got!r} where column {j} should be {want!r} (columns out of order)"
        )
    if len(names) > len(expected):
        raise DatasetError(
            names[len(expected)],
            f"header of {path} has {len(names)} columns, an APEX Go2 file {len(APEX_COLUMNS)} or "
            f"{len(APEX_COLUMNS) + len(APEX_WORLD_FOOT_COLUMNS)}: unexpected column {names[len(expected)]!r}",
        )
    return names


def load_apex_csv(
    path: str | os.PathLike[str], robot: str | RobotSpec = "go2", source: str | None = None
) -> TrajectoryDataset:
    """Read an APEX Go2 CSV as a validated 50 Hz dataset (see the module docstring for the mapping).

    Args:
        path (path-like): the CSV file.
        robot (str or RobotSpec, "go2"): quadruped whose joints (``{leg}_{hip,thigh,calf}_joint``) and
            foot sites (``{leg}_foot_site``) receive the data, matched by name.
        source (str, None): ``metadata["source"]``; None writes
            "APEX (marmotlab/APEX) imitation_data/<folder>/<file>, MIT".
    """
    path = Path(path)
    spec = get_robot(robot) if isinstance(robot, str) else robot
    columns = read_apex_columns(path)
    n = len(columns["height"])

    base_pos = np.stack([columns["com_x"], columns["com_y"], columns["height"]], axis=1)
    starts = [0] + [int(i) + 1 for i in np.flatnonzero(_step_distance(base_pos) > RESET_DISTANCE)] + [n]
    kept = [(a, b) for a, b in zip(starts[:-1], starts[1:]) if b - a >= MIN_TRAJECTORY_ROWS]
    if not kept:
        raise DatasetError("file", f"{path} has no run of {MIN_TRAJECTORY_ROWS} rows between resets")
    rows = np.concatenate([np.arange(a, b) for a, b in kept])
    split_points = np.cumsum([0] + [b - a for a, b in kept]).astype(np.int64)

    quat = continuous_quaternions(
        xyzw_to_wxyz(np.stack([columns[f"quat_{c}"] for c in "xyzw"], axis=1))[rows],
        split_points,
        name="quat_x..quat_w",
    )
    joints = np.stack([columns[column] for column in _joint_columns(spec)], axis=1)[rows]
    qpos = np.concatenate([base_pos[rows], quat, joints], axis=1)
    qvel = central_velocity(qpos, split_points, FREQUENCY)

    feet_order = [_apex_leg(site, spec) for site in spec.feet]
    offsets = np.stack(
        [np.stack([columns[f"e{k + 1}{axis}"] for axis in "xyz"], axis=1) for k in feet_order], axis=1
    )[rows]
    feet_pos = base_pos[rows, None, :] + np.einsum("nij,nkj->nki", heading_rotation(quat), offsets)
    if APEX_WORLD_FOOT_COLUMNS[0] in columns:
        _check_world_feet(columns, rows, feet_order, feet_pos, path)

    folder = path.parent.name
    name = f"{folder}/{path.name}" if folder in APEX_FOLDERS else path.name
    dropped = sorted(set(range(n)) - set(rows.tolist()))
    dataset = TrajectoryDataset(
        qpos=qpos,
        qvel=qvel,
        split_points=split_points,
        goals=np.stack([columns[c] for c in GOAL_COLUMNS], axis=1)[rows],
        feet_pos=feet_pos,
        metadata={
            "format_version": FORMAT_VERSION,
            "robot": spec.name,
            "joint_names": list(spec.joint_names),
            "frequency": FREQUENCY,
            "source": source or f"APEX (marmotlab/APEX) imitation_data/{name}, MIT",
            "goal_names": list(GOAL_COLUMNS),
            "apex": {
                "file": path.name,
                "columns": len(columns),
                "source_rows": [[a, b] for a, b in kept],
                "dropped_rows": dropped,
            },
        },
    )
    validate(dataset, robot=spec)
    return dataset


def _step_distance(base_pos: np.ndarray) -> np.ndarray:
    return np.linalg.norm(np.diff(base_pos[:, :2], axis=0), axis=1)


def _joint_columns(spec: RobotSpec) -> list[str]:
    """CSV column of each of the robot's joints, in the spec's order."""
    by_joint = {
        f"{leg}_{part}_joint": f"{prefix}{k + 1}"
        for k, leg in enumerate(APEX_LEGS)
        for prefix, part in APEX_LEG_JOINTS
    }
    missing = [name for name in spec.joint_names if name not in by_joint]
    if missing or len(spec.joint_names) != len(by_joint):
        raise DatasetError(
            "robot",
            f"robot {spec.name!r} is not a quadruped with joints {sorted(by_joint)}; unmatched: {missing}",
        )
    return [by_joint[name] for name in spec.joint_names]


def _apex_leg(site: str, spec: RobotSpec) -> int:
    leg = site.split("_", 1)[0]
    if leg not in APEX_LEGS:
        raise DatasetError("robot", f"foot site {site!r} of robot {spec.name!r} is on none of {APEX_LEGS}")
    return APEX_LEGS.index(leg)


def heading_rotation(quat: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotations about world z by APEX's heading: the twist of ``quat`` (w x y z) about z,
    yaw = 2 atan2(q_z, q_w) (``quat_apply_yaw`` zeroes q_x, q_y and renormalizes)."""
    yaw = 2.0 * np.arctan2(quat[:, 3], quat[:, 0])
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.zeros((len(quat), 3, 3))
    rot[:, 0, 0], rot[:, 0, 1], rot[:, 1, 0], rot[:, 1, 1], rot[:, 2, 2] = c, -s, s, c, 1.0
    return rot


def _check_world_feet(
    columns: dict[str, np.ndarray], rows: np.ndarray, feet_order: list[int], feet_pos: np.ndarray, path: Path
) -> None:
    """The 52-column files' world feet must equal base + R_heading e_k (rows that carry them)."""
    for foot, k in enumerate(feet_order):
        for axis, c in enumerate("xyz"):
            name = f"e{k + 1}{c}_wf"
            world = columns[name][rows]
            present = ~np.isnan(world)
            err = np.abs(world[present] - feet_pos[present, foot, axis])
            if err.size and err.max() > WORLD_FOOT_TOLERANCE:
                worst = int(np.flatnonzero(present)[np.argmax(err)])
                raise DatasetError(
                    name,
                    f"data row {rows[worst]} of {path}: world foot {world[worst]:.4f} m is {err.max():.4g} m "
                    f"off (com_x, com_y, height) + R_heading e{k + 1} (tolerance {WORLD_FOOT_TOLERANCE} m)",
                )


def convert(files: Sequence[str], out: str | os.PathLike[str], robot: str = "go2") -> list[Path]:
    """Convert each ``[NAME=]FILE`` to ``out/NAME.npz`` (NAME defaults to the file's stem)."""
    written = []
    for item in files:
        name, _, file = item.rpartition("=")
        file_path = Path(file)
        dataset = load_apex_csv(file_path, robot=robot)
        written.append(save_dataset(dataset, Path(out) / f"{name or file_path.stem}.npz"))
    return written


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="python -m mushroom_loco.datasets.importers.apex",
        description="Convert APEX Go2 reference CSVs into mushroom_loco .npz datasets.",
    )
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--robot", default="go2", help="robot spec name (default: go2)")
    parser.add_argument("files", nargs="+", metavar="[NAME=]FILE", help="CSV files; NAME= names the clip")
    args = parser.parse_args(argv)
    for path in convert(args.files, args.out, robot=args.robot):
        print(f"{path}: {path.stat().st_size / 1024:.0f} KiB")


if __name__ == "__main__":
    main()

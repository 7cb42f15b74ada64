"""The APEX Go2 CSV importer and the reference clips converted with it.

The CSVs in tests/data/apex/ are row excerpts of the APEX authors' files (see the README there).
The joint order and signs are proven by forward kinematics: our model's feet must land where the
CSV's heading-frame foot columns put them, and each wrong mapping misses by centimetres.
"""

from pathlib import Path

import mujoco
import numpy as np
import pytest

from mushroom_loco.datasets import DatasetError, load_dataset, save_dataset, validate
from mushroom_loco.datasets.importers.apex import (
    APEX_COLUMNS,
    APEX_LEGS,
    APEX_WORLD_FOOT_COLUMNS,
    heading_rotation,
    load_apex_csv,
    read_apex_columns,
)
from mushroom_loco.environments.motion.go2_clips import clip_names, reference_clip
from mushroom_loco.registry import UnknownNameError
from mushroom_loco.robots import get_robot
from mushroom_loco.rotations import quat_to_matrix

DATA = Path(__file__).parent / "data" / "apex"
TROT = DATA / "go2_retarget_trot_rows801-1000.csv"  # 40 columns; ends with the files' post-reset row
PRONK = DATA / "wtw_pronking_rows0-199.csv"  # 52 columns, every row with world feet
SWITCH = DATA / "amble_pronk_pace_trot_canter_rows1150-1299.csv"  # reset after 50 rows, then 40-value rows

GO2 = get_robot("go2")
# Hip layout of the Go1 (hips at ±0.1881, ±0.04675, thigh offset 0.08): the walk-these-ways rows'
# foot columns are exactly its forward kinematics, 1.61 cm from the Go2's.
GO1_HIPS = {"hip": (0.1881, 0.04675), "thigh": 0.08}


def go2_model(go1_hips: bool = False) -> mujoco.MjModel:
    spec = mujoco.MjSpec.from_file(str(GO2.mjcf_path))
    if go1_hips:
        for leg in ("FR", "FL", "RR", "RL"):
            sx = 1.0 if leg[0] == "F" else -1.0
            sy = 1.0 if leg[1] == "L" else -1.0
            spec.body(f"{leg}_hip").pos = [sx * GO1_HIPS["hip"][0], sy * GO1_HIPS["hip"][1], 0.0]
            spec.body(f"{leg}_thigh").pos = [0.0, sy * GO1_HIPS["thigh"], 0.0]
    return spec.compile()


def world_feet(model: mujoco.MjModel, qpos: np.ndarray) -> np.ndarray:
    """(N, 4, 3) foot-site positions (our foot order) by forward kinematics."""
    data = mujoco.MjData(model)
    sites = [model.site(name).id for name in GO2.feet]
    out = np.empty((len(qpos), len(sites), 3))
    for i, q in enumerate(qpos):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        out[i] = data.site_xpos[sites]
    return out


def heading_frame(qpos: np.ndarray, world: np.ndarray) -> np.ndarray:
    """World points relative to the base, in APEX's heading frame: R_heading^T (p - base)."""
    return np.einsum("nji,nkj->nki", heading_rotation(qpos[:, 3:7]), world - qpos[:, None, :3])


def csv_offsets(path: Path, ds) -> np.ndarray:
    """The CSV's e1x..e4z of the rows kept in ``ds``, reordered to our feet."""
    columns = read_apex_columns(path)
    rows = np.concatenate([np.arange(a, b) for a, b in ds.metadata["apex"]["source_rows"]])
    legs = [APEX_LEGS.index(site.split("_")[0]) for site in GO2.feet]
    return np.stack([np.stack([columns[f"e{k + 1}{c}"][rows] for c in "xyz"], -1) for k in legs], 1)


def fk_error(model: mujoco.MjModel, path: Path, ds, qpos: np.ndarray | None = None) -> np.ndarray:
    qpos = ds.qpos if qpos is None else qpos
    return np.linalg.norm(heading_frame(qpos, world_feet(model, qpos)) - csv_offsets(path, ds), axis=-1)


def wrong_mappings(qpos: np.ndarray) -> dict[str, np.ndarray]:
    """qpos with the joints mapped in the ways a converter could get wrong."""
    joints = {name: i for i, name in enumerate(GO2.joint_names, start=7)}

    def swapped(pairs):
        out = qpos.copy()
        for a, b in pairs:
            for part in ("hip", "thigh", "calf"):
                i, j = joints[f"{a}_{part}_joint"], joints[f"{b}_{part}_joint"]
                out[:, [i, j]] = qpos[:, [j, i]]
        return out

    def negated(part):
        out = qpos.copy()
        cols = [i for name, i in joints.items() if f"_{part}_" in name]
        out[:, cols] = -out[:, cols]
        return out

    return {
        "APEX leg order taken as ours": swapped([("FR", "FL"), ("RR", "RL")]),
        "front and rear swapped": swapped([("FR", "RR"), ("FL", "RL")]),
        "hip sign": negated("hip"),
        "thigh sign": negated("thigh"),
        "calf sign": negated("calf"),
    }


# --- (a) forward kinematics proves the joint order and signs -------------------------------------


def test_fk_matches_go1_hip_layout_exactly_on_walk_these_ways_rows():
    # Measured: max 1e-6 m (the CSV's float32) with Go1 hips; each wrong mapping has a median >= 2 cm.
    ds = load_apex_csv(PRONK)
    model = go2_model(go1_hips=True)
    assert fk_error(model, PRONK, ds).max() < 1e-4
    for name, qpos in wrong_mappings(ds.qpos).items():
        assert np.median(fk_error(model, PRONK, ds, qpos)) > 0.01, name


def test_fk_of_go2_model_agrees_with_csv_feet():
    # Measured on these excerpts: pronk max 1.62 cm, median 1.61 cm (the Go1-Go2 hip offset);
    # trot max 9.8 cm, median 4.4 cm (the retargeting's IK residual; whole file: max 10.0, median 4.4);
    # the closest wrong mapping (hip sign) has a median of 11 cm.
    model = go2_model()
    pronk = fk_error(model, PRONK, load_apex_csv(PRONK))
    assert pronk.max() < 0.017
    assert 0.0155 < np.median(pronk) < 0.0165
    trot_ds = load_apex_csv(TROT)
    trot = fk_error(model, TROT, trot_ds)
    assert trot.max() < 0.11
    assert np.median(trot) < 0.05
    for name, qpos in wrong_mappings(trot_ds.qpos).items():
        assert np.median(fk_error(model, TROT, trot_ds, qpos)) > 2 * np.median(trot), name


def test_height_is_the_base_origin_height():
    # Stance feet of the Go2 retarget touch the ground: foot-site z = foot radius (0.022 m);
    # measured min 0.0225, 5th percentile 0.0230 m on these rows.
    ds = load_apex_csv(TROT)
    z = world_feet(go2_model(), ds.qpos)[..., 2]
    assert z.min() == pytest.approx(GO2.legs.foot_radius, abs=1e-3)
    assert np.percentile(z, 5) == pytest.approx(GO2.legs.foot_radius, abs=2e-3)


# --- (b) the dataset ------------------------------------------------------------------------------


@pytest.mark.parametrize("path", [TROT, PRONK, SWITCH], ids=lambda p: p.stem)
def test_import_validates_and_round_trips(path, tmp_path):
    ds = load_apex_csv(path)
    validate(ds, robot=GO2, frequency=50.0)
    assert ds.metadata["source"] == f"APEX (marmotlab/APEX) imitation_data/{path.name}, MIT"
    assert ds.goal_names == ("com_vx", "com_vy", "com_wz")
    assert ds.feet_pos.shape == (len(ds), 4, 3)
    loaded = load_dataset(save_dataset(ds, tmp_path / "clip.npz"), robot=GO2, frequency=50.0)
    for name, arr in ds.row_arrays().items():
        np.testing.assert_array_equal(getattr(loaded, name), arr, err_msg=name)
    np.testing.assert_array_equal(loaded.split_points, ds.split_points)
    assert loaded.metadata == ds.metadata


def test_rows_resets_and_quaternions():
    trot = load_apex_csv(TROT)  # its last row follows a position reset: dropped
    assert len(trot) == 199 and trot.metadata["apex"]["dropped_rows"] == [199]
    switch = load_apex_csv(SWITCH)
    np.testing.assert_array_equal(switch.split_points, [0, 50, 150])
    assert switch.metadata["apex"]["columns"] == 52
    columns = read_apex_columns(TROT)
    xyzw = np.stack([columns[f"quat_{c}"][:199] for c in "xyzw"], axis=1)
    np.testing.assert_allclose(trot.qpos[:, 3:7], np.roll(xyzw, 1, axis=1), atol=1e-5)  # wxyz, normalized
    np.testing.assert_allclose(np.linalg.norm(trot.qpos[:, 3:7], axis=1), 1.0, atol=1e-12)


def test_goals_and_world_feet():
    ds = load_apex_csv(SWITCH)
    columns = read_apex_columns(SWITCH)
    np.testing.assert_array_equal(ds.goals, np.stack([columns[c] for c in ("com_vx", "com_vy", "com_wz")], 1))
    # The 52-value rows carry world feet: they agree with base + R_heading e_k (checked by the importer too).
    legs = [APEX_LEGS.index(site.split("_")[0]) for site in GO2.feet]
    world = np.stack([np.stack([columns[f"e{k + 1}{c}_wf"] for c in "xyz"], -1) for k in legs], 1)
    present = ~np.isnan(world[:, 0, 0])
    assert present.sum() == 50
    np.testing.assert_allclose(ds.feet_pos[present], world[present], atol=1e-6)


def test_linear_velocity_agrees_with_csv_body_velocity():
    # The CSV's vx, vy, vz are body-frame: R v matches our world-frame differences to a few %
    # (measured 2-4 % relative RMS on the whole files); wx..wz only to ~30 %, so not pinned tightly.
    for path in (TROT, PRONK):
        ds = load_apex_csv(path)
        columns = read_apex_columns(path)
        n = len(ds)
        body = np.stack([columns[c][:n] for c in ("vx", "vy", "vz")], 1)
        world = np.einsum("nij,nj->ni", np.array([quat_to_matrix(q) for q in ds.qpos[:, 3:7]]), body)
        lin = np.sqrt(np.mean((ds.qvel[:, :3] - world) ** 2)) / np.sqrt(np.mean(world**2))
        assert lin < 0.06, path.name
        ang = np.stack([columns[c][:n] for c in ("wx", "wy", "wz")], 1)
        assert np.corrcoef(ds.qvel[:, 5], ang[:, 2])[0, 1] > 0.9, path.name  # body-frame yaw rate


# --- (c) malformed files --------------------------------------------------------------------------


def edited(tmp_path: Path, edit, source: Path = TROT) -> Path:
    """A copy of ``source`` whose rows (lists of fields, header first) went through ``edit``."""
    rows = [line.split(",") for line in source.read_text().splitlines()]
    path = tmp_path / "edited.csv"
    path.write_text("\n".join(",".join(row) for row in edit(rows)) + "\n")
    return path


def drop_column(name):
    def edit(rows):
        j = rows[0].index(name)
        return [row[:j] + row[j + 1 :] for row in rows]

    return edit


def set_value(row, name, text):
    def edit(rows):
        rows[row + 1][rows[0].index(name)] = text
        return rows

    return edit


@pytest.mark.parametrize(
    "edit, field",
    [
        (drop_column("elbow2"), "elbow2"),  # a joint column missing
        (drop_column("com_wz"), "com_wz"),
        (lambda rows: [["qw" if c == "quat_w" else c for c in rows[0]]] + rows[1:], "quat_w"),
        (lambda rows: [rows[0][:6] + [rows[0][7], rows[0][6]] + rows[0][8:]] + rows[1:], "base1"),
        (lambda rows: [rows[0] + ["extra"]] + rows[1:], "extra"),
        (set_value(5, "shoulder3", "nan"), "shoulder3"),
        (set_value(7, "height", "inf"), "height"),
        (set_value(9, "quat_z", "abc"), "quat_z"),
        (lambda rows: rows[:4] + [rows[4][:-1]] + rows[5:], "quat_w"),  # a row one value short
        (lambda rows: [rows[0]] + [row[:8] + row[9:] for row in rows[1:]], "quat_w"),  # joint values only
        (lambda rows: rows[:4] + [rows[4] + ["0.0"]] + rows[5:], "header"),  # a row one value long
        (lambda rows: [], "header"),
    ],
)
def test_malformed_csv_names_the_column(tmp_path, edit, field):
    with pytest.raises(DatasetError) as err:
        load_apex_csv(edited(tmp_path, edit))
    assert err.value.field == field


def test_world_feet_that_disagree_are_refused(tmp_path):
    path = edited(tmp_path, set_value(3, "e2x_wf", "0.5"), source=PRONK)
    with pytest.raises(DatasetError) as err:
        load_apex_csv(path)
    assert err.value.field == "e2x_wf"


def test_column_names():
    assert len(APEX_COLUMNS) == 40 and len(APEX_WORLD_FOOT_COLUMNS) == 12
    assert read_apex_columns(TROT).keys() == set(APEX_COLUMNS)


# --- (d, e) the shipped clips ----------------------------------------------------------------------

CLIPS = {
    "trot": (1000, 1),
    "pace": (1000, 1),
    "canter": (1000, 1),
    "pronk": (1000, 1),
    "gait_switch": (1611, 4),
}  # rows, trajectories


def test_every_shipped_clip_loads():
    assert set(clip_names()) == set(CLIPS)
    low, high = np.array(GO2.joint_ranges).T
    for name, (rows, trajectories) in CLIPS.items():
        ds = reference_clip(name)
        assert (len(ds), ds.n_trajectories, ds.frequency, ds.robot) == (rows, trajectories, 50.0, "go2")
        assert ds.metadata["source"].startswith("APEX (marmotlab/APEX) imitation_data/")
        joints = ds.qpos[:, 7:]
        assert np.all((joints >= low) & (joints <= high)), f"{name} leaves the Go2 joint ranges"


def test_unknown_clip_lists_the_valid_names():
    with pytest.raises(UnknownNameError, match="canter, gait_switch, pace, pronk, trot"):
        reference_clip("gallop")


@pytest.mark.parametrize(
    "path, clip, first", [(TROT, "trot", 801), (PRONK, "pronk", 0), (SWITCH, "gait_switch", 1150)]
)
def test_shipped_clips_are_what_the_importer_makes(path, clip, first):
    excerpt, shipped = load_apex_csv(path), reference_clip(clip)
    rows = slice(first, first + len(excerpt))
    np.testing.assert_array_equal(excerpt.qpos, shipped.qpos[rows])
    np.testing.assert_array_equal(excerpt.feet_pos, shipped.feet_pos[rows])
    # qvel differs only where the excerpt ends a trajectory the full file continues (one-sided there).
    inner = ~(excerpt.first | excerpt.last)
    np.testing.assert_allclose(excerpt.qvel[inner], shipped.qvel[rows][inner], rtol=0, atol=1e-12)

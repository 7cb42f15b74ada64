"""The G1 importers: Unitree's LAFAN1 retarget CSVs and LocoMuJoCo's early-G1 NPZ.

LAFAN1 is CC BY-NC-ND 4.0, so no file is stored here: ``write_lafan1_csv`` writes one in the exact
layout (36 columns, xyzw quaternion, 6 decimals, no header, no trailing newline) from a known motion
of our own G1, which the import must give back. The LocoMuJoCo file is
tests/data/locomujoco_g1_walk.npz (MIT, see tests/data/README.md).
"""

import json
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from mushroom_loco.cli.main import main
from mushroom_loco.datasets import DatasetError, load_dataset, validate, velocity_consistency
from mushroom_loco.datasets.importers import (
    G1_ARM_JOINTS,
    G1_JOINT_SOURCES,
    G1_LEG_OFFSETS,
    IMPORTERS,
    LAFAN1_COLUMNS,
    LAFAN1_JOINTS,
    LOCOMUJOCO_G1_PELVIS_HEIGHT,
    load_lafan1_csv,
    load_locomujoco_npz,
)
from mushroom_loco.datasets.importers.locomujoco import sole_heights
from mushroom_loco.robots import get_robot

DATA = Path(__file__).parent / "data"
LOCOMUJOCO_G1 = DATA / "locomujoco_g1_walk.npz"
G1 = get_robot("g1")
MODEL = mujoco.MjModel.from_xml_path(str(G1.mjcf_path))
J = {name: i for i, name in enumerate(G1.joint_names)}


def site_positions(qpos: np.ndarray, sites=G1.feet) -> np.ndarray:
    data = mujoco.MjData(MODEL)
    ids = [MODEL.site(name).id for name in sites]
    out = np.empty((len(qpos), len(ids), 3))
    for i, q in enumerate(qpos):
        data.qpos[:] = q
        mujoco.mj_kinematics(MODEL, data)
        out[i] = data.site_xpos[ids]
    return out


# --- LAFAN1 ------------------------------------------------------------------------------------


def true_motion(t: np.ndarray) -> tuple[np.ndarray, Rotation, np.ndarray, np.ndarray, np.ndarray]:
    """Root position, orientation, joints (spec order) at times t, and their exact rates."""
    w = 2 * np.pi * 1.0
    pos = np.stack([0.8 * t, 0.05 * np.sin(0.5 * w * t), 0.76 + 0.02 * np.sin(2 * w * t)], 1)
    dpos = np.stack([0.8 + 0 * t, 0.025 * w * np.cos(0.5 * w * t), 0.04 * w * np.cos(2 * w * t)], 1)
    rpy = np.stack([0.05 * np.sin(w * t), 0.08 + 0.03 * np.cos(w * t), 0.4 * t], 1)  # turning
    rot = Rotation.from_euler("xyz", rpy)
    home = np.asarray(G1.default_pose)
    amplitude = np.zeros(G1.n_joints)
    phase = np.zeros(G1.n_joints)
    for side, shift in (("left", 0.0), ("right", np.pi)):
        for name, a in (("hip_pitch", 0.4), ("knee", 0.5), ("ankle_pitch", 0.2), ("shoulder_pitch", 0.3)):
            amplitude[J[f"{side}_{name}_joint"]] = a
            phase[J[f"{side}_{name}_joint"]] = shift
    bias = np.zeros(G1.n_joints)
    bias[[J["left_knee_joint"], J["right_knee_joint"]]] = 0.5  # knees stay bent (range 0 ... 2.88)
    joints = home + bias + amplitude * np.sin(w * t[:, None] + phase)
    djoints = amplitude * w * np.cos(w * t[:, None] + phase)
    return pos, rot, joints, dpos, djoints


def write_lafan1_csv(path: Path, n: int = 91, trailing_newline: bool = False, edit=None) -> dict:
    """A file as Unitree's LAFAN1 retarget CSVs are written (30 FPS); returns the truth."""
    t = np.arange(n) / 30.0
    pos, rot, joints, dpos, djoints = true_motion(t)
    file_joints = np.stack([joints[:, J[name]] for name in LAFAN1_JOINTS], 1)
    rows = np.concatenate([pos, rot.as_quat(), file_joints], 1)  # as_quat: x y z w
    cells = [[f"{v:.6f}" for v in row] for row in rows]
    if edit is not None:
        edit(cells)
    text = "\n".join(",".join(row) for row in cells) + ("\n" if trailing_newline else "")
    path.write_text(text)
    return {"t": t, "pos": pos, "rot": rot, "joints": joints, "dpos": dpos, "djoints": djoints}


@pytest.mark.parametrize("trailing_newline", [False, True])
def test_lafan1_round_trip(tmp_path, trailing_newline):
    path = tmp_path / "walk1_subject1.csv"
    truth = write_lafan1_csv(path, trailing_newline=trailing_newline)
    assert not path.read_text().endswith("\n") or trailing_newline
    ds = load_lafan1_csv(path)
    validate(ds, robot=G1, frequency=30.0)
    assert ds.frequency == 30.0 and len(ds) == 91 and ds.joint_names == G1.joint_names
    np.testing.assert_allclose(ds.qpos[:, :3], truth["pos"], atol=1e-5)
    wxyz = truth["rot"].as_quat()[:, [3, 0, 1, 2]]
    wxyz *= np.sign(wxyz[:, :1])  # the truth has w > 0 (small angles), as the import's first row
    np.testing.assert_allclose(ds.qpos[:, 3:7], wxyz, atol=1e-5)
    np.testing.assert_allclose(ds.qpos[:, 7:], truth["joints"], atol=1e-5)
    assert ds.qpos[0, 7 + J["left_knee_joint"]] == pytest.approx(
        truth["joints"][0, J["left_knee_joint"]], abs=1e-6
    )
    # Central differences at 30 Hz of a 1 Hz motion: within 2 % (measured ~0.7 %) inside the clip.
    inner = slice(1, -1)
    scale = np.abs(truth["djoints"]).max()
    assert np.abs(ds.qvel[inner, 6:] - truth["djoints"][inner]).max() < 0.02 * scale
    assert np.abs(ds.qvel[inner, :3] - truth["dpos"][inner]).max() < 0.02 * np.abs(truth["dpos"]).max()
    h = 1e-6  # exact body-frame angular velocity of the truth
    _, later, *_ = true_motion(truth["t"] + h)
    omega = (truth["rot"].inv() * later).as_rotvec() / h
    assert np.abs(ds.qvel[inner, 3:6] - omega[inner]).max() < 0.02 * np.abs(omega).max()
    assert max(velocity_consistency(ds).values()) < 0.02
    np.testing.assert_allclose(ds.feet_pos, site_positions(ds.qpos), atol=1e-12)
    meta = ds.metadata["lafan1"]
    assert meta["quaternion_norm_error_max"] < 2e-6 and meta["joint_range_excess"]["max"] == 0.0
    assert meta["pelvis_up_median"] > 0.98
    assert "CC BY-NC-ND" in ds.metadata["source"]


def test_lafan1_resample_registry_and_cli(tmp_path):
    path = tmp_path / "walk.csv"
    write_lafan1_csv(path)
    ds = load_lafan1_csv(path, frequency=50.0)
    validate(ds, robot=G1, frequency=50.0)
    assert len(ds) == math.floor(90 / 30 * 50 + 1e-6) + 1 == 151
    via_registry = IMPORTERS.get("lafan1")(path, frequency=50.0)
    np.testing.assert_array_equal(via_registry.qpos, ds.qpos)
    assert "lafan1" in IMPORTERS and "locomujoco" in IMPORTERS
    out = tmp_path / "walk.npz"
    assert main(["import", str(path), "--out", str(out), "--format", "lafan1"]) == 0
    assert load_dataset(out, robot=G1, frequency=30.0).qpos.shape == (91, G1.nq)
    with pytest.raises(DatasetError, match="LAFAN1 G1 file lacks") as err:
        load_lafan1_csv(path, robot="a1")
    assert err.value.field == "robot"
    assert len(LAFAN1_COLUMNS) == 36 and LAFAN1_COLUMNS[3] == "root_qx" and LAFAN1_JOINTS == G1.joint_names


def cell_edits():
    def drop_column(cells):
        del cells[5][10]

    def set_cell(row, col, value):
        return lambda cells: cells[row].__setitem__(col, value)

    def scale_quaternion(cells):
        cells[4][3:7] = [f"{float(v) * 1.1:.6f}" for v in cells[4][3:7]]

    def shift_joints(cells):  # joints written two columns to the right: a knee lands on ankle_roll
        for row in cells:
            row[7:] = ["0.000000", "0.000000"] + row[7:-2]

    def header(cells):
        cells.insert(0, list(LAFAN1_COLUMNS))

    return {
        "column count": (drop_column, "columns", "row 6 has 35 values, expected 36"),
        "text": (set_cell(2, 10, "abc"), "left_knee_joint", r"row 3, column 10: 'abc' is not a number"),
        "NaN": (set_cell(7, 0, "nan"), "root_x", "row 8, column 0: 'nan' is not finite"),
        "inf": (set_cell(7, 35, "inf"), "right_wrist_yaw_joint", "'inf' is not finite"),
        "quaternion": (scale_quaternion, "qpos.quaternion", r"row 5 has a root quaternion .* norm 1.1"),
        "shifted": (shift_joints, "joints", "left_ankle_roll_joint .* columns shifted"),
        "header": (header, "columns", "row 1 looks like a header"),
        "empty": (lambda cells: cells.clear(), "file", "is empty"),
        "one frame": (lambda cells: cells.__delitem__(slice(1, None)), "file", "single frame"),
    }


@pytest.mark.parametrize("case", list(cell_edits()))
def test_lafan1_malformed_files_name_what_was_expected(tmp_path, case):
    edit, field, message = cell_edits()[case]
    path = tmp_path / "bad.csv"
    write_lafan1_csv(path, edit=edit)
    with pytest.raises(DatasetError, match=message) as err:
        load_lafan1_csv(path)
    assert err.value.field == field


# --- LocoMuJoCo: the early G1 -------------------------------------------------------------------

# Their model's leg (loco_mujoco/environments/data/unitree_g1/g1.xml, left side): body, pos, quat, axis.
OLD_LEG = (
    ("hip_pitch", (0, 0.06445, -0.1027), (0.984807, 0, -0.17365, 0), (0, 1, 0)),
    ("hip_roll", (0, 0.0523, 0), (1, 0, 0, 0), (1, 0, 0)),
    ("hip_yaw", (0.01966, -0.0012139, -0.1241), (1, 0, 0, 0), (0, 0, 1)),
    ("knee", (-0.078292, -0.0017335, -0.177225), (0.967714, 0, 0.252052, 0), (0, 1, 0)),
    ("ankle_pitch", (0, 0.0040687, -0.30007), (0.99678, 0, -0.0801788, 0), (0, 1, 0)),
    ("ankle_roll", (0, 0, -0.017558), (1, 0, 0, 0), (1, 0, 0)),
)
ROOT_JOINTS = (
    ("pelvis_tx", "slide", (1, 0, 0)),
    ("pelvis_tz", "slide", (0, 1, 0)),
    ("pelvis_ty", "slide", (0, 0, 1)),
    ("pelvis_tilt", "hinge", (0, -1, 0)),
    ("pelvis_list", "hinge", (1, 0, 0)),
    ("pelvis_rotation", "hinge", (0, 0, 1)),
)


def old_g1_legs() -> mujoco.MjModel:
    """Pelvis and legs of their early G1, with an ankle-roll-frame site where ours has the foot site."""
    spec = mujoco.MjSpec()
    pelvis = spec.worldbody.add_body(name="pelvis", pos=[0, 0, LOCOMUJOCO_G1_PELVIS_HEIGHT])
    for name, kind, axis in ROOT_JOINTS:
        joint_type = mujoco.mjtJoint.mjJNT_SLIDE if kind == "slide" else mujoco.mjtJoint.mjJNT_HINGE
        pelvis.add_joint(name=name, type=joint_type, axis=list(axis))
    pelvis.add_geom(size=[0.05, 0, 0])
    for side, sign in (("left", 1), ("right", -1)):
        parent = pelvis
        for name, pos, quat, axis in OLD_LEG:
            body = parent.add_body(
                name=f"{side}_{name}_link", pos=[pos[0], sign * pos[1], pos[2]], quat=list(quat)
            )
            body.add_joint(name=f"{side}_{name}_joint", axis=list(axis))
            body.add_geom(size=[0.01, 0, 0], mass=0.1)
            parent = body
        parent.add_site(name=f"{side}_foot", pos=[0.035, 0, -0.03])
    return spec.compile()


def raw_g1() -> dict[str, np.ndarray]:
    return dict(np.load(LOCOMUJOCO_G1, allow_pickle=False))


def test_locomujoco_g1_root_chain_and_joint_mapping():
    ds = load_locomujoco_npz(LOCOMUJOCO_G1, robot="g1")
    validate(ds, robot=G1, frequency=500.0)
    raw, meta = raw_g1(), ds.metadata["locomujoco"]
    assert len(ds) == 500 and ds.split_points.tolist() == [0, 500]
    # Their root chain replayed in MuJoCo: the same pelvis orientation and (x, y); z = 0.755 + ty + shift.
    model = old_g1_legs()
    data = mujoco.MjData(model)
    for i in range(0, 500, 20):
        for name, *_ in ROOT_JOINTS:
            data.qpos[model.joint(name).qposadr[0]] = raw[f"q_{name}"][i]
        mujoco.mj_kinematics(model, data)
        assert abs(data.xquat[model.body("pelvis").id] @ ds.qpos[i, 3:7]) == pytest.approx(1.0, abs=1e-12)
        np.testing.assert_allclose(data.xpos[model.body("pelvis").id][:2], ds.qpos[i, :2], atol=1e-12)
    np.testing.assert_allclose(ds.qpos[:, 2], 0.755 + raw["q_pelvis_ty"] + meta["height_shift"])
    # Legs by name plus the zero-pose offsets; torso_joint -> waist yaw; no lumbar; arms at home.
    for name, source in G1_JOINT_SOURCES.items():
        kind = name.removeprefix("left_").removeprefix("right_").removesuffix("_joint")
        np.testing.assert_allclose(
            ds.qpos[:, 7 + J[name]], raw[f"q_{source}"] + G1_LEG_OFFSETS.get(kind, 0.0)
        )
    assert G1_LEG_OFFSETS == pytest.approx(
        {"hip_pitch": -0.1569, "knee": 0.3174, "ankle_pitch": -0.1605}, abs=1e-4
    )
    assert np.all(ds.qpos[:, 7 + J["waist_roll_joint"]] == 0) and np.all(
        ds.qpos[:, 7 + J["waist_pitch_joint"]] == 0
    )
    home = np.asarray(G1.default_pose)[[J[n] for n in G1_ARM_JOINTS]]
    np.testing.assert_array_equal(ds.qpos[:, [7 + J[n] for n in G1_ARM_JOINTS]], np.tile(home, (500, 1)))
    assert "q_lumbar_extension" in meta["ignored_keys"] and "q_left_elbow_roll_joint" in meta["ignored_keys"]
    assert meta["zero_joints"] == ["waist_roll_joint", "waist_pitch_joint"]
    assert 0.9 < meta["dq_scale"] < 1.1  # mocap dq (measured 0.973), 500 Hz


def test_locomujoco_g1_kinematic_mapping_follows_their_legs():
    """Feet relative to the pelvis, ours vs their model: the offsets halve the error of a plain copy."""
    raw = raw_g1()
    model = old_g1_legs()
    data = mujoco.MjData(model)
    frames = range(0, 500, 5)
    theirs = []
    for i in frames:
        for j in range(model.njnt):
            data.qpos[model.jnt_qposadr[j]] = 0.0 if j < 6 else raw[f"q_{model.joint(j).name}"][i]
        mujoco.mj_kinematics(model, data)
        theirs.append(
            data.site_xpos[[model.site("left_foot").id, model.site("right_foot").id]] - data.xpos[1]
        )
    theirs = np.asarray(theirs)
    residual = {}
    for mapping in ("kinematic", "angles"):
        ds = load_locomujoco_npz(LOCOMUJOCO_G1, robot="g1", leg_mapping=mapping)
        qpos = ds.qpos[list(frames)].copy()
        qpos[:, :7] = [0, 0, 0, 1, 0, 0, 0]
        error = site_positions(qpos) - theirs
        residual[mapping] = float(np.sqrt(np.mean((error - error.mean(axis=(0, 1))) ** 2)))
    # Measured: rms 4.9 mm (kinematic) vs 12.1 mm (angles), after removing the constant offset
    # (our longer thigh; the height shift takes it).
    assert residual["kinematic"] < 0.007 and residual["angles"] > 0.01
    with pytest.raises(DatasetError, match="leg_mapping") as err:
        load_locomujoco_npz(LOCOMUJOCO_G1, robot="g1", leg_mapping="ik")
    assert err.value.field == "leg_mapping"


def test_locomujoco_g1_walk_is_plausible():
    ds = load_locomujoco_npz(LOCOMUJOCO_G1, robot="g1")
    meta = ds.metadata["locomujoco"]
    # Constant-speed walk along +x: measured 0.979 m/s over the second.
    speed = np.linalg.norm(ds.qpos[-1, :2] - ds.qpos[0, :2]) * ds.frequency / (len(ds) - 1)
    assert 0.85 < speed < 1.1 and 0.85 < ds.qvel[:, 0].mean() < 1.1
    # Lowest sole on the floor in the median frame by construction; measured shift +0.0324 m
    # (our thigh is 3 cm longer), lowest sole -15.5 mm ... +6.4 mm (their model: -20.7 ... +8.7 mm).
    sole = sole_heights(MODEL, G1, ds.qpos)
    assert abs(np.median(sole.min(axis=1))) < 1e-9
    assert 0.02 < meta["height_shift"] < 0.045
    assert sole.min() > -0.025 and sole.min(axis=1).max() < 0.012
    assert 0.6 < (sole < 0.01).mean() < 0.8  # measured 0.70 (their model 0.71): one foot down or both
    assert ds.feet_pos[..., 2].min() > -0.01 and ds.feet_pos[..., 2].max() < 0.2
    # Knees bent (measured 0.34 ... 1.39), hip pitch swings about -0.32, all joints in range.
    knees = ds.qpos[:, [7 + J["left_knee_joint"], 7 + J["right_knee_joint"]]]
    assert 0.2 < knees.min() and knees.max() < 1.6
    assert -0.5 < ds.qpos[:, 7 + J["left_hip_pitch_joint"]].mean() < -0.1
    assert meta["joint_range_excess"]["max"] == 0.0
    assert np.all(ds.qpos[:, 7:] >= G1.joint_low) and np.all(ds.qpos[:, 7:] <= G1.joint_high)
    assert max(velocity_consistency(ds).values()) < 0.01  # measured 0.0033
    np.testing.assert_allclose(ds.feet_pos, site_positions(ds.qpos), atol=1e-12)


def test_locomujoco_g1_resample_arm_pose_and_registry(tmp_path):
    ds = load_locomujoco_npz(LOCOMUJOCO_G1, robot="g1", frequency=30.0)
    validate(ds, robot=G1, frequency=30.0)
    assert len(ds) == 30  # 499 / 500 s
    via = IMPORTERS.get("locomujoco")(LOCOMUJOCO_G1, robot="g1", frequency=30.0)
    np.testing.assert_array_equal(via.qpos, ds.qpos)
    pose = np.linspace(-0.1, 0.1, 14)
    posed = load_locomujoco_npz(LOCOMUJOCO_G1, robot="g1", arm_pose=pose.tolist())
    np.testing.assert_array_equal(posed.qpos[0, [7 + J[n] for n in G1_ARM_JOINTS]], pose)
    bent = load_locomujoco_npz(LOCOMUJOCO_G1, robot="g1", arm_pose={"left_elbow_joint": 0.5})
    assert bent.qpos[0, 7 + J["left_elbow_joint"]] == 0.5 and bent.qpos[0, 7 + J["right_elbow_joint"]] == 1.28
    assert json.loads(json.dumps(bent.metadata))["locomujoco"]["arm_pose"]["left_elbow_joint"] == 0.5
    for bad, message in [
        (pose[:13].tolist(), "expected 14 values"),
        ({"left_knee_joint": 0.0}, "not arm joints"),
        ({"left_elbow_joint": 3.0}, "outside its range"),
        ("tpose", "expected 'home'"),
    ]:
        with pytest.raises(DatasetError, match=message) as err:
            load_locomujoco_npz(LOCOMUJOCO_G1, robot="g1", arm_pose=bad)
        assert err.value.field == "arm_pose"
    out = tmp_path / "walk.npz"
    assert main(["import", str(LOCOMUJOCO_G1), "--out", str(out), "--option", "robot=g1"]) == 0
    assert load_dataset(out, robot=G1, frequency=500.0).qpos.shape == (500, G1.nq)


def npz_edits():
    def nan(key):
        def edit(d):
            d[key] = d[key].copy()
            d[key][7] = np.nan

        return edit

    def raise_pelvis(d):
        d["q_pelvis_ty"] = d["q_pelvis_ty"] + 0.5

    return {
        "missing leg joint": (lambda d: d.pop("q_left_knee_joint"), "q_left_knee_joint", "no array"),
        "missing torso": (lambda d: d.pop("dq_torso_joint"), "dq_torso_joint", "torso_joint"),
        "missing root": (lambda d: d.pop("q_pelvis_tilt"), "q_pelvis_tilt", "no array 'q_pelvis_tilt'"),
        "NaN": (nan("q_right_hip_pitch_joint"), "q_right_hip_pitch_joint", "sample 7"),
        "length": (
            lambda d: d.update(q_pelvis_rotation=d["q_pelvis_rotation"][:-5]),
            "q_pelvis_rotation",
            "495 samples, expected 500",
        ),
        "height": (raise_pelvis, "q_pelvis_ty", "lowest sole is at a median 0.468 m"),
        "joint range": (
            lambda d: d.update(q_left_ankle_roll_joint=d["q_left_ankle_roll_joint"] + 0.6),
            "q_left_ankle_roll_joint",
            "leaves the joint range by 0.338",
        ),
    }


@pytest.mark.parametrize("case", list(npz_edits()))
def test_locomujoco_g1_malformed_files_name_what_was_expected(tmp_path, case):
    arrays = raw_g1()
    edit, field, message = npz_edits()[case]
    edit(arrays)
    np.savez(tmp_path / "bad.npz", **arrays)
    with pytest.raises(DatasetError, match=message) as err:
        load_locomujoco_npz(tmp_path / "bad.npz", robot="g1")
    assert err.value.field == field


def test_locomujoco_g1_needs_no_keys_of_joints_it_cannot_map(tmp_path):
    arrays = {k: v for k, v in raw_g1().items() if not any(p in k for p in ("lumbar", "shoulder", "elbow"))}
    np.savez(tmp_path / "legs.npz", **arrays)
    ds = load_locomujoco_npz(tmp_path / "legs.npz", robot="g1")
    np.testing.assert_array_equal(ds.qpos, load_locomujoco_npz(LOCOMUJOCO_G1, robot="g1").qpos)
    assert ds.metadata["locomujoco"]["ignored_keys"] == []

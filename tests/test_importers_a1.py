"""The A1 importers (AMP_for_hardware JSON motions, LocoMuJoCo NPZ trajectories) and their registry.

AMP_for_hardware's motions are CC BY-NC 4.0, so none is stored here: ``write_amp_motion`` writes a
file in their exact layout (61-value frames, scalar-last quaternion, trunk-frame feet from forward
kinematics of our A1, trunk-frame forward-difference velocities, 5 decimals, x/y of frame 0 at the
origin) from a known joint and root trajectory, which the import must give back. The LocoMuJoCo
file is tests/data/locomujoco_a1_walk_straight.npz (MIT, see tests/data/README.md).
"""

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from mushroom_loco.datasets import (
    DatasetError,
    finite_difference_velocity,
    load_dataset,
    save_dataset,
    validate,
    velocity_consistency,
)
from mushroom_loco.datasets.importers import (
    AMP_COLUMNS,
    IMPORTERS,
    LEG_ORDERS,
    LOCOMUJOCO_A1_TRUNK_HEIGHT,
    ROOT_OFFSETS,
    load_amp_motion,
    load_locomujoco_npz,
    read_amp_motion,
)
from mushroom_loco.registry import UnknownNameError
from mushroom_loco.robots import get_robot
from mushroom_loco.rotations import quat_to_rpy

DATA = Path(__file__).parent / "data"
LOCOMUJOCO_A1 = DATA / "locomujoco_a1_walk_straight.npz"
APEX_TROT = DATA / "apex" / "go2_retarget_trot_rows801-1000.csv"

A1 = get_robot("a1")
MODEL = mujoco.MjModel.from_xml_path(str(A1.mjcf_path))
FRAME_DURATION = 0.01677  # mocap_motions_a1/
PHASES = {"FR": 0.0, "FL": 0.5, "RR": 0.5, "RL": 0.0}  # a trot


def site_positions(qpos: np.ndarray) -> np.ndarray:
    """(N, 4, 3) world positions of our A1's foot sites (spec order FR, FL, RR, RL)."""
    data = mujoco.MjData(MODEL)
    sites = [MODEL.site(name).id for name in A1.feet]
    out = np.empty((len(qpos), 4, 3))
    for i, q in enumerate(qpos):
        data.qpos[:] = q
        mujoco.mj_kinematics(MODEL, data)
        out[i] = data.site_xpos[sites]
    return out


def true_motion(n: int, dt: float) -> tuple[np.ndarray, Rotation, np.ndarray]:
    """Root positions (n, 3), orientations, joints (n, 12) in our spec order: a trot-like sway."""
    t = np.arange(n) * dt
    pos = np.stack([0.4 * t, 0.03 * np.sin(2 * np.pi * 0.8 * t), 0.30 + 0.01 * np.sin(4 * np.pi * t)], 1)
    rpy = np.stack([0.05 * np.sin(4 * np.pi * t), 0.04 * np.cos(4 * np.pi * t), 0.6 * t], 1)
    rot = Rotation.from_euler("xyz", rpy)  # extrinsic x-y-z = yaw, pitch, roll applied to the body
    joints = np.empty((n, 12))
    for j, name in enumerate(A1.joint_names):
        leg, part = name.split("_")[:2]
        phase = 2 * np.pi * (2.0 * t + PHASES[leg])
        amplitude = {"hip": 0.08, "thigh": 0.3, "calf": 0.35}[part]
        joints[:, j] = A1.default_pose[j] + amplitude * np.sin(phase + (0.0 if part != "calf" else 1.0))
    return pos, rot, joints


def write_amp_motion(
    path: Path,
    legs: tuple[str, ...] = LEG_ORDERS["isaac"],
    n: int = 40,
    dt: float = FRAME_DURATION,
    flip_from: int | None = None,
    root_offset: tuple[float, float, float] = (0.0, 0.0, 0.0),
    edit_joints=None,
) -> dict[str, np.ndarray]:
    """A motion file as AMP_for_hardware's retarget_kp_motions.py writes it; returns the truth.

    ``flip_from``: from this frame on the stored quaternions are negated (the files are not
    sign-standardised) and the frame before carries the writer's angular-velocity spike.
    ``root_offset``: the stored root sits there on the trunk (the legacy files' CoM), the feet
    relative to it. ``edit_joints(joints)`` changes the true joint angles in place first.
    """
    pos, rot, joints = true_motion(n + 1, dt)  # the writer drops the last pose (velocities need it)
    if edit_joints is not None:
        edit_joints(joints)
    pos[:, :2] -= pos[0, :2]
    origin = pos.copy()
    pos = pos + rot.as_matrix() @ np.asarray(root_offset)
    qpos = np.zeros((n + 1, A1.nq))
    qpos[:, 3] = 1.0
    qpos[:, 7:] = joints
    toe = site_positions(qpos) - np.asarray(root_offset)  # identity base: trunk-frame feet from the root
    slot = [legs.index(name.split("_")[0]) for name in A1.joint_names]  # file slot of each joint's leg
    file_joints = np.empty_like(joints)
    for j, name in enumerate(A1.joint_names):
        file_joints[:, 3 * slot[j] + ("hip", "thigh", "calf").index(name.split("_")[1])] = joints[:, j]
    file_toe = np.empty((n + 1, 12))
    for k, site in enumerate(A1.feet):
        s = legs.index(site.split("_")[0])
        file_toe[:, 3 * s : 3 * s + 3] = toe[:, k]
    mats = rot.as_matrix()
    lin = np.einsum("nji,nj->ni", mats[:-1], np.diff(pos, axis=0)) / dt
    ang = (rot[:-1].inv() * rot[1:]).as_rotvec() / dt
    quat = rot.as_quat()  # x y z w
    if flip_from is not None:
        quat[flip_from:] *= -1.0
        ang[flip_from - 1] = [0.0, 0.0, 280.0]
    frames = np.concatenate(
        [
            pos[:-1],
            quat[:-1],
            file_joints[:-1],
            file_toe[:-1],
            lin,
            ang,
            np.diff(file_joints, axis=0) / dt,
            np.diff(file_toe, axis=0) / dt,
        ],
        axis=1,
    )
    assert frames.shape == (n, 61)
    motion = {
        "LoopMode": "Wrap",
        "FrameDuration": dt,
        "EnableCycleOffsetPosition": True,
        "EnableCycleOffsetRotation": True,
        "MotionWeight": 1.5,
        "Frames": [[round(float(v), 5) for v in frame] for frame in frames],
    }
    path.write_text(json.dumps(motion, indent=1))
    return {
        "pos": pos[:-1],
        "origin": origin[:-1],
        "quat_xyzw": rot.as_quat()[:-1],
        "joints": joints[:-1],
        "toe": toe[:-1],
    }


def edit_motion(src: Path, dst: Path, edit) -> Path:
    motion = json.loads(src.read_text())
    edit(motion)
    dst.write_text(json.dumps(motion))
    return dst


# --- AMP_for_hardware ------------------------------------------------------------------------


@pytest.mark.parametrize("order", ["isaac", "pybullet"])
def test_amp_import_recovers_the_motion_and_its_leg_order(tmp_path, order):
    path = tmp_path / f"trot_{order}.txt"
    truth = write_amp_motion(path, LEG_ORDERS[order], flip_from=25)
    ds = load_amp_motion(path)
    meta = ds.metadata["amp_for_hardware"]
    assert meta["leg_order"] == list(LEG_ORDERS[order])
    assert ds.frequency == pytest.approx(1 / FRAME_DURATION)
    assert meta["motion_weight"] == 1.5 and meta["loop_mode"] == "Wrap"
    validate(ds, robot=A1, frequency=1 / FRAME_DURATION)
    # Joints by name in our order, root as stored (5 decimals), quaternion w x y z and sign-continuous.
    np.testing.assert_allclose(ds.qpos[:, 7:], truth["joints"], atol=6e-6)
    np.testing.assert_allclose(ds.qpos[:, :3], truth["pos"], atol=6e-6)
    dots = np.abs(np.sum(ds.qpos[:, [4, 5, 6, 3]] * truth["quat_xyzw"], axis=1))
    np.testing.assert_allclose(dots, 1.0, atol=1e-8)
    assert ds.qpos[0, 3] > 0 and np.all(np.sum(ds.qpos[1:, 3:7] * ds.qpos[:-1, 3:7], axis=1) > 0)
    # FK of the imported joint angles reproduces the file's feet (measured: max 7.9e-6 m, the rounding).
    fk = site_positions(ds.qpos)
    assert np.linalg.norm(fk - ds.feet_pos, axis=-1).max() < 5e-5
    assert meta["fk_error_max"] < 5e-5
    # qvel is consistent with qpos, also across the quaternion flip (the file's spike is ignored).
    assert max(velocity_consistency(ds).values()) < 0.02
    assert np.abs(ds.qvel[:, 3:6]).max() < 5.0


def test_amp_wrong_leg_order_fails_forward_kinematics(tmp_path):
    path = tmp_path / "trot.txt"
    write_amp_motion(path, LEG_ORDERS["isaac"])
    for wrong in ("pybullet", ("RL", "RR", "FL", "FR")):  # left/right swapped; front/rear swapped
        with pytest.raises(DatasetError, match="misses its foot positions") as err:
            load_amp_motion(path, leg_order=wrong)
        assert err.value.field == "toe_pos_local"
    # Measured: a foot read from another leg misses by 0.26 m (left/right) to 0.45 m; FK tolerance 0.03.
    ds = load_amp_motion(path, leg_order="FL FR RL RR")
    assert ds.metadata["amp_for_hardware"]["leg_order"] == ["FL", "FR", "RL", "RR"]


def test_amp_legacy_root_at_the_trunk_com_is_read_as_the_com(tmp_path):
    """mocap_motions/ and hopturn/ store the A1 URDF's trunk CoM as the root: read as an origin every
    foot misses by the constant 1.29 cm; read as the CoM the base and the feet come back exact."""
    path = tmp_path / "legacy_trot.txt"
    truth = write_amp_motion(path, LEG_ORDERS["pybullet"], root_offset=ROOT_OFFSETS["com"])
    ds = load_amp_motion(path)
    meta = ds.metadata["amp_for_hardware"]
    assert meta["root"] == "com" and meta["leg_order"] == list(LEG_ORDERS["pybullet"])
    assert meta["fk_error_max"] < 5e-5
    np.testing.assert_allclose(ds.qpos[:, :3], truth["origin"], atol=2e-5)
    assert np.linalg.norm(site_positions(ds.qpos) - ds.feet_pos, axis=-1).max() < 5e-5
    as_origin = load_amp_motion(path, root="origin")
    miss = as_origin.metadata["amp_for_hardware"]["fk_error_median"]
    assert miss == pytest.approx(np.linalg.norm(ROOT_OFFSETS["com"]), abs=1e-3)  # 0.0129 m
    # A file of the trunk origin stays read as the origin.
    write_amp_motion(tmp_path / "a1.txt")
    assert load_amp_motion(tmp_path / "a1.txt").metadata["amp_for_hardware"]["root"] == "origin"
    with pytest.raises(DatasetError, match="'auto' or one of") as err:
        load_amp_motion(path, root="pelvis")
    assert err.value.field == "root"


def test_amp_joint_past_its_range_is_kept_reported_and_warned(tmp_path):
    path = tmp_path / "knee.txt"
    calf = A1.joint_names.index("FR_calf_joint")
    low = A1.joint_ranges[calf][0]

    def past_the_stop(joints):  # the knee swings up to 0.27 rad beyond its stop, as a legacy file's
        joints[:, calf] += low - 0.27 - joints[:-1, calf].min()

    truth = write_amp_motion(path, edit_joints=past_the_stop)
    with pytest.warns(UserWarning, match=r"FR_calf_joint leaves its range .* by up to 0\.27"):
        ds = load_amp_motion(path)
    excess = ds.metadata["amp_for_hardware"]["joint_limit_excess"]
    assert excess["FR_calf_joint"] == pytest.approx(0.27, abs=1e-4)
    np.testing.assert_allclose(ds.qpos[:, 7 + calf], truth["joints"][:, calf], atol=6e-6)  # kept, not clipped


def test_amp_resample_and_round_trip(tmp_path):
    path = tmp_path / "trot.txt"
    write_amp_motion(path, n=60)
    ds = load_amp_motion(path, frequency=50.0)
    assert ds.frequency == 50.0 and ds.metadata["resampled_from"][0]["frequency"] == pytest.approx(
        59.63, 1e-3
    )
    validate(ds, robot=A1, frequency=50.0)
    assert len(ds) == int(59 * FRAME_DURATION * 50) + 1
    # Splined feet stay on the FK of the splined joints (measured 3.8e-5 m).
    assert np.linalg.norm(site_positions(ds.qpos) - ds.feet_pos, axis=-1).max() < 2e-4
    back = load_dataset(save_dataset(ds, tmp_path / "trot.npz"), robot=A1, frequency=50.0)
    for name in ("qpos", "qvel", "feet_pos", "split_points"):
        np.testing.assert_array_equal(getattr(back, name), getattr(ds, name))
    assert back.metadata == ds.metadata


def test_amp_velocities_catch_a_wrong_frame_duration(tmp_path):
    path = tmp_path / "legacy.txt"
    write_amp_motion(path, LEG_ORDERS["pybullet"], dt=0.021)
    bad = edit_motion(path, tmp_path / "bad.txt", lambda m: m.update(FrameDuration=0.01677))
    with pytest.raises(DatasetError, match="frame duration they imply is 0.021") as err:
        load_amp_motion(bad)
    assert err.value.field == "FrameDuration"


def frame_edits():
    def truncate_last(m):
        m["Frames"][-1] = m["Frames"][-1][:50]

    def wrong_width(m):
        m["Frames"] = [frame[:49] for frame in m["Frames"]]

    def nan_joint(m):
        m["Frames"][3][7 + 4] = float("nan")

    def text_value(m):
        m["Frames"][0][2] = "0.3"

    return {
        "truncated frame": (
            truncate_last,
            "Frames",
            r"frame 39 of 40 has 50 values, expected 61.*toe_pos_local",
        ),
        "wrong width": (wrong_width, "Frames", r"frame 0 of 40 has 49 values, expected 61 \(root_pos 3,"),
        "NaN": (nan_joint, "joint_pos.leg1.thigh", "frame 3: nan is not finite"),
        "string": (text_value, "root_pos.z", "frame 0: '0.3' is not a number"),
        "missing Frames": (lambda m: m.pop("Frames"), "Frames", "has no key 'Frames'"),
        "missing FrameDuration": (lambda m: m.pop("FrameDuration"), "FrameDuration", "FrameDuration, Frames"),
        "zero duration": (lambda m: m.update(FrameDuration=0), "FrameDuration", "must be > 0"),
        "one frame": (lambda m: m.update(Frames=m["Frames"][:1]), "Frames", "single frame"),
        "zero quaternion": (
            lambda m: m["Frames"][5].__setitem__(slice(3, 7), [0, 0, 0, 0]),
            "root_rot.w",
            "frame 5 has root_rot of norm 0",
        ),
    }


@pytest.mark.parametrize("case", list(frame_edits()))
def test_amp_malformed_files_name_what_was_expected(tmp_path, case):
    good = tmp_path / "good.txt"
    write_amp_motion(good)
    edit, field, message = frame_edits()[case]
    bad = edit_motion(good, tmp_path / "bad.txt", edit)
    with pytest.raises(DatasetError, match=message) as err:
        load_amp_motion(bad)
    assert err.value.field == field


def test_amp_unreadable_files_and_unmappable_robots(tmp_path):
    good = tmp_path / "good.txt"
    write_amp_motion(good)
    cut = tmp_path / "cut.txt"
    cut.write_text(good.read_text()[:5000])  # a download cut short
    with pytest.raises(DatasetError, match="not valid JSON.*truncated") as err:
        read_amp_motion(cut)
    assert err.value.field == "file"
    (tmp_path / "list.txt").write_text("[1, 2]")
    with pytest.raises(DatasetError, match="expected an object"):
        read_amp_motion(tmp_path / "list.txt")
    with pytest.raises(DatasetError, match="unknown robot 'b2'; expected one of: a1, g1, go2") as err:
        load_amp_motion(good, robot="b2")
    assert err.value.field == "robot"
    with pytest.raises(DatasetError, match="not a quadruped with the 12 joints") as err:
        load_amp_motion(good, robot="g1")
    assert err.value.field == "robot"
    # The Go2's legs take the A1's angles with feet 2.1 cm off (median; max 2.7 cm): within the
    # default tolerance, which is for layout errors (>= 26 cm), not for a tighter one.
    go2 = load_amp_motion(good, robot="go2")
    assert 0.015 < go2.metadata["amp_for_hardware"]["fk_error_median"] < 0.025
    with pytest.raises(DatasetError, match="misses its foot positions by more than 0.01 m"):
        load_amp_motion(good, robot="go2", fk_tolerance=0.01)
    with pytest.raises(DatasetError, match="leg_order"):
        load_amp_motion(good, leg_order="FL FR RL")
    assert len(AMP_COLUMNS) == 61 and AMP_COLUMNS[7] == "joint_pos.leg0.hip"


# --- LocoMuJoCo ------------------------------------------------------------------------------


def locomujoco_root_model() -> mujoco.MjModel:
    """Our A1 with LocoMuJoCo's root instead of the free joint: trunk body at (0, 0, 0.43) carrying
    slides trunk_tx/ty/tz then hinges trunk_list (x), trunk_tilt (y), trunk_rotation (z), the joint
    order of v0.4.1's unitree_a1_torque.xml."""
    spec = mujoco.MjSpec.from_file(str(A1.mjcf_path))
    trunk = spec.body("trunk")
    spec.delete(spec.joint("root"))
    for key in list(spec.keys):  # keyframes are sized for the free joint
        spec.delete(key)
    trunk.pos = [0.0, 0.0, LOCOMUJOCO_A1_TRUNK_HEIGHT]
    for name, kind, axis in [
        ("trunk_tx", mujoco.mjtJoint.mjJNT_SLIDE, [1, 0, 0]),
        ("trunk_ty", mujoco.mjtJoint.mjJNT_SLIDE, [0, 1, 0]),
        ("trunk_tz", mujoco.mjtJoint.mjJNT_SLIDE, [0, 0, 1]),
        ("trunk_list", mujoco.mjtJoint.mjJNT_HINGE, [1, 0, 0]),
        ("trunk_tilt", mujoco.mjtJoint.mjJNT_HINGE, [0, 1, 0]),
        ("trunk_rotation", mujoco.mjtJoint.mjJNT_HINGE, [0, 0, 1]),
    ]:
        trunk.add_joint(name=name, type=kind, axis=axis, limited=mujoco.mjtLimited.mjLIMITED_FALSE)
    return spec.compile()


def test_locomujoco_import_matches_their_root_chain():
    ds = load_locomujoco_npz(LOCOMUJOCO_A1)
    validate(ds, robot=A1, frequency=500.0)
    assert len(ds) == 1500 and ds.split_points.tolist() == [0, 500, 1000, 1500]
    raw = np.load(LOCOMUJOCO_A1, allow_pickle=False)
    # Height = 0.43 + trunk_tz (their trunk body's height): 0.250-0.273 m, standing height 0.27.
    np.testing.assert_allclose(ds.qpos[:, 2], 0.43 + raw["q_trunk_tz"])
    assert 0.24 < ds.qpos[:, 2].min() and ds.qpos[:, 2].max() < 0.28
    # Their model, replayed: the same trunk pose and feet as ours (hinge chain = intrinsic x-y-z).
    model = locomujoco_root_model()
    data = mujoco.MjData(model)
    names = ["trunk_tx", "trunk_ty", "trunk_tz", "trunk_list", "trunk_tilt", "trunk_rotation"]
    names += list(A1.joint_names)
    ours = site_positions(ds.qpos[::25])
    for row, i in enumerate(range(0, 1500, 25)):
        for name in names:
            data.qpos[model.joint(name).qposadr[0]] = raw[f"q_{name}"][i]
        mujoco.mj_kinematics(model, data)
        assert abs(data.xquat[model.body("trunk").id] @ ds.qpos[i, 3:7]) == pytest.approx(1.0, abs=1e-12)
        np.testing.assert_allclose(data.xpos[model.body("trunk").id], ds.qpos[i, :3], atol=1e-12)
        feet = data.site_xpos[[model.site(s).id for s in A1.feet]]
        np.testing.assert_allclose(feet, ours[row], atol=1e-12)
    rpy = quat_to_rpy(ds.qpos[:, 3:7])
    np.testing.assert_allclose(rpy[:, :2], np.stack([raw["q_trunk_list"], raw["q_trunk_tilt"]], 1), atol=1e-3)


def test_locomujoco_motion_is_plausible():
    """Feet on the ground in stance and still there; qvel agrees with qpos; the goal is the walk."""
    ds = load_locomujoco_npz(LOCOMUJOCO_A1)
    feet = site_positions(ds.qpos)
    z = feet[..., 2]
    radius = A1.legs.foot_radius
    # Measured: median foot-centre height 0.0208 m (radius 0.02), min 0.0143 (6 mm soft contact).
    assert abs(np.median(z) - radius) < 2e-3 and z.min() > radius - 0.01
    stance = z < radius + 0.01
    assert 0.5 < stance.mean() < 0.7  # measured 0.605: a walk, 2-3 feet down
    speed = np.linalg.norm(np.diff(feet, axis=0), axis=-1) * ds.frequency
    inside = ~ds.last[:-1]
    planted = stance[:-1] & stance[1:] & inside[:, None]
    assert np.median(speed[planted]) < 0.03  # measured 0.017 m/s while the trunk moves at 0.2 m/s
    # Measured: linear 0.004, angular 0.080, joints 0.097: central differences of rough MPC data at
    # touch-downs (the file's own backward-difference dq score 0.09 too); validation allows 0.3.
    assert max(velocity_consistency(ds).values()) < 0.15
    fd = finite_difference_velocity(ds.qpos[:500], 500.0)
    assert 0.15 < fd[:, 0].mean() < 0.25
    np.testing.assert_allclose(ds.goals, np.tile([1.0, 0.0, 0.51], (1500, 1)), atol=1e-9)
    assert ds.goal_names == ("cos_direction", "sin_direction", "speed")
    assert np.allclose(ds.feet_pos, feet)


def test_locomujoco_resample_and_round_trip(tmp_path):
    ds = load_locomujoco_npz(LOCOMUJOCO_A1, frequency=100.0)
    validate(ds, robot=A1, frequency=100.0)
    assert ds.trajectory_lengths().tolist() == [100, 100, 100]  # 499 / 500 s each
    back = load_dataset(save_dataset(ds, tmp_path / "walk.npz"), robot=A1, frequency=100.0)
    for name in ("qpos", "qvel", "goals", "feet_pos", "split_points"):
        np.testing.assert_array_equal(getattr(back, name), getattr(ds, name))
    assert back.metadata == ds.metadata
    assert "MIT" in ds.metadata["source"]


def npz_edits():
    def drop(key):
        return lambda d: d.pop(key)

    def nan(key):
        def edit(d):
            d[key] = d[key].copy()
            d[key][7] = np.nan

        return edit

    def short(d):
        d["q_RL_calf_joint"] = d["q_RL_calf_joint"][:-3]

    return {
        "missing joint": (drop("q_FR_hip_joint"), "q_FR_hip_joint", "no array 'q_FR_hip_joint'"),
        "missing root": (drop("dq_trunk_tilt"), "dq_trunk_tilt", "no array 'dq_trunk_tilt'"),
        "NaN": (nan("q_trunk_tz"), "q_trunk_tz", "sample 7"),
        "length": (short, "q_RL_calf_joint", "1497 samples, expected 1500"),
        "split points": (
            lambda d: d.update(split_points=np.array([0, 700, 600, 1500])),
            "split_points",
            r"got int64 \[0, 700, 600, 1500\]",
        ),
        "2-d": (lambda d: d.update(q_trunk_tx=d["q_trunk_tx"][:, None]), "q_trunk_tx", "1-d"),
    }


@pytest.mark.parametrize("case", list(npz_edits()))
def test_locomujoco_malformed_files_name_what_was_expected(tmp_path, case):
    arrays = dict(np.load(LOCOMUJOCO_A1, allow_pickle=False))
    edit, field, message = npz_edits()[case]
    edit(arrays)
    np.savez(tmp_path / "bad.npz", **arrays)
    with pytest.raises(DatasetError, match=message) as err:
        load_locomujoco_npz(tmp_path / "bad.npz")
    assert err.value.field == field


def test_locomujoco_wrong_rate_robot_or_file(tmp_path):
    with pytest.raises(
        DatasetError, match=r"dq ≈ 0.5 × the differences of q at 1000 Hz.*sampled at ≈ 500 Hz"
    ) as err:
        load_locomujoco_npz(LOCOMUJOCO_A1, source_frequency=1000.0)
    assert err.value.field == "source_frequency"
    with pytest.raises(DatasetError, match="no LocoMuJoCo root layout for robot 'go2'; known: a1") as err:
        load_locomujoco_npz(LOCOMUJOCO_A1, robot="go2")
    assert err.value.field == "robot"
    with pytest.raises(DatasetError, match="unknown robot") as err:
        load_locomujoco_npz(LOCOMUJOCO_A1, robot="spot")
    (tmp_path / "text.npz").write_text("not a zip")
    with pytest.raises(DatasetError, match="not a readable .npz") as err:
        load_locomujoco_npz(tmp_path / "text.npz")
    assert err.value.field == "file"
    np.savez(tmp_path / "objects.npz", q_trunk_tx=np.array([None, 1.0], dtype=object))
    with pytest.raises(DatasetError, match="without pickle"):
        load_locomujoco_npz(tmp_path / "objects.npz")


# --- registry --------------------------------------------------------------------------------


def test_registry_lists_and_runs_every_importer(tmp_path):
    assert IMPORTERS.names() == ("amp_for_hardware", "apex", "lafan1", "locomujoco")
    for name in IMPORTERS:
        importer = IMPORTERS.get(name)
        assert importer.name == name and importer.description and "\n" not in importer.description
        assert "frequency" in importer.options and "robot" in importer.options
    amp = tmp_path / "trot.txt"
    write_amp_motion(amp)
    for name, path, robot in [("amp_for_hardware", amp, A1), ("locomujoco", LOCOMUJOCO_A1, A1)]:
        ds = IMPORTERS.get(name)(path, frequency=50.0)
        validate(ds, robot=robot, frequency=50.0)
    go2 = IMPORTERS.get("apex")(APEX_TROT, frequency=25.0)
    validate(go2, robot=get_robot("go2"), frequency=25.0)
    with pytest.raises(UnknownNameError, match="expected one of: amp_for_hardware, apex, lafan1, locomujoco"):
        IMPORTERS.get("bvh")
    with pytest.raises(TypeError, match="'locomujoco' takes the options .*frequency.*; got fps"):
        IMPORTERS.get("locomujoco")(LOCOMUJOCO_A1, fps=50)
    with pytest.raises(DatasetError, match="unknown robot") as err:
        IMPORTERS.get("apex")(APEX_TROT, robot="b2")
    assert err.value.field == "robot"

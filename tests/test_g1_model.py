"""The G1 model: mass, joint and motor tables, kinematics, standing, robustness, contacts."""

from math import pi

import mujoco
import numpy as np
import pytest

from mushroom_loco.environments.core.model import build_model
from mushroom_loco.environments.mdp.control import PositionControl
from mushroom_loco.robots.g1 import G1
from mushroom_loco.robots.g1 import spec as g1
from mushroom_loco.robots.statics import StandingController

# Unitree's published G1 table: joint -> (left range in rad, motor class).
TABLE = {
    "hip_pitch": ((-2.5307, 2.8798), "7520-14"),
    "hip_roll": ((-0.5236, 2.9671), "7520-22"),
    "hip_yaw": ((-2.7576, 2.7576), "7520-14"),
    "knee": ((-0.0873, 2.8798), "7520-22"),
    "ankle_pitch": ((-0.8727, 0.5236), "2x5020"),
    "ankle_roll": ((-0.2618, 0.2618), "2x5020"),
    "waist_yaw": ((-2.618, 2.618), "7520-14"),
    "waist_roll": ((-0.52, 0.52), "2x5020"),
    "waist_pitch": ((-0.52, 0.52), "2x5020"),
    "shoulder_pitch": ((-3.0892, 2.6704), "5020"),
    "shoulder_roll": ((-1.5882, 2.2515), "5020"),
    "shoulder_yaw": ((-2.618, 2.618), "5020"),
    "elbow": ((-1.0472, 2.0944), "5020"),
    "wrist_roll": ((-1.9722, 1.9722), "5020"),
    "wrist_pitch": ((-1.6144, 1.6144), "4010"),
    "wrist_yaw": ((-1.6144, 1.6144), "4010"),
}
RIGHT_RANGES = {"hip_roll": (-2.9671, 0.5236), "shoulder_roll": (-2.2515, 1.5882)}
# motor class -> (torque N·m, armature kg·m², kp, kd) as published; speed where published.
MOTOR_TABLE = {
    "7520-14": (88.0, 0.010178, 40.18, 2.558),
    "7520-22": (139.0, 0.025102, 99.10, 6.309),
    "2x5020": (50.0, 0.007219, 28.5, 1.814),
    "5020": (25.0, 0.003610, 14.25, 0.907),
    "4010": (5.0, 0.00425, 16.78, 1.068),
}
SPEED_TABLE = {"7520-14": 32.0, "7520-22": 20.0, "5020": 37.0, "4010": 22.0}
LEG = ("hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll")
ARM = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_roll", "wrist_pitch", "wrist_yaw")
JOINT_NAMES = (
    [f"left_{j}_joint" for j in LEG]
    + [f"right_{j}_joint" for j in LEG]
    + ["waist_yaw_joint", "waist_roll_joint", "waist_pitch_joint"]
    + [f"left_{j}_joint" for j in ARM]
    + [f"right_{j}_joint" for j in ARM]
)
SOLES = ("left_foot", "left_foot_inner", "right_foot", "right_foot_inner")


def table_row(name):
    """(range, motor class) of a spec joint name from the literal table."""
    side, _, joint = name.removesuffix("_joint").partition("_")
    if side not in ("left", "right"):
        joint = name.removesuffix("_joint")
    rng, motor = TABLE[joint]
    if side == "right" and joint in RIGHT_RANGES:
        rng = RIGHT_RANGES[joint]
    return rng, motor


def load():
    return mujoco.MjModel.from_xml_path(str(G1.mjcf_path))


def roll_pitch(quat):
    w, x, y, z = quat
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    return np.degrees(roll), np.degrees(pitch)


def test_total_mass_within_three_percent():
    total = load().body_subtreemass[0]
    assert abs(total - 33.3) / 33.3 < 0.03
    assert abs(total - G1.mass) / G1.mass < 0.03


def test_joint_order_is_spec_order_for_hinges_and_actuators():
    model = load()
    assert G1.joint_names == tuple(JOINT_NAMES)
    assert (G1.nq, G1.nv, model.nq, model.nv, model.nu) == (36, 35, 36, 35, 29)
    assert model.joint(0).name == "root" and model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert [model.joint(i).name for i in range(1, model.njnt)] == JOINT_NAMES
    assert all(model.jnt_type[1:] == mujoco.mjtJoint.mjJNT_HINGE)
    driven = [model.joint(model.actuator_trnid[i, 0]).name for i in range(model.nu)]
    assert driven == JOINT_NAMES
    actuators = [model.actuator(i).name for i in range(model.nu)]
    assert actuators == [n.removesuffix("_joint") for n in JOINT_NAMES]
    assert model.body(model.jnt_bodyid[0]).name == G1.base_body == "pelvis"


def test_joint_ranges_equal_table():
    model = load()
    for i, name in enumerate(G1.joint_names):
        expected, _ = table_row(name)
        np.testing.assert_allclose(model.joint(name).range, expected, atol=1e-9, err_msg=name)
        np.testing.assert_allclose(G1.joint_ranges[i], expected, atol=1e-9, err_msg=name)
        assert model.jnt_limited[model.joint(name).id]


def test_torque_limits_armature_and_speeds_follow_motor_class():
    model = load()
    for i, name in enumerate(G1.joint_names):
        _, motor = table_row(name)
        torque, armature, _, _ = MOTOR_TABLE[motor]
        assert G1.torque_limits[i] == torque and G1.position_force_limits[i] == torque, name
        np.testing.assert_allclose(model.actuator_ctrlrange[i], [-torque, torque], err_msg=name)
        assert model.actuator_ctrllimited[i]
        assert G1.armature[i] == armature, name
        assert model.dof_armature[model.joint(name).dofadr[0]] == pytest.approx(armature, abs=1e-12), name
        if motor in SPEED_TABLE:
            assert G1.velocity_limits[i] == SPEED_TABLE[motor], name


def test_pd_gains_from_reflected_inertia():
    omega = 2 * pi * 10
    for i, name in enumerate(G1.joint_names):
        _, motor = table_row(name)
        _, armature, kp, kd = MOTOR_TABLE[motor]
        assert G1.kp[i] == pytest.approx(armature * omega**2, abs=1e-2), name
        assert G1.kp[i] == pytest.approx(kp, abs=1e-2), name
        assert G1.kd[i] == pytest.approx(kd, abs=1e-3), name


def test_home_keyframe_is_spec_default_and_feet_just_touch_the_floor():
    model = load()
    data = mujoco.MjData(model)
    key = model.key("home")
    np.testing.assert_allclose(key.qpos, G1.default_qpos, atol=1e-12)
    pose = dict(zip(G1.joint_names, G1.default_pose))
    assert pose["left_hip_pitch_joint"] == -0.1 and pose["right_knee_joint"] == 0.3
    assert pose["left_ankle_pitch_joint"] == -0.2 and pose["right_shoulder_pitch_joint"] == 0.2
    assert pose["left_shoulder_roll_joint"] == 0.2 and pose["right_shoulder_roll_joint"] == -0.2
    assert pose["left_elbow_joint"] == 1.28 and pose["right_elbow_joint"] == 1.28
    assert abs(G1.default_base_height - 0.7837) < 2e-3
    data.qpos[:] = G1.default_qpos
    mujoco.mj_kinematics(model, data)
    for name in SOLES:  # both ends of every sole capsule rest on z = 0: flat feet, just touching
        gid = model.geom(name).id
        axis = data.geom_xmat[gid].reshape(3, 3)[:, 2]
        radius, half = model.geom_size[gid, :2]
        for end in (-1.0, 1.0):
            assert data.geom_xpos[gid][2] + end * half * axis[2] - radius == pytest.approx(0.0, abs=1e-4)


def _rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _chain(links, sign):
    """Position and frame of the chain's end relative to its root: Σ R_k·offset_k (y mirrored)."""
    pos, frame = np.zeros(3), np.eye(3)
    for offset, rotation in links:
        pos = pos + frame @ (np.array(offset) * [1.0, sign, 1.0])
        frame = frame @ rotation
    return pos, frame


def _leg_links(sign):
    return [
        (g1.PELVIS_TO_HIP_PITCH, np.eye(3)),
        (g1.HIP_PITCH_TO_HIP_ROLL, _rot_y(-g1.HIP_TILT)),
        (g1.HIP_ROLL_TO_HIP_YAW, np.eye(3)),
        (g1.HIP_YAW_TO_KNEE, _rot_y(g1.HIP_TILT)),
        (g1.KNEE_TO_ANKLE_PITCH, np.eye(3)),
        (g1.ANKLE_PITCH_TO_ANKLE_ROLL, np.eye(3)),
        (g1.ANKLE_ROLL_TO_FOOT_SITE, np.eye(3)),
    ]


def _arm_links(sign, site_offset):
    return [
        (g1.TORSO_TO_SHOULDER_PITCH, _rot_x(sign * g1.SHOULDER_TILT)),
        (g1.SHOULDER_PITCH_TO_SHOULDER_ROLL, _rot_x(-sign * g1.SHOULDER_TILT)),
        (g1.SHOULDER_ROLL_TO_SHOULDER_YAW, np.eye(3)),
        (g1.SHOULDER_YAW_TO_ELBOW, np.eye(3)),
        (g1.ELBOW_TO_WRIST_ROLL, np.eye(3)),
        (g1.WRIST_ROLL_TO_WRIST_PITCH, np.eye(3)),
        (g1.WRIST_PITCH_TO_WRIST_YAW, np.eye(3)),
        (site_offset, np.eye(3)),
    ]


def test_sites_at_zero_pose_match_link_offsets():
    model = load()
    data = mujoco.MjData(model)
    data.qpos[:] = 0.0
    data.qpos[2:4] = (1.0, 1.0)  # pelvis 1 m up, identity orientation, all joints 0
    mujoco.mj_kinematics(model, data)
    pelvis = np.array([0.0, 0.0, 1.0])
    for side, sign in (("left", 1.0), ("right", -1.0)):
        foot, _ = _chain(_leg_links(sign), sign)
        np.testing.assert_allclose(data.site(f"{side}_foot_site").xpos - pelvis, foot, atol=1e-3)
        # the 10° hip tilt cancels: the straight leg hangs vertically below the hip
        assert abs(foot[0] - g1.ANKLE_ROLL_TO_FOOT_SITE[0]) < 2e-3
    waist = (g1.PELVIS_TO_WAIST_YAW, g1.WAIST_YAW_TO_WAIST_ROLL, g1.WAIST_ROLL_TO_TORSO)
    torso, _ = _chain([(offset, np.eye(3)) for offset in waist], 1.0)
    np.testing.assert_allclose(data.body("torso_link").xpos - pelvis, torso, atol=1e-3)
    for side, sign in (("left", 1.0), ("right", -1.0)):
        for site, offset in (("hand", g1.WRIST_YAW_TO_HAND_SITE), ("wrist", g1.WRIST_YAW_TO_WRIST_SITE)):
            expected, frame = _chain(_arm_links(sign, offset), sign)
            relative = data.site(f"{side}_{site}_site").xpos - data.body("torso_link").xpos
            np.testing.assert_allclose(relative, expected, atol=1e-3, err_msg=f"{side}_{site}")
        np.testing.assert_allclose(data.body(f"{side}_wrist_yaw_link").xmat.reshape(3, 3), frame, atol=1e-9)


def test_named_parts_exist_where_the_spec_says():
    model = load()
    for site, body in zip(G1.feet, G1.foot_bodies):
        assert model.body(model.site(site).bodyid[0]).name == body
    for geom, body in zip(G1.foot_geoms, G1.foot_bodies):
        assert model.body(model.geom(geom).bodyid[0]).name == body
    for name in SOLES:
        geom = model.geom(name)
        assert geom.type[0] == mujoco.mjtGeom.mjGEOM_CAPSULE and geom.friction[0] == 0.6
        assert geom.priority[0] > model.geom("floor").priority[0]  # the foot's 0.6 wins over the floor's
    assert G1.hand_bodies == ("left_wrist_yaw_link", "right_wrist_yaw_link")
    assert set(G1.force_sites) == {"left_wrist_site", "right_wrist_site", "left_hand_site", "right_hand_site"}
    for site in G1.force_sites:
        assert model.body(model.site(site).bodyid[0]).name in G1.hand_bodies
    assert model.cam("track").mode[0] == mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM
    floor = model.geom("floor")
    assert floor.type[0] == mujoco.mjtGeom.mjGEOM_PLANE
    assert (floor.contype[0], floor.conaffinity[0]) == (0, 1)
    robot = [i for i in range(model.ngeom) if i != floor.id]
    assert all(model.geom_contype[robot] == 1) and all(model.geom_conaffinity[robot] == 0)
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.opt.timestep == 0.005


def test_excludes_keep_overlapping_links_apart_with_self_collision_on():
    """Switch robot-robot collisions on, parent filtering off: the home pose has no self-contact."""
    spec = mujoco.MjSpec.from_file(str(G1.mjcf_path))
    for geom in spec.geoms:
        if geom.name != "floor":
            geom.conaffinity = 1
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_FILTERPARENT
    model = spec.compile()
    data = mujoco.MjData(model)
    data.qpos[:] = G1.default_qpos
    mujoco.mj_forward(model, data)
    floor = model.geom("floor").id
    self_contacts = [
        (model.geom(c.geom1).name, model.geom(c.geom2).name)
        for c in data.contact[: data.ncon]
        if floor not in (c.geom1, c.geom2)
    ]
    assert self_contacts == []
    excluded = {frozenset((e.bodyname1, e.bodyname2)) for e in spec.excludes}
    for pair in (("pelvis", "left_hip_roll_link"), ("torso_link", "right_shoulder_roll_link")):
        assert frozenset(pair) in excluded  # pelvis-thigh and torso-upper arm are explicit


def test_stands_under_pd_at_home_for_five_seconds():
    """PD at the spec's gains with targets at the home pose, plus the static stance feed-forward
    and a small LQR correction of the targets: the 10 Hz gains alone cannot balance the G1 (see
    robots/g1/spec.py), so the check is that the model stands still, flat-footed, on that PD,
    and rides out a 30 N push on the torso for 0.1 s."""
    model = build_model(G1, PositionControl(G1))
    data = mujoco.MjData(model)
    controller = StandingController(model, data, G1, balance=True)
    home = controller.targets
    feet = [{model.geom(n).id for n in SOLES if n.startswith(side)} for side in ("left", "right")]
    floor = model.geom("floor").id
    torso = model.body("torso_link").id
    heights, tilts, corrections = [], [], []
    for step in range(int(5.0 / model.opt.timestep)):
        data.xfrc_applied[torso, :2] = (30.0, 30.0) if 1.0 <= data.time < 1.1 else (0.0, 0.0)
        controller(model, data)
        if not 1.0 <= data.time < 4.0:  # away from the push
            corrections.append(np.abs(data.ctrl - home).max())
        mujoco.mj_step(model, data)
        heights.append(data.qpos[2])
        tilts.append(np.abs(roll_pitch(data.qpos[3:7])))
        if step % 10 == 0:
            touching = {g for c in data.contact[: data.ncon] for g in (c.geom1, c.geom2)} - {floor}
            assert touching <= feet[0] | feet[1], [model.geom(g).name for g in touching]
            assert touching & feet[0] and touching & feet[1]
    assert 0.72 <= min(heights) and max(heights) <= 0.80, (min(heights), max(heights))
    assert np.max(tilts) < 5.0, np.max(tilts, axis=0)
    assert max(corrections) < 0.05  # at rest the feedback only nudges the home targets (rad)
    assert np.abs(data.qvel).max() < 1e-2  # settled, no jitter


@pytest.mark.parametrize("timestep", [0.005, 1 / 120])
def test_no_nan_after_ten_seconds_of_random_torques(timestep):
    spec = mujoco.MjSpec.from_file(str(G1.mjcf_path))
    spec.option.timestep = timestep
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    rng = np.random.default_rng(0)
    limits = np.array(G1.torque_limits)
    hold = max(1, round(0.01 / timestep))
    for step in range(int(10.0 / timestep)):
        if step % hold == 0:
            data.ctrl[:] = rng.uniform(-limits, limits)
        mujoco.mj_step(model, data)
    assert data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number == 0
    assert np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()
    assert data.time == pytest.approx(10.0, abs=timestep)  # no reset on instability

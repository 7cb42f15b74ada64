"""The Go2 model: mass, joint and torque tables, leg geometry, standing under PD, robustness."""

import mujoco
import numpy as np
import pytest

from mushroom_loco.environments.core.model import build_model
from mushroom_loco.environments.mdp.control import PositionControl, TorqueControl
from mushroom_loco.robots import get_robot
from mushroom_loco.robots.statics import stance_torques

# Unitree's published Go2 numbers (rad, N·m), per leg: hip, thigh, calf.
HIP = (-1.0472, 1.0472)
FRONT_THIGH, REAR_THIGH = (-1.5708, 3.4907), (-0.5236, 4.5379)
CALF = (-2.7227, -0.83776)
TABLE_RANGES = {
    "FR": (HIP, FRONT_THIGH, CALF),
    "FL": (HIP, FRONT_THIGH, CALF),
    "RR": (HIP, REAR_THIGH, CALF),
    "RL": (HIP, REAR_THIGH, CALF),
}
TABLE_TORQUES = (23.7, 23.7, 45.43)
HIP_OFFSET, THIGH_OFFSET, LINK = (0.1934, 0.0465), 0.0955, 0.213


@pytest.fixture(scope="module")
def go2():
    return get_robot("go2")


def test_mass_within_three_percent(go2):
    model = mujoco.MjModel.from_xml_path(str(go2.mjcf_path))
    assert abs(model.body_subtreemass[0] - 15.2) / 15.2 < 0.03


def test_joint_ranges_and_torque_limits_equal_table(go2):
    model = build_model(go2, TorqueControl(go2))
    for i, name in enumerate(go2.joint_names):
        leg, part = name.split("_")[0], i % 3
        np.testing.assert_allclose(model.joint(name).range, TABLE_RANGES[leg][part], atol=1e-9)
        np.testing.assert_allclose(go2.joint_ranges[i], TABLE_RANGES[leg][part], atol=1e-9)
        limit = TABLE_TORQUES[part]
        assert go2.torque_limits[i] == limit
        np.testing.assert_allclose(model.actuator_ctrlrange[i], [-limit, limit])
    assert go2.kp == (20.0,) * 12 and go2.kd == (0.5,) * 12


def test_feet_at_zero_pose_match_leg_geometry(go2):
    model = mujoco.MjModel.from_xml_path(str(go2.mjcf_path))
    data = mujoco.MjData(model)
    data.qpos[:] = 0.0
    data.qpos[2:4] = (1.0, 1.0)  # base 1 m up, identity orientation
    mujoco.mj_kinematics(model, data)
    for leg, foot in zip(("FR", "FL", "RR", "RL"), go2.feet):
        sx = 1.0 if leg[0] == "F" else -1.0
        sy = 1.0 if leg[1] == "L" else -1.0
        expected = np.array([sx * HIP_OFFSET[0], sy * (HIP_OFFSET[1] + THIGH_OFFSET), 1.0 - 2 * LINK])
        np.testing.assert_allclose(data.site(foot).xpos, expected, atol=1e-3)


def test_stands_under_pd_for_five_seconds(go2):
    """PD at the spec gains plus the static stance feed-forward (kp 20 alone sags to ~0.19 m)."""
    model = build_model(go2, PositionControl(go2))
    data = mujoco.MjData(model)
    data.qpos[:] = go2.default_qpos
    dofs = [int(model.joint(name).dofadr[0]) for name in go2.joint_names]
    data.qfrc_applied[dofs] = stance_torques(model, data, go2)
    data.ctrl[:] = go2.default_pose
    feet = {model.geom(name).id for name in go2.foot_geoms}
    floor = model.geom("floor").id
    heights = []
    for step in range(int(5.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
        heights.append(data.qpos[2])
        if step % 20 == 0 and step * model.opt.timestep > 0.2:
            touching = {g for c in data.contact[: data.ncon] for g in (c.geom1, c.geom2)} - {floor}
            assert touching == feet
    assert 0.25 <= min(heights) and max(heights) <= 0.31, (min(heights), max(heights))


def test_no_nan_after_ten_seconds_of_random_torques_at_the_limits(go2):
    model = build_model(go2, TorqueControl(go2))
    data = mujoco.MjData(model)
    data.qpos[:] = go2.default_qpos
    rng = np.random.default_rng(0)
    limits = np.asarray(go2.torque_limits)
    for _ in range(int(10.0 / model.opt.timestep)):
        data.ctrl[:] = rng.choice([-1.0, 1.0], size=12) * limits * rng.uniform(0.5, 1.0, size=12)
        mujoco.mj_step(model, data)
    assert np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()
    assert data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number == 0

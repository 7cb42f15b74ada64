"""The A1 model: mass, joint table, standing under PD, numerical robustness."""

import mujoco
import numpy as np
import pytest

from mushroom_loco.environments import LocoEnv
from mushroom_loco.robots import UnknownRobotError, get_robot

# Unitree's published joint ranges (rad), per leg: hip, thigh, calf.
TABLE_RANGES = [(-0.802851, 0.802851), (-1.0472, 4.18879), (-2.69653, -0.916298)]


@pytest.fixture(scope="module")
def a1():
    return get_robot("a1")


def test_spec_order_and_names(a1):
    assert a1.joint_names[:3] == ("FR_hip_joint", "FR_thigh_joint", "FR_calf_joint")
    assert [n.split("_")[0] for n in a1.joint_names[::3]] == ["FR", "FL", "RR", "RL"]
    assert a1.nq == 19 and a1.nv == 18
    assert np.allclose(a1.default_pose, [0.0, 0.9, -1.8] * 4)


def test_unknown_robot_lists_valid_names():
    with pytest.raises(UnknownRobotError, match="a1"):
        get_robot("spot")


def test_total_mass_within_two_percent(a1):
    model = mujoco.MjModel.from_xml_path(str(a1.mjcf_path))
    total = model.body_subtreemass[0]
    assert abs(total - 12.45) / 12.45 < 0.02
    assert abs(total - a1.mass) / a1.mass < 0.02


def test_joint_ranges_equal_table(a1):
    model = mujoco.MjModel.from_xml_path(str(a1.mjcf_path))
    for i, name in enumerate(a1.joint_names):
        expected = TABLE_RANGES[i % 3]
        np.testing.assert_allclose(model.joint(name).range, expected, atol=1e-9)
        np.testing.assert_allclose(a1.joint_ranges[i], expected, atol=1e-9)


def test_actuators_follow_spec_in_both_modes(a1):
    torque = LocoEnv.make("UnitreeA1.straight.torque")
    np.testing.assert_allclose(torque.model.actuator_ctrlrange, [[-34.0, 34.0]] * 12)
    position = LocoEnv.make("UnitreeA1.straight.position")
    np.testing.assert_allclose(position.model.actuator_gainprm[:, 0], 100.0)
    np.testing.assert_allclose(position.model.actuator_forcerange, [[-33.5, 33.5]] * 12)
    np.testing.assert_allclose(position.model.actuator_ctrlrange, a1.joint_ranges)


def test_stands_under_pd_for_five_seconds():
    env = LocoEnv.make("UnitreeA1.straight.position", seed=0)
    env.reset()
    stand = env.control.action_for_pose(env.robot.default_pose)
    heights, contacts = [], []
    for _ in range(500):  # 5 s at 100 Hz
        _, _, absorbing, _ = env.step(stand)
        assert not absorbing
        heights.append(env.base_height)
        contacts.append(env.foot_contacts())
    heights = np.array(heights)
    assert 0.25 <= heights.min() and heights.max() <= 0.30, (heights.min(), heights.max())
    assert np.all(contacts[50:]), "all four feet must touch the floor once settled"


@pytest.mark.parametrize("control", ["torque", "position"])
def test_no_nan_after_ten_seconds_of_random_actions(control):
    env = LocoEnv.make(f"UnitreeA1.straight.{control}", seed=1)
    env.reset()
    rng = np.random.default_rng(1)
    for _ in range(1000):
        obs, *_ = env.step(rng.uniform(-1.0, 1.0, 12))
    assert np.isfinite(obs).all()
    assert np.isfinite(env.data.qpos).all() and np.isfinite(env.data.qvel).all()
    assert env.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number == 0

"""The rotations module and the floating-base state layout the datasets and the expert use."""

import mujoco
import numpy as np
import pytest

from mushroom_loco.datasets import TrajectoryDataset
from mushroom_loco.kinematics.layout import StateLayout
from mushroom_loco.robots import get_robot
from mushroom_loco.rotations import (
    quat_to_matrix,
    quat_to_rpy,
    rotation_matrix_z,
    rpy_to_matrix,
    yaw_quaternion,
)


@pytest.mark.parametrize("name", ["a1", "go2", "g1"])
def test_floating_base_layout_is_the_models_layout(name: str) -> None:
    robot = get_robot(name)
    model = mujoco.MjModel.from_xml_path(str(robot.mjcf_path))
    from_model = StateLayout.from_model(model, robot)
    floating = StateLayout.floating_base(robot.n_joints)
    for field in ("base_pos", "base_quat", "base_lin_vel", "base_ang_vel", "joint_pos", "joint_vel"):
        np.testing.assert_array_equal(getattr(floating, field), getattr(from_model, field), err_msg=field)
    assert (floating.nq, floating.nv) == (from_model.nq, from_model.nv) == (robot.nq, robot.nv)


def test_dataset_layout_follows_its_joint_count() -> None:
    dataset = TrajectoryDataset(qpos=np.zeros((2, 10)), qvel=np.zeros((2, 9)), split_points=np.array([0, 2]))
    layout = dataset.layout
    np.testing.assert_array_equal(layout.joint_pos, [7, 8, 9])
    np.testing.assert_array_equal(layout.joint_vel, [6, 7, 8])


def test_matrix_helpers_agree() -> None:
    rpy = np.array([0.1, -0.2, 0.7])
    rot = rpy_to_matrix(rpy)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rot.ravel())
    np.testing.assert_allclose(quat_to_matrix(quat), rot, atol=1e-15)
    np.testing.assert_allclose(quat_to_rpy(quat), rpy, atol=1e-15)
    np.testing.assert_allclose(quat_to_matrix(2.0 * quat, normalize=True), rot, atol=1e-15)
    np.testing.assert_allclose(quat_to_matrix(yaw_quaternion(0.7)), rotation_matrix_z(0.7), atol=1e-15)

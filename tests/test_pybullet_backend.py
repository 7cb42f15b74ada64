"""The PyBullet A1 backend reports our MuJoCo conventions: frames, order, signs, time, torques."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pybullet as p
import pytest

from mushroom_loco.expert_generation.backends.pybullet_backend import PyBulletA1Backend
from mushroom_loco.kinematics.pybullet_conventions import (
    PyBulletMapping,
    a1_urdf_joint_name,
    mujoco_to_pybullet,
    pybullet_to_mujoco,
)
from mushroom_loco.robots import get_robot

A1 = get_robot("a1")


@pytest.fixture(scope="module")
def backend():
    sim = PyBulletA1Backend()
    yield sim
    sim.close()


@pytest.fixture(scope="module")
def mj():
    model = mujoco.MjModel.from_xml_path(str(A1.mjcf_path))
    return model, mujoco.MjData(model)


def _identity_frames(mapping: PyBulletMapping) -> PyBulletMapping:
    """The real joint mapping with PyBullet's base frame put on the trunk origin (hand-made cases)."""
    return dataclasses.replace(
        mapping, base_inertial_pos=(0.0, 0.0, 0.0), base_inertial_quat_xyzw=(0, 0, 0, 1)
    )


def _random_qpos(rng: np.random.Generator) -> np.ndarray:
    qpos = A1.default_qpos.copy()
    qpos[0:3] = rng.uniform(-1.0, 1.0, 3) + [0.0, 0.0, 1.0]
    quat = rng.normal(size=4)
    qpos[3:7] = quat / np.linalg.norm(quat)
    qpos[7:] = rng.uniform(A1.joint_low, A1.joint_high)
    return qpos


def test_quaternion_order_and_angular_velocity_frame(backend):
    mapping = _identity_frames(backend.mapping)
    c, s = np.cos(np.pi / 4), np.sin(np.pi / 4)  # 90° yaw
    joints = np.zeros(mapping.n_urdf_joints)
    qpos, qvel = pybullet_to_mujoco(
        [1.0, 2.0, 0.3], [0.0, 0.0, s, c], [0.5, 0.0, 0.0], [1.0, 0.0, 2.0], joints, joints, mapping
    )
    np.testing.assert_allclose(qpos[3:7], [c, 0.0, 0.0, s], atol=1e-12)
    np.testing.assert_allclose(qpos[0:3], [1.0, 2.0, 0.3])
    np.testing.assert_allclose(qvel[0:3], [0.5, 0.0, 0.0])  # linear velocity stays world frame
    # World x is the body's -y after a 90° yaw; z is shared.
    np.testing.assert_allclose(qvel[3:6], [0.0, -1.0, 2.0], atol=1e-12)


def test_conversion_round_trip_with_inertial_base_frame(backend):
    rng = np.random.default_rng(3)
    qpos, qvel = _random_qpos(rng), rng.normal(size=A1.nv)
    pb = mujoco_to_pybullet(qpos, qvel, backend.mapping)
    back_qpos, back_qvel = pybullet_to_mujoco(
        pb.base_pos,
        pb.base_quat_xyzw,
        pb.base_lin_vel_world,
        pb.base_ang_vel_world,
        pb.joint_pos_urdf,
        pb.joint_vel_urdf,
        backend.mapping,
    )
    np.testing.assert_allclose(back_qpos, qpos, atol=1e-12)
    np.testing.assert_allclose(back_qvel, qvel, atol=1e-12)
    # PyBullet's base frame is the trunk's centre of mass, ~13 mm ahead of the trunk origin.
    assert np.linalg.norm(pb.base_pos - qpos[0:3]) == pytest.approx(
        np.linalg.norm(backend.mapping.base_inertial_pos)
    )


def test_mapping_found_by_name(backend):
    for spec_name, index in zip(A1.joint_names, backend.mapping.urdf_joint_indices):
        info = p.getJointInfo(backend.robot_id, index, physicsClientId=backend.client_id)
        assert info[1].decode() == a1_urdf_joint_name(spec_name)
    for foot, link in zip(A1.feet, backend.mapping.foot_links):
        info = p.getJointInfo(backend.robot_id, link, physicsClientId=backend.client_id)
        assert info[12].decode() == f"{foot[:2]}_toe"


@pytest.mark.parametrize("yaw", [0.0, 0.8, -2.5])
def test_reset_gives_default_pose_and_yaw(backend, yaw):
    state = backend.reset(yaw)
    qpos, qvel = backend.mujoco_state()
    np.testing.assert_allclose(qpos[7:], A1.default_pose, atol=1e-6)
    np.testing.assert_allclose(qpos[0:3], [0.0, 0.0, A1.default_base_height], atol=1e-9)
    assert 2.0 * np.arctan2(qpos[6], qpos[3]) == pytest.approx(yaw, abs=1e-9)
    np.testing.assert_allclose(qpos[4:6], 0.0, atol=1e-9)
    np.testing.assert_allclose(qvel, 0.0, atol=1e-9)
    assert state.time == 0.0
    np.testing.assert_allclose(state.joint_pos, A1.default_pose, atol=1e-6)


def test_settled_reset_stands_on_four_feet_at_time_zero():
    sim = PyBulletA1Backend(settle_steps=300)
    try:
        state = sim.reset(0.5)
        assert state.time == 0.0
        assert state.contacts.all()
        # kp = 100 N·m/rad sags ~0.06 rad under the robot's weight.
        np.testing.assert_allclose(state.joint_pos, A1.default_pose, atol=0.1)
        assert 2.0 * np.arctan2(state.base_quat[3], state.base_quat[0]) == pytest.approx(0.5, abs=5e-3)
        assert 0.24 < state.base_position[2] < 0.28
    finally:
        sim.close()


def test_foot_positions_and_velocities_match_mujoco_fk(backend, mj):
    """Measured: positions agree to ~1e-15 m and foot velocities to ~1e-15 m/s (same kinematics)."""
    model, data = mj
    sites = [model.site(name).id for name in A1.feet]
    rng = np.random.default_rng(0)
    for _ in range(5):
        qpos, qvel = _random_qpos(rng), rng.normal(size=A1.nv)
        backend.set_mujoco_state(qpos, qvel)
        data.qpos[:], data.qvel[:] = qpos, qvel
        mujoco.mj_forward(model, data)
        state = backend.read()
        assert np.abs(state.foot_positions - data.site_xpos[sites]).max() < 5e-3
        assert np.abs(state.foot_positions - data.site_xpos[sites]).max() < 1e-8
        links = p.getLinkStates(
            backend.robot_id,
            list(backend.mapping.foot_links),
            computeLinkVelocity=1,
            computeForwardKinematics=1,
            physicsClientId=backend.client_id,
        )
        for k, site in enumerate(sites):
            jac = np.zeros((3, model.nv))
            mujoco.mj_jacSite(model, data, jac, None, site)
            np.testing.assert_allclose(links[k][6], jac @ qvel, atol=1e-8)
            np.testing.assert_allclose(state.foot_jacobians[k], jac[:, 6:], atol=1e-8)


def test_foot_jacobian_matches_finite_differences(backend):
    rng = np.random.default_rng(1)
    qpos = _random_qpos(rng)
    backend.set_mujoco_state(qpos)
    jac = backend.read().foot_jacobians
    eps = 1e-6
    fd = np.empty_like(jac)
    for j in range(A1.n_joints):
        plus, minus = qpos.copy(), qpos.copy()
        plus[7 + j] += eps
        minus[7 + j] -= eps
        backend.set_mujoco_state(plus)
        up = backend.read().foot_positions
        backend.set_mujoco_state(minus)
        down = backend.read().foot_positions
        fd[:, :, j] = (up - down) / (2 * eps)
    for k in range(len(A1.feet)):
        assert np.linalg.norm(jac[k] - fd[k]) <= 1e-3 * np.linalg.norm(fd[k])


@pytest.mark.parametrize("dt", [0.001, 0.002])
def test_time_advances_exactly_by_dt(dt):
    sim = PyBulletA1Backend(timestep=dt)
    try:
        assert sim.reset().time == 0.0
        for n in range(1, 26):
            sim.step()
            assert sim.read().time == n * dt
        assert sim.reset().time == 0.0
        assert p.getPhysicsEngineParameters(physicsClientId=sim.client_id)["fixedTimeStep"] == dt
    finally:
        sim.close()


def _hanging(sim: PyBulletA1Backend) -> np.ndarray:
    """Robot at 1 m with its base welded to the world; returns that qpos."""
    qpos = A1.default_qpos.copy()
    qpos[2] = 1.0
    sim.set_mujoco_state(qpos)
    pos, orn = p.getBasePositionAndOrientation(sim.robot_id, physicsClientId=sim.client_id)
    p.createConstraint(
        sim.robot_id,
        -1,
        -1,
        -1,
        p.JOINT_FIXED,
        [0, 0, 0],
        [0, 0, 0],
        pos,
        childFrameOrientation=orn,
        physicsClientId=sim.client_id,
    )
    return qpos


def test_spec_torque_reaches_its_joint():
    """Joints of one leg are coupled through its inertia, so the pushed joint moves most and with
    the torque's sign, and the other legs stay still (the base hangs, gravity off)."""
    sim = PyBulletA1Backend(gravity=0.0)
    try:
        qpos = _hanging(sim)
        for j in range(A1.n_joints):
            sim.set_mujoco_state(qpos)
            sign = 1.0 if j % 2 == 0 else -1.0
            torques = np.zeros(A1.n_joints)
            torques[j] = 5.0 * sign
            sim.apply_torques(torques)
            for _ in range(5):
                sim.step()
            dq = sim.read().joint_vel
            leg = slice(3 * (j // 3), 3 * (j // 3) + 3)
            assert np.sign(dq[j]) == sign
            assert np.argmax(np.abs(dq[leg])) == j % 3
            others = np.delete(dq, np.arange(A1.n_joints)[leg])
            np.testing.assert_allclose(others, 0.0, atol=1e-4)  # the weld is a soft constraint
    finally:
        sim.close()


def test_torques_clipped_at_spec_limit():
    sim = PyBulletA1Backend(gravity=0.0)
    try:
        qpos = _hanging(sim)
        results = []
        for tau in (34.0, 100.0):
            sim.set_mujoco_state(qpos)
            sim.apply_torques(np.full(A1.n_joints, tau))
            sim.step()
            results.append(sim.read().joint_vel)
        np.testing.assert_allclose(results[0], results[1], atol=1e-12)
    finally:
        sim.close()


def test_contacts_follow_the_ground():
    sim = PyBulletA1Backend(settle_steps=200)
    try:
        assert sim.reset().contacts.all()
        qpos = A1.default_qpos.copy()
        qpos[2] = 0.6
        sim.set_mujoco_state(qpos)
        assert not sim.read().contacts.any()
    finally:
        sim.close()


def test_quaternion_sign_stays_continuous():
    """PyBullet flips its base quaternion's sign mid-turn; the reported quaternion must not."""
    sim = PyBulletA1Backend(gravity=0.0)
    try:
        qpos = A1.default_qpos.copy()
        qpos[2] = 1.0
        qvel = np.zeros(A1.nv)
        qvel[5] = 8.0
        sim.set_mujoco_state(qpos, qvel)
        previous, raw_previous, raw_flips = qpos[3:7], None, 0
        for _ in range(1000):
            sim.step()
            quat = sim.mujoco_state()[0][3:7]
            assert quat @ previous > 0.9
            previous = quat
            raw = np.array(p.getBasePositionAndOrientation(sim.robot_id, physicsClientId=sim.client_id)[1])
            raw_flips += raw_previous is not None and raw @ raw_previous < 0
            raw_previous = raw
        assert raw_flips >= 1  # the case really happened
    finally:
        sim.close()


def test_two_backends_coexist():
    first, second = PyBulletA1Backend(), PyBulletA1Backend()
    try:
        assert first.client_id != second.client_id
        for _ in range(50):
            first.step()
        assert first.read().time == pytest.approx(0.05)
        assert second.read().time == 0.0
        np.testing.assert_allclose(second.mujoco_state()[0][7:], A1.default_pose, atol=1e-9)
        first.close()
        second.step()
        assert second.read().time == pytest.approx(0.001)
    finally:
        first.close()
        second.close()

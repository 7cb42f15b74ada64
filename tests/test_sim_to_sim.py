"""The second engine: PyBullet runs the robot our MuJoCo envs run (URDF written from the compiled
model), under the same control law, and the sim-to-sim loop observes Bullet's state through the
same terms."""

import mujoco
import numpy as np
import pytest

from mushroom_loco.environments import BatchedLocoEnv
from mushroom_loco.environments.core.pybullet_physics import PyBulletBackendError
from mushroom_loco.environments.core.urdf import UrdfConversionError, model_to_urdf
from mushroom_loco.kinematics.pybullet_conventions import pybullet_to_mujoco

OPTIONS = dict(pushes=False, randomization=None)


@pytest.fixture(scope="module")
def bullet_go2():
    env = BatchedLocoEnv("UnitreeGo2.trot", n_worlds=1, seed=0, backend="pybullet", **OPTIONS)
    yield env
    env.close()


def test_the_bullet_go2_has_our_masses_inertias_and_joint_ranges(bullet_go2):
    core, engine = bullet_go2.core, bullet_go2.core._engine
    p, cid, body = engine._p, engine.clients[0], engine.bodies[0]
    model = core.model
    for bid, link in engine._links:
        info = p.getDynamicsInfo(body, link, physicsClientId=cid)
        assert info[0] == pytest.approx(model.body_mass[bid], rel=1e-9), model.body(bid).name
        # Bullet keeps the principal moments of the URDF's tensor: MuJoCo's, in some order
        np.testing.assert_allclose(np.sort(info[2]), np.sort(model.body_inertia[bid]), rtol=1e-6)
    for spec_index, joint in enumerate(engine._joint_ids):
        info = p.getJointInfo(body, joint, physicsClientId=cid)
        np.testing.assert_allclose(info[8:10], model.jnt_range[engine._joint_of_spec[spec_index]], atol=1e-9)
    total = sum(p.getDynamicsInfo(body, link, physicsClientId=cid)[0] for _, link in engine._links)
    assert total == pytest.approx(model.body_mass.sum(), rel=1e-9)


def test_bullet_forward_kinematics_puts_the_feet_where_mujoco_does(bullet_go2):
    """Random base poses and joint angles: the foot points agree to 1e-6 m (Bullet's float math
    leaves ~3e-8), and Bullet's state read back is the one put in."""
    core, engine = bullet_go2.core, bullet_go2.core._engine
    p, cid, body = engine._p, engine.clients[0], engine.bodies[0]
    model, data = core.model, mujoco.MjData(core.model)
    rng = np.random.default_rng(0)
    for _ in range(5):
        data.qpos[:3] = rng.normal(size=3) * 0.1 + [0.0, 0.0, 0.5]
        quat = rng.normal(size=4)
        data.qpos[3:7] = quat / np.linalg.norm(quat)
        data.qpos[7:] = rng.uniform(*model.jnt_range[1:].T)
        data.qvel[:] = rng.normal(size=model.nv)
        mujoco.mj_forward(model, data)
        engine.load([data], [0])
        for k, site in enumerate(core.robot.feet):
            state = p.getLinkState(
                body, engine.mapping.foot_links[k], computeForwardKinematics=True, physicsClientId=cid
            )
            np.testing.assert_allclose(state[4], data.site_xpos[model.site(site).id], atol=1e-6)
        qpos, qvel = engine._read(cid, body, data.qpos)
        np.testing.assert_allclose(qpos, data.qpos, atol=1e-9)
        np.testing.assert_allclose(qvel, data.qvel, atol=1e-9)


@pytest.mark.parametrize("prior", [0.0, 1.0])
def test_zero_action_stands_two_seconds_in_both_engines(prior):
    """From the default pose, zero action — PD to the stand (prior 0) or the trot clip's joint
    targets played open loop (prior 1) — keeps every world up for 2 s in MuJoCo and in Bullet, at
    base heights within 3 cm of each other (the engines' contacts and rotor inertia differ)."""
    heights = {}
    for backend in ("mujoco", "pybullet"):
        env = BatchedLocoEnv("UnitreeGo2.trot", n_worlds=3, seed=0, backend=backend, **OPTIONS)
        env.set_training_progress(action_prior_weight=prior)
        env.reset()
        core = env.core
        for data in core.datas:
            data.qpos[:], data.qvel[:] = core.robot.default_qpos, 0.0
        core.refresh(np.arange(3))
        fell = np.zeros(3, dtype=bool)
        for _ in range(100):
            _, _, absorbing, _ = env.step(np.zeros((3, 12)))
            fell |= absorbing
        assert not fell.any(), f"{backend} fell with prior {prior}"
        heights[backend] = core.qpos[:, 2].mean()
        env.close()
    assert heights["mujoco"] > 0.2 and abs(heights["mujoco"] - heights["pybullet"]) < 0.03


def test_the_loop_observes_bullets_state_as_the_mujoco_env_would():
    """After Bullet steps, the mirror holds Bullet's own state, and a MuJoCo env put in that state
    (same seed, same actions, so the same clocks and commands) observes exactly the same."""
    envs = {
        b: BatchedLocoEnv("UnitreeGo2.trot", n_worlds=2, seed=3, backend=b, **OPTIONS)
        for b in ("pybullet", "mujoco")
    }
    first = {b: env.reset()[0] for b, env in envs.items()}
    np.testing.assert_array_equal(first["pybullet"], first["mujoco"])  # same start states
    actions = np.random.default_rng(0).uniform(-0.3, 0.3, size=(5, 2, 12))
    for step in actions:
        envs["pybullet"].step(step)
        envs["mujoco"].step(step)
    bullet, mj = envs["pybullet"].core, envs["mujoco"].core
    engine = bullet._engine
    for i in range(2):
        p, cid, body = engine._p, engine.clients[i], engine.bodies[i]
        pos, quat = p.getBasePositionAndOrientation(body, physicsClientId=cid)
        lin, ang = p.getBaseVelocity(body, physicsClientId=cid)
        states = p.getJointStates(body, engine._joint_ids, physicsClientId=cid)
        q, qd = np.zeros(engine.mapping.n_urdf_joints), np.zeros(engine.mapping.n_urdf_joints)
        q[engine._joint_ids], qd[engine._joint_ids] = [s[0] for s in states], [s[1] for s in states]
        qpos, qvel = pybullet_to_mujoco(pos, quat, lin, ang, q, qd, engine.mapping)
        np.testing.assert_allclose(np.abs(bullet.qpos[i][3:7] @ qpos[3:7]), 1.0, atol=1e-12)
        np.testing.assert_allclose(bullet.qpos[i][7:], qpos[7:], atol=1e-12)
        np.testing.assert_allclose(bullet.qvel[i], qvel, atol=1e-12)
        mj.datas[i].qpos[:], mj.datas[i].qvel[:] = bullet.datas[i].qpos, bullet.datas[i].qvel
    mj.refresh(np.arange(2))
    for group in mj.observations:
        np.testing.assert_array_equal(mj.observe(group), bullet.observe(group), err_msg=group)
    for env in envs.values():
        env.close()


def test_bad_inputs_are_refused_with_a_reason():
    with pytest.raises(PyBulletBackendError, match="quadrupeds"):
        BatchedLocoEnv("UnitreeG1.walk", n_worlds=1, backend="pybullet")
    randomized = BatchedLocoEnv("UnitreeGo2.trot", n_worlds=1, backend="pybullet", pushes=False)  # APEX's DR
    with pytest.raises(PyBulletBackendError, match="centre-of-mass"):
        randomized.reset()
        randomized.step(np.zeros((1, 12)))
    with pytest.raises(ValueError, match="device='cuda' is an option of the warp backend"):
        BatchedLocoEnv("UnitreeGo2.trot", n_worlds=1, backend="pybullet", device="cuda")
    model = mujoco.MjModel.from_xml_string(
        '<mujoco><asset><mesh name="m" vertex="0 0 0 1 0 0 0 1 0 0 0 1"/></asset><worldbody><body name="b">'
        '<freejoint/><geom type="mesh" mesh="m"/></body></worldbody></mujoco>'
    )
    with pytest.raises(UrdfConversionError, match="box, sphere, capsule, cylinder"):
        model_to_urdf(model, "b")

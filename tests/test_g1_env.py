"""The MAP study's G1 environment: rates, PD gains, MimicKit's observation terms, the contact fall
(absorbing) against the time-out (not), reference state initialization, batched worlds equal to
single envs, ADD's difference vector on the reference, and the MAP metrics on hand-set states."""

import numpy as np
import pytest
from g1_clips import gliding_clip

from mushroom_loco.environments import UnitreeG1
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.tasks.unitree_g1 import fall_bodies
from mushroom_loco.evaluation.map_metrics import ERRORS, MapEvaluator
from mushroom_loco.kinematics.view import StateView
from mushroom_loco.robots import get_robot
from mushroom_loco.rotations import yaw_quaternion


@pytest.fixture(scope="module")
def clip():
    return gliding_clip()


def test_rates_gains_and_horizon_follow_map_and_the_spec(clip):
    env = UnitreeG1(clip=clip, seed=0)
    g1 = get_robot("g1")
    assert env.core.model.opt.timestep == pytest.approx(1 / 120) and env.core.n_substeps == 4
    assert env.core.dt == pytest.approx(1 / 30) and env.core.horizon == 300  # 10 s
    np.testing.assert_allclose(env.control.kp[0], g1.kp)
    np.testing.assert_allclose(env.control.kd[0], g1.kd)
    # the PD centre is the clip's mean pose
    np.testing.assert_allclose(env.control.default_pose, clip.qpos[:, 7:].mean(axis=0))
    assert "left_ankle_roll_link" not in fall_bodies(g1) and "left_knee_link" in fall_bodies(g1)
    assert "pelvis" in fall_bodies(g1) and "left_wrist_yaw_link" in fall_bodies(g1)


def test_observation_is_heading_invariant_and_has_mimickit_terms(clip):
    env = UnitreeG1(clip=clip, reference_state_init=False, seed=0)
    obs = env.core.observations["policy"]
    assert set(obs.slices) == {
        "base_height",
        "root_rotation_heading_6d",
        "joint_pos",
        "joint_vel",
        "key_bodies_heading",
        "base_lin_vel_heading",
        "base_ang_vel_heading",
        "last_action",
    }
    assert obs.dim == 1 + 6 + 29 + 29 + 3 * 4 + 3 + 3 + 29
    rng = np.random.default_rng(0)
    qpos = np.tile(env.robot.default_qpos, (2, 1))
    qvel = rng.normal(0, 0.5, (2, env.robot.nv))
    tilt = np.array([np.cos(0.1), np.sin(0.1), 0.0, 0.0])  # 0.2 rad roll
    qpos[0, 3:7] = tilt
    qpos[1, 3:7] = _multiply(yaw_quaternion(1.3), tilt)  # the same state turned by 1.3 rad
    qpos[1, :2] = [2.0, -1.0]
    qvel[1, :3] = _rotate_z(qvel[0, :3], 1.3)  # world linear velocity turns too; angular is body frame
    qvel[1, 3:] = qvel[0, 3:]
    rows = env.obs_from_state(qpos, qvel, action=np.zeros((2, 29)))
    last = obs.slices["last_action"]
    np.testing.assert_allclose(rows[0, : last.start], rows[1, : last.start], atol=1e-9)
    six = rows[0, obs.slices["root_rotation_heading_6d"]]
    np.testing.assert_allclose(six, [1, 0, 0, 0, np.cos(0.2), np.sin(0.2)], atol=1e-9)
    assert rows[0, obs.slices["base_height"]][0] == pytest.approx(env.robot.default_base_height)


def _multiply(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def _rotate_z(v, angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])


def test_a_fall_is_absorbing_and_a_timeout_is_not(clip):
    env = UnitreeG1(clip=clip, reference_state_init=False, seed=0)
    env.reset()
    for step in range(200):  # noqa: B007  zero action: the soft PD stand tips over (robots/g1/spec.py)
        _, _, absorbing, info = env.step(np.zeros(29))
        if absorbing:
            break
    assert absorbing and not info["timeout"] and step < 150
    # kneeling, upright (within the tilt and height limits): the thighs touch the ground, a fall by contact
    env.reset()
    kneeling, names = env.data, list(env.robot.joint_names)
    for side in ("left", "right"):
        for joint, value in (("knee", 2.0), ("hip_pitch", -0.3), ("ankle_pitch", 0.5)):
            kneeling.qpos[7 + names.index(f"{side}_{joint}_joint")] = value
    kneeling.qpos[2] = 0.45
    kneeling.qvel[:] = 0.0
    env.core.refresh(np.array([0]))
    assert not env.fall_check(kneeling.qpos)
    _, _, absorbing, info = env.step(np.zeros(29))
    model, data = env.core.model, env.data
    touching = {model.body(model.geom_bodyid[g]).name for g in np.r_[data.contact.geom1, data.contact.geom2]}
    assert absorbing and env.core._floor_contacts()[0]
    assert touching - {"world", "left_ankle_roll_link", "right_ankle_roll_link"}
    short = UnitreeG1(clip=clip, reference_state_init=False, seed=0, horizon=3)
    short.reset()
    outcomes = [short.step(np.zeros(29))[2:] for _ in range(3)]
    assert [absorbing for absorbing, _ in outcomes] == [False] * 3
    assert [info["timeout"] for _, info in outcomes] == [False, False, True]


def test_reference_state_initialization_starts_in_the_clip(clip):
    env = UnitreeG1(clip=clip, seed=3)
    env.reset()
    frame = env.reference.frame[0]
    np.testing.assert_allclose(env.data.qpos[7:], clip.qpos[frame, 7:])
    np.testing.assert_allclose(env.data.qvel, clip.qvel[frame])
    frames = set()
    for _ in range(6):
        env.reset()
        frames.add(int(env.reference.frame[0]))
    assert len(frames) > 1  # random frames


def test_world_i_of_the_batched_env_equals_a_single_env_with_seed_plus_i(clip):
    actions = np.random.default_rng(4).uniform(-0.5, 0.5, (12, 3, 29))
    options = dict(clip=clip, tracking=True, forces="multi", force_mode="random", force_curriculum=None)
    batched = BatchedLocoEnv("UnitreeG1.walk", 3, seed=10, **options)
    batched.reset()
    rows = [batched.step(a)[0] for a in actions]
    for i in range(3):
        single = UnitreeG1(seed=10 + i, **options)
        single.reset()
        for k, a in enumerate(actions):
            obs = single.step(a[i])[0]
            np.testing.assert_array_equal(obs, rows[k][i])


def test_add_difference_vanishes_on_the_reference_and_tracking_observes_next_frames(clip):
    env = UnitreeG1(clip=clip, tracking=True, seed=1)
    env.reset()
    diff = env.core.observations["disc_diff"]
    assert "reference_diff_hands" in diff.slices and diff.dim == 1 + 6 + 3 + 3 + 6 + 29 + 29 + 6
    qpos, qvel = env.core.hook_state["reference_tracking"].state()
    env.data.qpos[:], env.data.qvel[:] = qpos[0], qvel[0]
    env.core.refresh(np.array([0]))
    np.testing.assert_allclose(diff(env.core.view()), 0.0, atol=1e-9)
    assert "reference_next_frames" in env.core.observations["policy"].slices


def test_map_metrics_are_zero_on_the_reference_and_see_a_shift(clip):
    env = BatchedLocoEnv("UnitreeG1.walk", 2, seed=0, clip=clip)
    evaluator = MapEvaluator(env, n_steps=5)
    env.reset()
    core = env.core
    tracking = core.hook_state["reference_tracking"]
    qpos, qvel = tracking.state()
    qpos[1, 0] += 0.1  # world 1 stands 10 cm ahead of its reference
    sums = dict.fromkeys(ERRORS + ("velocity_error", "heading_error"), 0.0)
    names = tuple(core.model.body(b).name for b in range(1, core.model.nbody))
    for world, expected in ((0, 0.0), (1, 0.1)):
        alive = np.arange(2) == world
        view = StateView(
            core.layout, core.robot, core.model, qpos, qvel, core.goal, hook_state=core.hook_state
        )
        part = dict.fromkeys(sums, 0.0)
        evaluator._accumulate(part, view, names, core._idx, alive, tracking)
        assert part["body_pos_error"] == pytest.approx(expected, abs=1e-9)
        assert part["root_pos_error"] == pytest.approx(expected, abs=1e-9)
        for name in ("body_pos_error_local", "pose_error", "root_vel_error", "end_effector_error"):
            assert part[name] == pytest.approx(0.0, abs=1e-9)


def test_bad_options_raise(clip):
    with pytest.raises(ValueError, match="wrist forces"):
        UnitreeG1(clip=clip, forces="sideways")
    go2_like = gliding_clip()
    go2_like.metadata["robot"] = "go2"
    with pytest.raises(ValueError, match="G1 reference clip"):
        UnitreeG1(clip=go2_like)
    with pytest.raises(ValueError, match="tracking"):
        UnitreeG1(clip=clip, tracking="yes")


def test_deepmimic_reward_is_one_on_the_reference_and_needs_tracking(clip):
    from mushroom_loco.environments.mdp.rewards import RewardContext
    from mushroom_loco.environments.motion.tracking import DEEPMIMIC_REWARDS

    batched = BatchedLocoEnv(
        "UnitreeG1.walk", 2, seed=3, clip=clip, tracking=True, reward_weights="deepmimic"
    )
    core = batched.core
    assert core.reward.groups == {"imitation": DEEPMIMIC_REWARDS}
    batched.reset()
    rng = np.random.default_rng(0)
    for _ in range(3):
        _, reward, _, info = batched.step(rng.uniform(-0.3, 0.3, (2, batched.info.action_space.shape[0])))
    np.testing.assert_allclose(info["reward_group_imitation"], reward)
    assert np.all((reward > 0.0) & (reward < 1.0))  # a random policy is off its reference
    qpos, qvel = core.hook_state["reference_tracking"].state()
    core.datas[0].qpos[:], core.datas[0].qvel[:] = qpos[0], qvel[0]
    core.refresh(np.arange(1))
    ctx = RewardContext(core.view(), np.zeros(2, bool), None, None, None, core.dt, np.ones(2, bool))
    for name in DEEPMIMIC_REWARDS:
        value = core.reward.terms[name](ctx)
        assert value[0] == pytest.approx(1.0, abs=1e-9) and value[1] < value[0] - 1e-6, name
    with pytest.raises(ValueError, match="tracking=True"):
        UnitreeG1(clip=clip, reward_weights="deepmimic")
    with pytest.raises(ValueError, match="tracking=True"):
        UnitreeG1("steering", tracking=True, reward_weights="deepmimic")
    with pytest.raises(ValueError, match="reward_weights"):
        UnitreeG1(clip=clip, tracking=True, reward_weights="paper")

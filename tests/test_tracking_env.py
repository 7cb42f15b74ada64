"""Reference tracking (tracking.py) and AMP's discriminator features on the Go2: the "disc" group
live equals dataset rows, the policy and critic observations do not change, ADD's reference − robot
difference vanishes on the reference, the pose error ends episodes (a time-out still does not),
the reference root stays continuous across the clip's loop and joins, the next frames' layout,
DeepMimic's rewards at their maxima on the reference and at hand-computed values off it."""

import pickle

import numpy as np
import pytest

from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.mdp.observation import Observation, ObsSizes
from mushroom_loco.environments.mdp.rewards import RewardContext
from mushroom_loco.environments.motion.tracking import DEEPMIMIC_REWARDS, TrackingOptions, six_d
from mushroom_loco.kinematics.view import MissingStateError

QUIET = dict(randomization=None, pushes=False)
TRACKED = dict(tracking=True, **QUIET)


def put_on_reference(core, ids):
    """Worlds ``ids`` in their reference's state now (the tracked pose in the world)."""
    qpos, qvel = core.hook_state["reference_tracking"].state()
    for i in ids:
        core.datas[i].qpos[:] = qpos[i]
        core.datas[i].qvel[:] = qvel[i]
    core.refresh(np.asarray(ids))


def walk(batched, steps, seed=0, scale=0.5):
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        out = batched.step(rng.uniform(-scale, scale, (batched.n_worlds, 12)))
    return out


def test_disc_features_live_equal_the_same_states_as_dataset_rows():
    batched = BatchedLocoEnv("UnitreeGo2.trot", 3, seed=2, discriminator_features=True)
    batched.reset()
    _, _, _, info = walk(batched, 5)
    disc = batched.core.observations["disc"]
    assert disc.dim == 43 and info["obs_disc"].shape == (3, 43)  # AMP_for_hardware's quadruped features
    rows = batched.obs_from_state(batched.qpos, batched.qvel, group="disc")
    np.testing.assert_allclose(rows, info["obs_disc"], rtol=0, atol=1e-12)
    data, model = batched.core.datas[1], batched.core.model
    feet = [data.site_xpos[model.site(f).id] - data.qpos[:3] for f in batched.robot.feet]
    rotation = data.xmat[model.body("base").id].reshape(3, 3)
    np.testing.assert_allclose(
        info["obs_disc"][1, disc.slices["feet_pos_base"]], (np.array(feet) @ rotation).ravel(), atol=1e-9
    )
    np.testing.assert_array_equal(info["obs_disc"][:, 42], batched.qpos[:, 2])


@pytest.mark.parametrize("options", [dict(discriminator_features=True), dict(tracking=True)])
def test_policy_and_critic_observations_and_rewards_are_unchanged_bit_for_bit(options):
    actions = np.random.default_rng(1).uniform(-1, 1, (25, 12))
    runs = []
    for extra in ({}, options):
        env = LocoEnv.make("UnitreeGo2.trot", seed=3, **extra)  # randomization, pushes and RSI on
        obs = [env.reset()[:43]]
        critic, rewards = [], []
        for action in actions:
            o, r, _, info = env.step(action)
            obs.append(o[:43])
            critic.append(info["obs_critic"][:49])
            rewards.append(r)
        runs.append((np.array(obs), np.array(critic), np.array(rewards)))
    for plain, other in zip(*runs):
        np.testing.assert_array_equal(other, plain)


def test_reference_minus_agent_is_zero_on_the_reference():
    batched = BatchedLocoEnv("UnitreeGo2.trot", 3, seed=4, **TRACKED)
    core = batched.core
    start, _ = batched.reset()
    np.testing.assert_allclose(core.observations["disc_diff"](core.view()), 0.0, atol=1e-12)  # RSI: on it
    walk(batched, 12)
    put_on_reference(core, [0, 2])
    view = core.view()
    diff = core.observations["disc_diff"](view)
    assert diff.shape == (3, 1 + 6 + 3 + 3 + 12 + 12 + 12) and start.shape == (3, 43 + 66)
    np.testing.assert_allclose(diff[[0, 2]], 0.0, atol=1e-9)
    assert np.abs(diff[1]).max() > 1e-2
    np.testing.assert_allclose(core.hook_state["reference_tracking"].pose_error(view)[[0, 2]], 0.0, atol=1e-9)
    with pytest.raises(MissingStateError, match="reference_tracking"):
        batched.obs_from_state(batched.qpos, batched.qvel, group="disc_diff")


def test_a_pose_error_beyond_the_threshold_is_absorbing_and_the_time_out_is_not():
    batched = BatchedLocoEnv("UnitreeGo2.trot", 3, seed=5, horizon=3, **TRACKED)
    core = batched.core
    batched.reset()  # RSI: every world on its reference
    for i, dx in ((0, 0.7), (1, 0.3)):  # beyond and within 0.5 m
        core.datas[i].qpos[0] += dx
    core.refresh(np.arange(3))
    _, _, absorbing, info = batched.step(np.zeros((3, 12)))
    np.testing.assert_array_equal(absorbing, [True, False, False])
    assert not info["timeout"].any()
    core.progress.action_prior_weight = 1.0  # the prior follows the reference's joints
    batched.reset()
    flags = [batched.step(np.zeros((3, 12)))[2:] for _ in range(3)]
    assert not any(absorbing.any() for absorbing, _ in flags)
    np.testing.assert_array_equal([info["timeout"].all() for _, info in flags], [False, False, True])
    free = BatchedLocoEnv(
        "UnitreeGo2.trot", 1, seed=5, tracking=TrackingOptions(max_pose_error=None), **QUIET
    )
    free.reset()
    free.core.datas[0].qpos[0] += 0.7
    free.core.refresh(np.arange(1))
    assert not free.step(np.zeros((1, 12)))[2][0]


@pytest.mark.parametrize("task", ["trot", "multi"])
def test_the_reference_root_is_continuous_across_the_loop_and_the_joins(task):
    env = LocoEnv.make(f"UnitreeGo2.{task}", seed=0, **TRACKED)
    tracking, clip = env.tracking, env.reference.clip
    length, dt = env.reference.length, env.info.dt
    frame, offset = np.array([0]), np.zeros((1, 2))
    roots = [tracking.root_position(frame, offset)]
    for _ in range(length + 3):  # once round the loop
        frame, offset = tracking.advance(frame, offset)
        roots.append(tracking.root_position(frame, offset))
    steps = np.linalg.norm(np.diff(np.array(roots)[:, 0, :2], axis=0), axis=1)
    assert steps.max() < 3.0 * dt  # under 3 m/s everywhere, joins included
    ends = np.asarray(clip.split_points[1:]) - 1
    assert set(np.flatnonzero(np.abs(tracking.shift).sum(axis=1))) == set(ends)
    last = length - 1  # a loop adds the clip's net displacement and one step at its last velocity
    net = clip.qpos[last, :2] + dt * clip.qvel[last, :2] - clip.qpos[0, :2]
    if task == "trot":
        np.testing.assert_allclose(tracking.shift.sum(axis=0), net)

    env.reset()  # and live: a world stepped across the loop sees the frames it was shown ahead
    env.reference.frame[0] = length - 3
    tracking.on_reset(env.core, np.array([0]))  # re-anchored at the world's xy
    np.testing.assert_allclose(tracking.root_position(*tracking.frames())[0, :2], env.data.qpos[:2])
    for _ in range(5):
        ahead = tracking.root_position(*tracking.frames(1))
        env.step(np.zeros(12))
        np.testing.assert_allclose(tracking.root_position(*tracking.frames()), ahead, atol=1e-12)
    assert env.reference.frame[0] == 2


def test_next_frames_are_the_clip_relative_to_the_robot_and_small_on_the_reference():
    env = LocoEnv.make("UnitreeGo2.trot", seed=7, **TRACKED)
    tracking = env.tracking
    obs = env.reset()  # RSI: the robot is on the reference at frame f
    f = int(env.reference.frame[0])
    assert f + 2 < env.reference.length and env.observation.slices["reference_next_frames"] == slice(43, 109)
    blocks = obs[43:].reshape(2, 33)
    heading = env.core.view().heading_rotation[0]
    for k, block in zip((1, 2), blocks):
        root = tracking.root_position(*tracking.frames(k))[0]
        np.testing.assert_allclose(block[:3], heading.T @ (root - env.data.qpos[:3]), atol=1e-12)
        assert np.linalg.norm(block[:3]) < 0.1  # two frames ahead: a few cm
        np.testing.assert_allclose(block[3:9], six_d(heading.T @ tracking.rotation[f + k]), atol=1e-12)
        np.testing.assert_allclose(block[3:9], [1, 0, 0, 0, 1, 0], atol=0.1)  # nearly the robot's heading
        np.testing.assert_array_equal(block[9:21], env.reference.joint_pos[f + k])
        np.testing.assert_array_equal(block[21:33], env.reference.feet_heading[f + k].ravel())
    three = LocoEnv.make("UnitreeGo2.trot", seed=7, tracking=TrackingOptions(next_frames=3), **QUIET)
    np.testing.assert_array_equal(three.reset()[: 43 + 66], obs)
    assert three.observation.dim == 43 + 99 and three.core.observations["critic"].dim == 49 + 99


def test_deepmimic_terms_are_one_on_the_reference_and_hand_computed_off_it():
    batched = BatchedLocoEnv("UnitreeGo2.trot", 2, seed=8, reward_weights="deepmimic", **TRACKED)
    core = batched.core
    assert core.reward.groups["imitation"] == DEEPMIMIC_REWARDS and set(core.reward.groups) == {
        "task",
        "imitation",
    }
    assert sum(DEEPMIMIC_REWARDS.values()) == pytest.approx(1.0)
    batched.reset()
    _, reward, _, info = walk(batched, 6)
    np.testing.assert_allclose(info["reward_group_imitation"] + info["reward_group_task"], reward)

    def terms():
        ctx = RewardContext(core.view(), np.zeros(2, bool), None, None, None, 0.02, np.ones(2, bool))
        return {name: core.reward.terms[name](ctx) for name in DEEPMIMIC_REWARDS}

    put_on_reference(core, [0])
    for name, value in terms().items():
        assert value[0] == pytest.approx(1.0, abs=1e-9) and value[1] < value[0] - 1e-6, name
    joints, vels = batched.layout.joint_pos, batched.layout.joint_vel
    core.datas[0].qpos[joints] += 0.1
    core.datas[0].qvel[vels] += 1.0
    core.refresh(np.arange(1))
    values = terms()
    assert values["deepmimic_pose"][0] == pytest.approx(np.exp(-2.0 * 12 * 0.1**2))
    assert values["deepmimic_velocity"][0] == pytest.approx(np.exp(-0.1 * 12 * 1.0**2))
    put_on_reference(core, [0])
    core.datas[0].qpos[0] += 0.1  # the whole robot 10 cm along x: feet relative to the root unchanged
    core.datas[0].qvel[0] += 0.5
    core.refresh(np.arange(1))
    values = terms()
    assert values["deepmimic_root"][0] == pytest.approx(np.exp(-5.0 * 0.1**2))
    assert values["deepmimic_root_velocity"][0] == pytest.approx(np.exp(-10.0 * 0.1 * 0.5**2))
    assert values["deepmimic_end_effector"][0] == pytest.approx(1.0, abs=1e-9)


def test_a_pickled_tracking_env_continues_identically():
    batched = BatchedLocoEnv("UnitreeGo2.trot", 2, seed=9, reward_weights="deepmimic", **TRACKED)
    batched.reset()
    walk(batched, 4, scale=0.2)
    copy = pickle.loads(pickle.dumps(batched))
    assert copy.core.hook_state["reference_tracking"] is copy.tracking
    for a, b in zip(walk(batched, 5, seed=1, scale=0.2), walk(copy, 5, seed=1, scale=0.2)):
        if isinstance(a, dict):
            for key in a:
                np.testing.assert_array_equal(b[key], a[key])
        else:
            np.testing.assert_array_equal(b, a)


def test_invalid_tracking_options_raise_clear_errors():
    with pytest.raises(ValueError, match="'velocity' task has none"):
        LocoEnv.make("UnitreeGo2.velocity", tracking=True)
    with pytest.raises(ValueError, match="switches between several"):
        LocoEnv.make("UnitreeGo2.gaits", tracking=True)
    with pytest.raises(ValueError, match="pass tracking=True"):
        LocoEnv.make("UnitreeGo2.trot", reward_weights="deepmimic")
    with pytest.raises(ValueError, match="'paper', 'paper_contacts', 'code', 'deepmimic'"):
        LocoEnv.make("UnitreeGo2.trot", reward_weights="deep_mimic")
    with pytest.raises(ValueError, match="bool or TrackingOptions"):
        LocoEnv.make("UnitreeGo2.trot", tracking="yes")
    with pytest.raises(ValueError, match="next_frames"):
        TrackingOptions(next_frames=0)
    with pytest.raises(ValueError, match="max_pose_error"):
        TrackingOptions(max_pose_error=-1.0)
    with pytest.raises(ValueError, match="unknown key bodies"):
        LocoEnv.make("UnitreeGo2.trot", tracking=TrackingOptions(key_bodies=("hand",)))
    with pytest.raises(ValueError, match="ReferenceTracking hook"):  # no hook published any frames
        Observation(ObsSizes(n_joints=12, n_feet=4, goal_dim=3, n_actions=12), ("reference_next_frames",))

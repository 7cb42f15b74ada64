"""UnitreeA1 / LocoEnv: mushroom-rl contract, absorbing check, seeding, bad input, rendering."""

import numpy as np
import pytest
import torch
import torch.nn as nn
import torch.nn.functional as F
from mushroom_rl.algorithms.actor_critic import PPO
from mushroom_rl.core import Core, Environment
from mushroom_rl.policy import GaussianTorchPolicy

from mushroom_loco.environments import (
    A1_TASKS,
    EIGHT_DIRECTIONS,
    THESIS_FALL_LIMITS,
    ActionError,
    FallLimits,
    InitialState,
    LocoEnv,
    UnitreeA1,
    UnknownEnvironmentError,
)
from mushroom_loco.environments.core.rendering import write_video
from mushroom_loco.rotations import quat_multiply, quat_to_rpy


class MLP(nn.Module):
    def __init__(self, input_shape, output_shape, n_features=32, **kwargs):
        super().__init__()
        self.net = nn.Sequential(
            nn.Linear(input_shape[0], n_features), nn.Tanh(), nn.Linear(n_features, output_shape[0])
        )

    def forward(self, state, **kwargs):
        return self.net(state.float())


def make_ppo(mdp_info):
    obs_shape, act_shape = mdp_info.observation_space.shape, mdp_info.action_space.shape
    policy = GaussianTorchPolicy(MLP, obs_shape, act_shape, std_0=0.5, n_features=32)
    critic_params = dict(
        network=MLP,
        optimizer={"class": torch.optim.Adam, "params": {"lr": 3e-4}},
        loss=F.mse_loss,
        n_features=32,
        batch_size=64,
        input_shape=obs_shape,
        output_shape=(1,),
    )
    return PPO(
        mdp_info,
        policy,
        actor_optimizer={"class": torch.optim.Adam, "params": {"lr": 3e-4}},
        critic_params=critic_params,
        n_epochs_policy=2,
        batch_size=64,
        eps_ppo=0.2,
        lam=0.95,
    )


def test_mdp_info_matches_thesis_and_observation():
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    obs = env.reset()
    assert obs.shape == env.info.observation_space.shape == (37,)
    assert env.info.action_space.shape == (12,)
    np.testing.assert_array_equal(env.info.action_space.low, -1.0)
    np.testing.assert_array_equal(env.info.action_space.high, 1.0)
    assert env.info.horizon == 1000 and env.info.gamma == 0.99
    assert env.info.dt == pytest.approx(0.01)
    assert env.model.opt.timestep == pytest.approx(0.001)
    next_obs, reward, absorbing, info = env.step(np.zeros(12))
    assert next_obs.shape == (37,) and isinstance(absorbing, bool)
    np.testing.assert_allclose(obs[env.observation.slices["goal"]], [1.0, 0.0, 0.51], atol=1e-9)
    # the thesis metric r = exp(-||v* - v||^2), recomputed from the state
    v = env.data.qvel[:2]
    assert info["tracking_reward"] == pytest.approx(np.exp(-np.sum((np.array([0.51, 0.0]) - v) ** 2)))


@pytest.mark.learning
def test_stock_core_and_ppo_learn_2000_steps():
    torch.manual_seed(0)
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0, reward={"velocity_tracking": 1.0})
    agent = make_ppo(env.info)
    core = Core(agent, env)
    core.learn(n_steps=2000, n_steps_per_fit=1000, quiet=True)
    dataset = core.evaluate(n_steps=50, quiet=True)
    assert len(dataset) == 50
    assert all(np.isfinite(sample[0]).all() for sample in dataset)


def test_mushroom_environment_make_works_too():
    env = Environment.make("UnitreeA1.8dir.position")
    assert isinstance(env, UnitreeA1) and env.task == "8dir"


def tipped_state(env, roll_deg):
    qpos = env.robot.default_qpos.copy()
    angle = np.deg2rad(roll_deg)
    qpos[3:7] = quat_multiply(np.array([np.cos(angle / 2), np.sin(angle / 2), 0.0, 0.0]), qpos[3:7])
    return InitialState(qpos, np.zeros(env.model.nv))


def test_tipping_30_degrees_is_absorbing():
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    env.reset(tipped_state(env, 30.0))
    _, _, absorbing, _ = env.step(np.zeros(12))
    assert absorbing
    env.reset(tipped_state(env, 5.0))
    _, _, absorbing, _ = env.step(np.zeros(12))
    assert not absorbing


def test_lying_robot_is_absorbing_and_standing_robot_is_not():
    """Regression (issue 10): the thesis's "-0.24" is LocoMuJoCo's trunk_tz slide coordinate
    (zero at 0.43 m), an absolute trunk height of 0.19 m; read as a 0.24 m drop below the start
    it let a robot lying level on its belly (trunk at ~0.1 m) live for a whole episode."""
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    assert env.fall_check.limits == THESIS_FALL_LIMITS
    assert THESIS_FALL_LIMITS.min_base_height == pytest.approx(0.43 - 0.24)
    lying = env.robot.default_qpos.copy()
    lying[2] = 0.10
    assert env.fall_check(lying)
    env.reset(InitialState(lying, np.zeros(env.model.nv)))
    _, _, absorbing, _ = env.step(np.zeros(12))
    assert absorbing
    env.reset()
    assert not env.fall_check(env.data.qpos)
    for _ in range(20):  # the default pose under zero torque sags but is not yet a fall
        _, _, absorbing, _ = env.step(np.zeros(12))
        assert not absorbing


@pytest.mark.parametrize("axis", [0, 1])
def test_roll_and_pitch_just_inside_and_outside_the_limits(axis):
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    limit = (THESIS_FALL_LIMITS.max_roll, THESIS_FALL_LIMITS.max_pitch)[axis]
    for sign in (1.0, -1.0):
        inside = tilted_qpos(env, axis, sign * (limit - 1e-4))
        outside = tilted_qpos(env, axis, sign * (limit + 1e-4))
        assert abs(quat_to_rpy(inside[3:7])[axis]) < limit < abs(quat_to_rpy(outside[3:7])[axis])
        assert not env.fall_check(inside)
        assert env.fall_check(outside)


def test_height_just_above_and_below_the_limit():
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    qpos = env.robot.default_qpos.copy()
    qpos[2] = THESIS_FALL_LIMITS.min_base_height + 1e-6
    assert not env.fall_check(qpos)
    qpos[2] = THESIS_FALL_LIMITS.min_base_height - 1e-6
    assert env.fall_check(qpos)


def test_nan_state_is_a_fall():
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    for index in (2, 4):  # height, quaternion
        qpos = env.robot.default_qpos.copy()
        qpos[index] = np.nan
        assert env.fall_check(qpos)
        assert env.fall_check(qpos[None])[0]


def test_bad_fall_limits_raise():
    with pytest.raises(ValueError, match="max_roll"):
        FallLimits(max_roll=-0.1, max_pitch=0.2, min_base_height=0.19)
    with pytest.raises(ValueError, match="min_base_height"):
        FallLimits(max_roll=0.1, max_pitch=0.2, min_base_height=np.nan)


def tilted_qpos(env, axis, angle):
    qpos = env.robot.default_qpos.copy()
    rotation = np.zeros(4)
    rotation[0], rotation[1 + axis] = np.cos(angle / 2), np.sin(angle / 2)
    qpos[3:7] = quat_multiply(rotation, qpos[3:7])
    return qpos


def fall_check_cases(env, n=300):
    """Random and boundary states: heights around the limit, tilts around both limits, a lying pose."""
    rng = np.random.default_rng(0)
    qpos = np.tile(env.robot.default_qpos, (n, 1))
    qpos[:, 2] = rng.uniform(0.05, 0.35, n)
    quat = rng.normal(size=(n, 4)) * [1.0, 0.15, 0.15, 1.0]
    qpos[:, 3:7] = quat / np.linalg.norm(quat, axis=1, keepdims=True)
    tilt_limits = (THESIS_FALL_LIMITS.max_roll, THESIS_FALL_LIMITS.max_pitch)
    boundary = [
        tilted_qpos(env, axis, sign * (limit + delta))
        for axis, limit in enumerate(tilt_limits)
        for sign in (1, -1)
        for delta in (-1e-4, 1e-4)
    ]
    lying = env.robot.default_qpos.copy()
    lying[2] = 0.1
    return np.vstack([qpos, boundary, lying[None]])


def test_batched_fall_check_agrees_with_single():
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    qpos = fall_check_cases(env)
    batched = env.fall_check(qpos)
    single = [env.fall_check(q) for q in qpos]
    np.testing.assert_array_equal(batched, single)
    assert 50 < batched.sum() < len(qpos) - 50  # both outcomes occur


def rollout(seed, task="8dir_any_yaw", n=60):
    env = LocoEnv.make(f"UnitreeA1.{task}.torque", seed=seed)
    rng = np.random.default_rng(seed)
    obs = [env.reset()]
    for _ in range(n):
        o, _, absorbing, _ = env.step(rng.uniform(-0.3, 0.3, 12))
        obs.append(o)
        if absorbing:
            obs.append(env.reset())
    return np.array(obs)


def test_same_seed_same_rollout_other_seed_differs():
    a, b, c = rollout(3), rollout(3), rollout(4)
    np.testing.assert_array_equal(a, b)
    assert a.shape != c.shape or not np.array_equal(a, c)


def test_tasks_draw_their_goals_and_yaws():
    straight = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    anyyaw = LocoEnv.make("UnitreeA1.8dir_any_yaw.torque", seed=0)
    eight = LocoEnv.make("UnitreeA1.8dir.torque", seed=0)
    directions, yaws = set(), []
    for _ in range(40):
        straight.reset()
        np.testing.assert_allclose(straight.goal, [1.0, 0.0, 0.51])
        eight.reset()
        assert quat_to_rpy(eight.data.qpos[3:7])[2] == pytest.approx(0.0)
        obs = anyyaw.reset()
        goal = anyyaw.goal
        directions.add(round(float(np.arctan2(goal[1], goal[0])) % (2 * np.pi), 6))
        yaws.append(obs[anyyaw.observation.slices["base_rpy"]][2])
    expected = {round(d % (2 * np.pi), 6) for d in EIGHT_DIRECTIONS}
    assert directions <= expected and len(directions) >= 6
    assert np.std(yaws) > 1.0  # uniform yaw in (-pi, pi] has std 1.81
    assert sorted(A1_TASKS.names()) == ["8dir", "8dir_any_yaw", "straight"]


@pytest.mark.parametrize(
    "name",
    [
        "UnitreeA1.jump.torque",
        "UnitreeA1.straight.velocity",
        "UnitreeB2.straight.torque",
        "UnitreeA1.straight.torque.extra",
    ],
)
def test_unknown_names_raise_with_valid_choices(name):
    with pytest.raises(UnknownEnvironmentError) as err:
        LocoEnv.make(name)
    assert "expected" in str(err.value)


def test_bad_actions_raise_clear_errors():
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    env.reset()
    with pytest.raises(ActionError, match=r"shape \(12,\)"):
        env.step(np.zeros(11))
    with pytest.raises(ActionError, match="NaN"):
        env.step(np.full(12, np.nan))
    with pytest.raises(ValueError, match="reset state"):
        env.reset(np.zeros(5))


def test_reset_from_state_vector_and_obs_from_state_match_step():
    env = LocoEnv.make("UnitreeA1.8dir.torque", seed=0)
    env.reset()
    rng = np.random.default_rng(0)
    for _ in range(5):
        obs, *_ = env.step(rng.uniform(-0.2, 0.2, 12))
    np.testing.assert_array_equal(env.obs_from_state(env.data.qpos, env.data.qvel, env.goal), obs)
    vector = np.concatenate([env.data.qpos, env.data.qvel, env.goal])
    np.testing.assert_allclose(env.reset(vector), obs)
    # batched observations equal per-row observations
    qpos = np.stack([env.data.qpos] * 3)
    qvel = np.stack([env.data.qvel] * 3)
    np.testing.assert_allclose(env.obs_from_state(qpos, qvel, env.goal), np.stack([obs] * 3))


def test_render_and_mp4(tmp_path):
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    env.reset()
    frames = []
    for _ in range(6):
        env.step(np.zeros(12))
        frames.append(env.render(width=160, height=96))
    env.stop()
    assert frames[0].shape == (96, 160, 3) and frames[0].dtype == np.uint8
    assert frames[0].std() > 5  # not a blank image
    path = write_video(tmp_path / "clip.mp4", frames, fps=25)
    assert path.stat().st_size > 1000
    assert not list(tmp_path.glob(".*tmp*"))


def test_thesis_expert_data_never_falls_and_its_coordinates_agree_with_ours():
    """LocoMuJoCo's A1 MPC data (the thesis's expert, tests/data/README.md) in our coordinates:
    trunk height = 0.43 + trunk_tz, orientation = the hinge chain list (x), tilt (y), rotation (z).
    No state of it is a fall, and its heights sit above 0.19 m, where the thesis limit lies."""
    from pathlib import Path

    from scipy.spatial.transform import Rotation

    data = np.load(Path(__file__).parent / "data" / "locomujoco_a1_walk_straight.npz", allow_pickle=False)
    env = LocoEnv.make("UnitreeA1.straight.torque")
    qpos = np.zeros((len(data["q_trunk_tz"]), env.model.nq))
    qpos[:, 0], qpos[:, 1], qpos[:, 2] = data["q_trunk_tx"], data["q_trunk_ty"], 0.43 + data["q_trunk_tz"]
    euler = np.stack([data["q_trunk_list"], data["q_trunk_tilt"], data["q_trunk_rotation"]], axis=1)
    qpos[:, 3:7] = Rotation.from_euler("XYZ", euler).as_quat(scalar_first=True)
    for name, index in zip(env.robot.joint_names, env.layout.joint_pos):
        qpos[:, index] = data[f"q_{name}"]
    assert 0.21 < qpos[:, 2].min() and qpos[:, 2].max() < 0.29
    assert not env.fall_check(qpos).any()
    rpy = quat_to_rpy(qpos[:, 3:7])  # our roll/pitch match its list/tilt at this small yaw
    np.testing.assert_allclose(rpy[:, :2], euler[:, :2], atol=1e-3)


def test_thesis_contact_model_is_an_option_and_stands():
    import mujoco

    from mushroom_loco.registry import UnknownNameError

    env = LocoEnv.make("UnitreeA1.straight.position", contact_model="thesis", seed=0)
    model = env.model
    assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC and model.opt.impratio == 100.0
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
    foot = model.geom("FR_foot").id
    assert model.geom_condim[foot] == 6 and model.geom_priority[foot] == 1
    assert LocoEnv.make("UnitreeA1.straight.position").model.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL
    env.reset()
    hold = env.control.action_for_pose(env.robot.default_pose)
    for _ in range(200):
        _, _, absorbing, _ = env.step(hold)
        assert not absorbing
    assert 0.22 < env.base_height < 0.3
    with pytest.raises(UnknownNameError, match="fast, thesis"):
        LocoEnv.make("UnitreeA1.straight.torque", contact_model="soft")


def test_the_heading_frame_observation_sees_every_yaw_alike():
    """``heading_frame=True`` (the thesis's future work): a state turned about z with its goal gives
    the same 36-D observation; the thesis's world-frame one does not."""
    from mushroom_loco.environments.mdp.initial_state import InitialState, rotate_state_yaw
    from mushroom_loco.environments.tasks.unitree_a1 import HEADING_FRAME_PARTS

    env = LocoEnv.make("UnitreeA1.8dir_any_yaw.torque", seed=0, heading_frame=True)
    thesis = LocoEnv.make("UnitreeA1.8dir_any_yaw.torque", seed=0)
    assert env.info.observation_space.shape == (36,) and env.observation.parts == HEADING_FRAME_PARTS
    env.reset()
    rng = np.random.default_rng(0)
    for _ in range(20):
        env.step(rng.uniform(-0.3, 0.3, 12))
    state = InitialState(env.data.qpos.copy(), env.data.qvel.copy(), env.goal)
    assert np.linalg.norm(state.qvel[:2]) > 0.01  # a moving base: the velocity must turn too
    reference = env.obs_from_state(state.qpos, state.qvel, state.goal)
    for angle in (0.7, -2.0, 3.1):
        turned = rotate_state_yaw(state, env.core.layout, angle)
        np.testing.assert_allclose(
            env.obs_from_state(turned.qpos, turned.qvel, turned.goal), reference, atol=1e-9
        )
        world = thesis.obs_from_state(turned.qpos, turned.qvel, turned.goal)
        assert np.abs(world - thesis.obs_from_state(state.qpos, state.qvel, state.goal)).max() > 0.1
    # the goal's direction relative to the heading: yaw ψ, world direction θ -> (cos(θ-ψ), sin(θ-ψ), v)
    yaw = quat_to_rpy(state.qpos[3:7])[2]
    theta = np.arctan2(state.goal[1], state.goal[0])
    goal_obs = reference[env.observation.slices["goal_heading"]]
    np.testing.assert_allclose(goal_obs, [np.cos(theta - yaw), np.sin(theta - yaw), state.goal[2]], atol=1e-9)
    with pytest.raises(ValueError, match="heading_frame=True sets the policy observation"):
        LocoEnv.make("UnitreeA1.straight.torque", heading_frame=True, foot_forces=True)

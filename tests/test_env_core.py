"""The environment core (LocoWorlds): hooks at per-world intervals, per-substep control laws,
per-world model parameters, observation groups on live states and dataset rows, stateful reward
terms, time-outs apart from absorbing states, the training-progress signal."""

import numpy as np
import pytest

from mushroom_loco.algorithms.vector_core import VectorCore
from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.mdp.control import ControlMode, PDControl, TorqueControl
from mushroom_loco.environments.mdp.hooks import Hook, PhaseClock
from mushroom_loco.environments.mdp.randomization import ModelRandomizer, RandomizationRanges

ENV = "UnitreeA1.straight.position"


def stand_action(env):
    return env.control.action_for_pose(env.robot.default_pose)


class RecordingHook(Hook):
    def __init__(self, interval):
        self.interval = interval
        self.calls = []

    def on_interval(self, worlds, ids):
        self.calls.append((worlds.progress.global_step, tuple(int(i) for i in ids)))


def test_interval_hook_fires_in_each_world_on_its_own_clock():
    hook = RecordingHook(interval=0.05)  # 5 control steps of 10 ms
    batched = BatchedLocoEnv(ENV, 3, seed=0, hooks=(hook,))
    batched.reset()
    hold = np.tile(stand_action(batched), (3, 1))
    fired = {0: [], 1: [], 2: []}
    for t in range(1, 13):
        batched.set_training_progress(global_step=t)
        batched.step(hold)
        if t == 2:
            batched.reset(mask=np.array([False, True, False]))  # world 1's clock restarts at t = 2
    for step, ids in hook.calls:
        for i in ids:
            fired[i].append(step)
    assert fired[0] == [5, 10] and fired[2] == [5, 10]
    assert fired[1] == [7, 12]


class TimeTorque(ControlMode):
    """A law that depends on simulation time: it must run at every physics substep to be seen."""

    name = "time_torque"
    per_substep = True

    def __init__(self, robot):
        self._limits = np.asarray(robot.torque_limits, dtype=float)
        self.times = []

    def _set_actuator(self, actuator, robot, i):
        TorqueControl._set_actuator(self, actuator, robot, i)

    def begin_step(self, action, ids):
        pass

    def substep_torques(self, ids, joint_pos, joint_vel, time):
        self.times.append(time.copy())
        return np.tile(np.sin(2 * np.pi * 25.0 * time)[:, None], (1, len(self._limits)))


def test_substep_control_law_runs_at_every_physics_substep():
    from mushroom_loco.environments.core.worlds import WorldPieces
    from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal
    from mushroom_loco.environments.tasks.unitree_a1 import THESIS_FALL_LIMITS
    from mushroom_loco.robots import get_robot

    robot = get_robot("a1")
    law = TimeTorque(robot)
    pieces = WorldPieces(robot=robot, control=law, goal=DirectionSpeedGoal(), fall_limits=THESIS_FALL_LIMITS)
    env = LocoEnv(pieces, seed=0)
    env.reset()
    env.step(np.zeros(12))
    times = np.concatenate(law.times)
    np.testing.assert_allclose(times, np.arange(10) * 0.001, atol=1e-12)  # 10 substeps of 1 ms
    np.testing.assert_allclose(env.data.ctrl, np.sin(2 * np.pi * 25.0 * 0.009), atol=1e-12)


def test_pd_law_with_action_prior_is_pd_plus_the_prior_torque():
    from mushroom_loco.robots import get_robot

    robot = get_robot("go2")
    law = PDControl(robot, action_scale=0.25)
    law.bind(2)
    action = np.full((2, 12), 0.4)
    law.begin_step(action, np.arange(2))
    q = np.tile(robot.default_qpos[7:], (2, 1)) + 0.05
    qd = np.full((2, 12), 0.3)
    kp, kd = np.asarray(robot.kp), np.asarray(robot.kd)
    pd = kp * (robot.default_qpos[7:] + 0.1 - q) - kd * qd
    np.testing.assert_allclose(law.substep_torques(np.arange(2), q, qd, np.zeros(2)), pd)
    law.prior_weight = 0.7  # the core sets it from the training progress before each step
    law.prior_targets[:] = robot.default_qpos[7:] - 0.2
    law.begin_step(action, np.arange(2))
    expected = np.clip(
        pd + 0.7 * (kp * (robot.default_qpos[7:] - 0.2 - q) - kd * qd),  # the prior is damped too
        -np.asarray(robot.torque_limits),
        np.asarray(robot.torque_limits),
    )
    np.testing.assert_allclose(law.substep_torques(np.arange(2), q, qd, np.zeros(2)), expected)


def test_pd_action_clip_bounds_the_targets():
    from mushroom_loco.robots import get_robot

    robot = get_robot("go2")
    boxed, wide = PDControl(robot), PDControl(robot, action_clip=100.0)
    for law in (boxed, wide):
        law.bind(1)
        law.begin_step(np.full((1, 12), 4.0), np.arange(1))
    np.testing.assert_allclose(boxed.targets - boxed.default_pose, 0.25)  # the thesis's [-1, 1]
    np.testing.assert_allclose(wide.targets - wide.default_pose, 1.0)  # legged_gym: 4 units pass
    with pytest.raises(ValueError, match="action_clip"):
        PDControl(robot, action_clip=0.0)
    env = LocoEnv.make("UnitreeGo2.trot")
    assert env.info.action_space.high[0] == 100.0 and env.control.action_clip == 100.0


def test_unitree_a1_runs_under_the_substep_pd_law():
    env = LocoEnv.make("UnitreeA1.straight.pd", seed=0)
    env.reset()
    for _ in range(50):
        _, _, absorbing, _ = env.step(np.zeros(12))  # targets = default pose
        assert not absorbing
    assert 0.2 < env.base_height < 0.3


@pytest.mark.parametrize("redraw", ["once", "reset"])
def test_per_world_parameters_differ_and_stay_put_unless_redrawn(redraw):
    ranges = RandomizationRanges(body_mass=(0.7, 1.3), friction=(0.5, 1.5), kp=(0.8, 1.2))
    randomizer = ModelRandomizer(ranges, redraw=redraw)
    batched = BatchedLocoEnv(ENV, 3, seed=0, hooks=(randomizer,))
    batched.reset()
    models = batched.core.models
    trunk = models[0].body("trunk").id
    masses = np.array([m.body_mass[trunk] for m in models])
    assert len({m.body_mass[trunk] for m in models}) == 3 and len({id(m) for m in models}) == 3
    np.testing.assert_allclose(masses, 4.713 * randomizer.values["body_mass"], rtol=1e-6)
    kp = np.array([m.actuator_gainprm[0, 0] for m in models])
    np.testing.assert_allclose(kp, 100.0 * randomizer.values["kp"])
    hold = np.tile(stand_action(batched), (3, 1))
    for _ in range(30):
        batched.step(hold)
    heights = batched.qpos[:, 2].copy()
    assert np.ptp(heights) > 1e-4  # different masses and gains: different physics, same actions
    batched.reset()
    after = np.array([m.body_mass[trunk] for m in models])
    if redraw == "once":
        np.testing.assert_array_equal(after, masses)
    else:
        assert not np.any(after == masses)


def test_policy_and_critic_groups_from_live_states_equal_dataset_rows():
    critic = (
        "base_lin_vel_body",
        "base_ang_vel",
        "projected_gravity",
        "joint_pos_rel",
        "feet_pos_heading",
        "last_action",
        "foot_contacts",
    )
    batched = BatchedLocoEnv(
        "UnitreeA1.8dir_any_yaw.torque", 3, seed=1, observation_groups={"critic": critic}
    )
    env = batched
    batched.reset()
    rng = np.random.default_rng(0)
    for _ in range(5):
        actions = rng.uniform(-0.2, 0.2, (3, 12))
        obs, _, _, info = batched.step(actions)
    qpos, qvel, goal = batched.qpos.copy(), batched.qvel.copy(), batched.goals.copy()
    np.testing.assert_array_equal(env.obs_from_state(qpos, qvel, goal), obs)
    contacts = np.array([info["obs_critic"][i, -4:] > 0.5 for i in range(3)])
    rows = env.obs_from_state(qpos, qvel, goal, group="critic", action=actions, contacts=contacts)
    np.testing.assert_allclose(rows, info["obs_critic"], atol=1e-12)
    assert info["obs_critic"].shape == (3, 3 + 3 + 3 + 12 + 12 + 12 + 4)
    # the critic's privileged body-frame velocity is the world velocity rotated into the base
    gravity = info["obs_critic"][:, 6:9]
    np.testing.assert_allclose(np.linalg.norm(gravity, axis=1), 1.0)
    with pytest.raises(ValueError, match="action"):
        env.obs_from_state(qpos, qvel, goal, group="critic")  # dataset rows without actions


def test_feet_positions_follow_forward_kinematics_of_the_state():
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0, observation_parts=("feet_pos_heading",))
    obs = env.reset()
    sites = [env.data.site_xpos[env.model.site(f).id] - env.data.qpos[:3] for f in env.robot.feet]
    np.testing.assert_allclose(obs, np.concatenate(sites), atol=1e-9)  # yaw 0: heading frame = world
    assert np.all(obs.reshape(4, 3)[:, 2] < -0.2)  # feet below the trunk


def test_stateful_reward_term_resets_with_its_world():
    reward = {"feet_air_time": 1.0, "alive": 0.1}
    batched = BatchedLocoEnv("UnitreeA1.straight.torque", 2, seed=0, reward=reward)
    batched.reset()
    term = batched.core.reward.terms["feet_air_time"]
    rng = np.random.default_rng(0)
    for _ in range(8):
        _, r, _, info = batched.step(rng.uniform(-0.5, 0.5, (2, 12)))
    assert "reward_group_task" in info and np.all(np.isfinite(r))
    before = term.air_time.copy()
    assert before[0].any() and before[1].any()  # swinging feet have been in the air
    batched.reset(mask=np.array([True, False]))
    np.testing.assert_array_equal(term.air_time[0], 0.0)
    np.testing.assert_array_equal(term.air_time[1], before[1])
    assert len(batched.core.finished_episodes) == 0  # a reset that cuts an episode logs nothing


def test_timeouts_are_not_absorbing_in_the_single_env_and_vector_core_dataset():
    env = LocoEnv.make(ENV, seed=0, horizon=5, reward={"alive": 1.0, "velocity_tracking": 2.0})
    env.reset()
    flags = [env.step(stand_action(env))[2:] for _ in range(5)]
    assert [absorbing for absorbing, _ in flags] == [False] * 5
    assert [info["timeout"] for _, info in flags] == [False] * 4 + [True]
    (episode,) = env.core.finished_episodes  # the time-out ended the episode: its term sums are logged
    assert episode["alive"] == 5.0
    assert episode["velocity_tracking"] == pytest.approx(
        2.0 * sum(i["reward_velocity_tracking"] for _, i in flags)
    )

    class Hold:
        policy = None

        def draw_action(self, states):
            return np.tile(stand_action(env), (len(states), 1))

        def episode_start(self):
            pass

        def fit(self, dataset, **info):
            self.dataset = dataset

        def stop(self):
            pass

    agent = Hold()
    batched = BatchedLocoEnv(ENV, 2, seed=0, horizon=5)
    core = VectorCore(agent, batched)
    core.learn(n_steps=24, n_steps_per_fit=24, quiet=True)
    absorbing = np.array([step[4] for step in agent.dataset])
    last = np.array([step[5] for step in agent.dataset])
    assert not absorbing.any()
    np.testing.assert_array_equal(np.flatnonzero(last), [4, 9, 11, 16, 21, 23])  # 12 steps per world
    assert batched.core.progress.global_step == 24


def test_phase_clock_advances_per_world_and_restarts_at_reset():
    batched = BatchedLocoEnv(ENV, 2, seed=0, hooks=(PhaseClock(period=0.5),), observation_parts=("phase",))
    batched.reset()
    hold = np.tile(stand_action(batched), (2, 1))
    for _ in range(10):
        obs, *_ = batched.step(hold)
    np.testing.assert_allclose(batched.core.phase, 0.2)
    np.testing.assert_allclose(obs[:, 0], np.sin(2 * np.pi * 0.2))
    batched.reset(mask=np.array([False, True]))
    np.testing.assert_allclose(batched.core.phase, [0.2, 0.0])


def test_bad_core_options_raise():
    with pytest.raises(ValueError, match="unknown observation parts"):
        LocoEnv.make(ENV, observation_groups={"critic": ("joint_torques",)})
    with pytest.raises(ValueError, match="shorter than the control step"):
        LocoEnv.make(ENV, hooks=(RecordingHook(interval=0.001),))
    with pytest.raises(ValueError, match="low <= high"):
        RandomizationRanges(body_mass=(1.2, 0.8))
    with pytest.raises(TypeError, match="BatchedLocoEnv"):
        LocoEnv.make(ENV, n_worlds=2)
    with pytest.raises(TypeError, match="unknown env options \\['horizn'\\]"):
        LocoEnv.make(ENV, horizn=10)


def test_observation_noise_is_per_term_on_live_states_only_and_seeded():
    noise = {"policy": {"joint_vel": 0.5}}
    runs = []
    for _ in range(2):
        env = LocoEnv.make(ENV, seed=3, observation_noise=noise)
        env.reset()
        obs, *_ = env.step(stand_action(env))
        runs.append(obs)
    clean = env.obs_from_state(env.data.qpos, env.data.qvel, env.goal)
    block = env.observation.slices["joint_vel"]
    np.testing.assert_array_equal(runs[0], runs[1])  # same seed, same noise
    others = np.ones(env.observation.dim, dtype=bool)
    others[block] = False
    np.testing.assert_array_equal(obs[others], clean[others])  # other terms untouched
    assert 0.2 < np.std(obs[block] - clean[block]) < 1.0
    with pytest.raises(ValueError, match="noise"):
        LocoEnv.make(ENV, observation_noise={"policy": {"feet_pos_heading": 0.1}})


def test_worlds_left_out_of_a_masked_step_draw_no_noise():
    """A world not stepped keeps its generator, so it stays in step with a single env of its seed."""
    from mushroom_loco.environments.core.batched import BatchedLocoEnv

    noise = {"policy": {"joint_vel": 0.5}}
    batched = BatchedLocoEnv(ENV, 2, seed=3, n_threads=1, observation_noise=noise)
    single = LocoEnv.make(ENV, seed=4, observation_noise=noise)  # ≡ world 1
    batched.reset()
    single.reset()
    action = stand_action(single)
    for _ in range(3):
        batched.step(np.tile(action, (2, 1)), mask=np.array([True, False]))
    for _ in range(3):
        obs, *_ = batched.step(np.tile(action, (2, 1)))
        expected, *_ = single.step(action)
        np.testing.assert_array_equal(obs[1], expected)

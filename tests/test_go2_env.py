"""The APEX Go2 environment: observation layout, PD + prior torques at each substep, reference
clips (kinematic replay scores the imitation terms at their maximum, RSI + prior stands), falls
vs time-outs, domain randomization and pushes per world, mushroom-rl Core, batched = single."""

import numpy as np
import pytest
from mushroom_rl.core import Agent, Core

from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.mdp.perturbations import VelocityPush
from mushroom_loco.environments.mdp.randomization import APEX_RANDOMIZATION
from mushroom_loco.environments.mdp.rewards import RewardContext
from mushroom_loco.environments.tasks.unitree_go2 import APEX_DEFAULT_POSE, GO2_TASKS
from mushroom_loco.kinematics.view import StateView

REFERENCE_TASKS = ("trot", "pace", "pronk", "canter", "multi")
QUIET = dict(randomization=None, pushes=False)


def test_tasks_are_registered_with_the_apex_timing():
    assert set(GO2_TASKS.names()) == {"trot", "pace", "pronk", "canter", "multi", "gaits", "velocity"}
    env = LocoEnv.make("UnitreeGo2.trot")
    assert env.info.dt == pytest.approx(0.02) and env.model.opt.timestep == pytest.approx(0.005)
    assert env.info.horizon == 1000  # 20 s
    np.testing.assert_allclose(env.control.default_pose, APEX_DEFAULT_POSE)


def test_reward_weights_are_per_second_as_legged_gym():
    from mushroom_loco.environments.tasks.unitree_go2 import reward_groups

    env = LocoEnv.make("UnitreeGo2.trot")
    paper = reward_groups("paper", env.reference)
    assert env.core.reward.groups["task"]["lin_vel_tracking"] == pytest.approx(
        paper["task"]["lin_vel_tracking"] * 0.02
    )
    assert env.core.reward.groups["imitation"]["imitation_joint_angles"] == pytest.approx(1.5 * 0.02)


def test_observation_dimensions_and_order():
    env = LocoEnv.make("UnitreeGo2.velocity", seed=0, **QUIET)
    assert env.observation.parts == ("projected_gravity", "goal", "joint_pos_rel", "joint_vel", "last_action")
    assert env.observation.dim == 42 and env.core.observations["critic"].dim == 48
    obs = env.reset()
    np.testing.assert_allclose(obs[0:3], [0.0, 0.0, -1.0], atol=1e-9)  # level at reset
    np.testing.assert_allclose(obs[3:6], env.goal * [2.0, 2.0, 0.25])  # scaled command
    np.testing.assert_allclose(obs[6:18], 0.0, atol=1e-12)  # at the default pose
    action = np.linspace(-0.5, 0.5, 12)
    obs, _, _, info = env.step(action)
    np.testing.assert_array_equal(obs[30:42], action)  # previous action, unscaled
    critic = info["obs_critic"]
    body_velocity = env.core.view().to_base(env.data.qvel[None, :3])[0]
    np.testing.assert_allclose(critic[0:3], 2.0 * body_velocity)
    np.testing.assert_allclose(critic[3:6], 0.25 * env.data.qvel[3:6])
    np.testing.assert_allclose(critic[6:], obs)
    trot = LocoEnv.make("UnitreeGo2.trot", seed=0, **QUIET)
    obs = trot.reset()
    assert trot.observation.dim == 43 and obs[42] == trot.reference.frame[0] / trot.reference.length


def test_pd_and_prior_torque_equal_the_formula_at_every_substep():
    env = LocoEnv.make("UnitreeGo2.trot", seed=3, pushes=False)  # randomization on: offsets, strengths
    env.reset()
    env.core.progress.action_prior_weight = 0.6
    law, calls = env.control, []
    original = law.substep_torques

    def recording(ids, q, qd, time):
        tau = original(ids, q, qd, time)
        calls.append((q.copy(), qd.copy(), tau.copy()))
        return tau

    law.substep_torques = recording
    action = np.full(12, 0.3)
    prior = law.prior_targets[0].copy()
    env.step(action)
    assert len(calls) == 4  # 4 substeps
    kp, kd, offset, strength = law.kp[0], law.kd[0], law.motor_offsets[0], law.motor_strengths[0]
    assert np.all(offset != 0.0) and np.all(strength != 1.0)
    limits = np.asarray(env.robot.torque_limits)
    for q, qd, tau in calls:
        pd = kp * (np.asarray(APEX_DEFAULT_POSE) + 0.25 * action - q[0] + offset) - kd * qd[0]
        expected = np.clip(strength * (pd + 0.6 * (kp * (prior - q[0]) - kd * qd[0])), -limits, limits)
        np.testing.assert_allclose(tau[0], expected, rtol=1e-12)


def test_the_actuator_pd_law_applies_the_same_torques_as_the_python_law():
    """PD + prior folded into MuJoCo affine actuators (per-world bias parameters under randomization)
    integrates the same trajectories as the law computed in Python before every substep, with the
    Euler integrator (implicitfast would treat the damping term implicitly)."""
    import mujoco

    runs = []
    for law in ("python", "actuator"):
        batched = BatchedLocoEnv("UnitreeGo2.trot", 3, seed=4, pushes=False, pd_law=law)
        for model in batched.core.models:
            model.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
        batched.core.progress.action_prior_weight = 0.7
        batched.reset()
        actions = np.random.default_rng(0).uniform(-1, 1, (8, 3, 12))
        qpos = []
        for t, action in enumerate(actions):
            if t == 4:
                batched.core.progress.action_prior_weight = 0.3  # the schedule moves: B changes
            batched.step(action)
            qpos.append(batched.qpos.copy())
        runs.append(np.array(qpos))
        forces = [data.actuator_force.copy() for data in batched.core.datas]
    np.testing.assert_allclose(runs[1], runs[0], atol=1e-9)
    assert np.ptp(np.array(forces)) > 1.0  # nontrivial torques


@pytest.mark.parametrize("task", REFERENCE_TASKS)
def test_kinematic_replay_scores_the_imitation_terms_at_their_maximum(task):
    env = LocoEnv.make(f"UnitreeGo2.{task}", seed=0, **QUIET)
    env.reset()
    reference = env.reference
    rows = np.arange(0, reference.length, 37)
    clip = reference.clip
    view = StateView(env.layout, env.robot, env.model, clip.qpos[rows], clip.qvel[rows], clip.goals[rows])
    reference.frame = rows  # the replayed frames are where each "world" stands in the clip
    ctx = RewardContext(
        view, np.zeros(len(rows), bool), None, None, None, env.info.dt, np.ones(len(rows), bool)
    )
    for name in ("imitation_joint_angles", "imitation_foot_positions"):
        values = env.core.reward.terms[name](ctx)
        assert values.min() > 0.999, (name, values.min())
    np.testing.assert_allclose(env.core.reward.terms["body_height"](ctx), 0.0, atol=1e-20)


def test_the_footfall_term_pays_the_clips_contacts_and_not_their_opposite():
    env = LocoEnv.make("UnitreeGo2.pace", seed=0, reward_weights="paper_contacts", **QUIET)
    env.reset()
    reference = env.reference
    assert "imitation_foot_contacts" in env.core.reward.groups["imitation"]
    # the pace clip: feet on the ground 59-71 % of the time, the lateral pairs together
    np.testing.assert_allclose(reference.foot_contacts.mean(0), [0.59, 0.67, 0.67, 0.71], atol=0.01)
    rows = np.arange(0, reference.length, 37)
    clip, term = reference.clip, env.core.reward.terms["imitation_foot_contacts"]
    reference.frame = rows
    for contacts, expected in ((reference.foot_contacts[rows], 1.0), (~reference.foot_contacts[rows], 0.0)):
        view = StateView(
            env.layout, env.robot, env.model, clip.qpos[rows], clip.qvel[rows], contacts=contacts
        )
        ctx = RewardContext(
            view, np.zeros(len(rows), bool), None, None, None, env.info.dt, np.ones(len(rows), bool)
        )
        np.testing.assert_allclose(term(ctx), expected)
    with pytest.raises(ValueError, match="paper_contacts"):
        LocoEnv.make("UnitreeGo2.pace", reward_weights="contacts")


@pytest.mark.parametrize("task", REFERENCE_TASKS)
def test_reference_state_init_with_the_full_prior_and_zero_action_stays_up_two_seconds(task):
    env = LocoEnv.make(f"UnitreeGo2.{task}", seed=1, **QUIET)
    env.core.progress.action_prior_weight = 1.0
    for _ in range(3):
        env.reset()
        start = env.reference.frame[0]
        for _ in range(100):
            _, _, absorbing, _ = env.step(np.zeros(12))
            assert not absorbing
        assert env.reference.frame[0] == (start + 100) % env.reference.length


def test_base_contact_is_absorbing_and_the_horizon_is_not():
    env = LocoEnv.make("UnitreeGo2.velocity", seed=0, horizon=5, **QUIET)
    env.reset()
    flags = [env.step(np.zeros(12))[2:] for _ in range(5)]
    assert not any(absorbing for absorbing, _ in flags) and flags[-1][1]["timeout"]
    lying = env.robot.default_qpos.copy()
    lying[2] = 0.05  # the base box (half height 0.057) in the floor
    from mushroom_loco.environments import InitialState

    env.reset(InitialState(lying, np.zeros(env.model.nv)))
    assert env.step(np.zeros(12))[2]


def test_randomized_parameters_lie_in_their_ranges_and_differ_between_worlds():
    batched = BatchedLocoEnv("UnitreeGo2.trot", 4, seed=0, pushes=False)
    batched.reset()
    (randomizer,) = [h for h in batched.core.hooks if type(h).__name__ == "ModelRandomizer"]
    values, r = randomizer.values, APEX_RANDOMIZATION
    for name in ("added_base_mass", "friction", "motor_offset", "motor_strength"):
        low, high = getattr(r, name)
        assert np.all((values[name] >= low) & (values[name] <= high)), name
        assert len(np.unique(values[name])) > 1, name
    for axis, (low, high) in enumerate(r.base_com):
        assert np.all((values["base_com"][:, axis] >= low) & (values["base_com"][:, axis] <= high))
    base = batched.core.model.body("base").id
    nominal = LocoEnv.make("UnitreeGo2.trot", **QUIET).model.body_mass[base]
    masses = [m.body_mass[base] for m in batched.core.models]
    np.testing.assert_allclose(masses, nominal + values["added_base_mass"])
    np.testing.assert_array_equal(batched.control.motor_offsets, values["motor_offset"])


def test_a_push_changes_the_base_velocity_by_the_drawn_amount():
    push = VelocityPush(interval=0.1, max_xy=1.0, max_yaw=0.5)
    batched = BatchedLocoEnv("UnitreeGo2.velocity", 2, seed=0, randomization=None, pushes=push)
    batched.reset()
    before = batched.qvel.copy()
    push.on_interval(batched.core, np.array([1]))
    delta = batched.qvel - before
    np.testing.assert_allclose(delta[1, [0, 1, 5]], push.last_push[1])
    np.testing.assert_array_equal(delta[0], 0.0)
    assert np.abs(push.last_push[1, :2]).max() <= 1.0 and abs(push.last_push[1, 2]) <= 0.5


def test_the_authors_code_randomization_adds_a_point_mass_and_scales_the_links():
    import mujoco

    from mushroom_loco.environments.mdp.randomization import APEX_CODE_RANDOMIZATION, RandomizationRanges

    nominal = LocoEnv.make("UnitreeGo2.trot", **QUIET).model
    base = nominal.body("base").id
    # a fixed draw: 2 kg at (0.2, 0.1, 0) in the base frame, every link x 1.1 and + 0.0625 kg
    fixed = RandomizationRanges(
        added_base_mass=(2.0, 2.0),
        base_com=((0.2, 0.2), (0.1, 0.1), (0.0, 0.0)),
        base_com_point_mass=True,
        link_added_mass=(0.0625, 0.0625),
        link_mass=(1.1, 1.1),
    )
    batched = BatchedLocoEnv("UnitreeGo2.trot", 2, seed=0, randomization=fixed, pushes=False)
    batched.reset()
    model = batched.core.models[1]
    m0, c0, p = nominal.body_mass[base], nominal.body_ipos[base], np.array([0.2, 0.1, 0.0])
    com = (m0 * c0 + 2.0 * p) / (m0 + 2.0)
    np.testing.assert_allclose(model.body_ipos[base], com, atol=1e-12)  # moved by 2 / (m0 + 2) of p - c0
    assert np.linalg.norm(com - c0) < 0.25 * np.linalg.norm(p - c0)
    assert model.body_mass[base] == pytest.approx(m0 + 2.0 + 0.0625)

    def world_inertia(model_, body):  # about the body's CoM, in the body frame
        rotation = np.zeros(9)
        mujoco.mju_quat2Mat(rotation, model_.body_iquat[body])
        rotation = rotation.reshape(3, 3)
        return rotation @ np.diag(model_.body_inertia[body]) @ rotation.T

    def shifted(inertia, m, d):
        return inertia + m * (d @ d * np.eye(3) - np.outer(d, d))

    expected = shifted(world_inertia(nominal, base), m0, c0 - com) + shifted(np.zeros((3, 3)), 2.0, p - com)
    scale = (m0 + 2.0 + 0.0625) / (m0 + 2.0)  # the per-body added mass scales the inertia along
    np.testing.assert_allclose(world_inertia(model, base), expected * scale, atol=1e-9)
    links = [b for b in range(1, nominal.nbody) if b != base and nominal.body_mass[b] > 0]
    np.testing.assert_allclose(model.body_mass[links], nominal.body_mass[links] * 1.1 + 0.0625)
    batched.reset()  # a redraw starts from the nominal model again: nothing compounds
    np.testing.assert_allclose(
        batched.core.models[1].body_mass[links], nominal.body_mass[links] * 1.1 + 0.0625
    )
    # the preset's draws lie in the code's ranges, and the robot stands on them
    env = BatchedLocoEnv("UnitreeGo2.trot", 4, seed=1, randomization=APEX_CODE_RANDOMIZATION, pushes=False)
    env.reset()
    (randomizer,) = [h for h in env.core.hooks if type(h).__name__ == "ModelRandomizer"]
    assert np.all(np.abs(randomizer.values["motor_offset"]) <= 0.035)
    assert np.all((randomizer.values["kp"] >= 0.9) & (randomizer.values["kp"] <= 1.1))
    shift = [np.linalg.norm(m.body_ipos[base] - c0) for m in env.core.models]
    assert max(shift) < 0.06  # Table 5's ±20 cm read as the code does: a few cm of CoM
    with pytest.raises(ValueError, match="give both ranges"):
        RandomizationRanges(base_com=((0, 0),) * 3, base_com_point_mass=True)
    with pytest.raises(ValueError, match="give one of them"):
        RandomizationRanges(body_mass=(0.9, 1.1), link_mass=(0.9, 1.1))


def test_the_authors_code_pushes_set_the_base_velocity():
    from mushroom_loco.environments.mdp.perturbations import APEX_CODE_PUSH

    push = VelocityPush(interval=0.1, max_xy=0.6, max_yaw=0.8, mode="set", all_axes=True)
    batched = BatchedLocoEnv("UnitreeGo2.velocity", 2, seed=0, randomization=None, pushes=push)
    batched.reset()
    batched.step(np.zeros((2, 12)))
    before = batched.qvel.copy()
    push.on_interval(batched.core, np.array([1]))
    np.testing.assert_allclose(batched.qvel[1, :6][[0, 1, 3, 4, 5]], push.last_push[1])  # set, not added
    np.testing.assert_array_equal(batched.qvel[0], before[0])
    assert np.abs(push.last_push[1, :2]).max() <= 0.6 and np.abs(push.last_push[1, 2:]).max() <= 0.8
    assert APEX_CODE_PUSH == dict(interval=4.0, max_xy=0.6, max_yaw=0.8, mode="set", all_axes=True)
    with pytest.raises(ValueError, match="mode"):
        VelocityPush(mode="kick")


def test_stock_mushroom_core_runs_and_batched_world_i_equals_single_env_seed_plus_i():
    class Zero(Agent):
        def __init__(self, info):
            super().__init__(info, None)

        def draw_action(self, state):
            return np.zeros(12)

        def episode_start(self):
            pass

        def fit(self, dataset, **info):
            self.n = len(dataset)

    env = LocoEnv.make("UnitreeGo2.multi", seed=0)
    agent = Zero(env.info)
    Core(agent, env).learn(n_steps=60, n_steps_per_fit=60, quiet=True)
    assert agent.n == 60
    n, seed, steps = 3, 7, 40
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, n, 12))
    batched = BatchedLocoEnv("UnitreeGo2.trot", n, seed=seed, pushes=VelocityPush(interval=0.2))
    first, _ = batched.reset()
    sequences = [[first[i]] for i in range(n)]
    for t in range(steps):
        o, _, absorbing, _ = batched.step(actions[t])
        fresh = batched.reset(mask=absorbing)[0] if absorbing.any() else None
        for i in range(n):
            sequences[i].append(o[i])
            if absorbing[i]:
                sequences[i].append(fresh[i])
    assert sum(len(seq) for seq in sequences) > n * (steps + 1)  # worlds fell and were reset on their own
    for i in range(n):  # randomization, pushes and RSI on: each world draws from its own generator
        single = LocoEnv.make("UnitreeGo2.trot", seed=seed + i, pushes=VelocityPush(interval=0.2))
        expected = [single.reset()]
        for t in range(steps):
            o, _, absorbing, _ = single.step(actions[t, i])
            expected.append(o)
            if absorbing:
                expected.append(single.reset())
        np.testing.assert_array_equal(np.array(sequences[i]), np.array(expected))

"""Batched env and VectorCore: exact agreement with single envs, per-world resets, the dataset
layout of mushroom-rl's Core (same GAE inputs), and every agent running on it."""

import numpy as np
import pytest
import torch
from mushroom_rl.core import Agent, Core
from mushroom_rl.utils.dataset import parse_dataset
from mushroom_rl.utils.value_functions import compute_gae

from mushroom_loco.algorithms import GAIL, VAIL, Demonstrations, DiscriminatorConfig, GAILfO, VAILfO
from mushroom_loco.algorithms.policy_optimizers import PolicyOptimizerConfig, build_policy_optimizer
from mushroom_loco.algorithms.vector_core import VectorCore
from mushroom_loco.environments import ActionError, InitialState, LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv

ENV = "UnitreeA1.8dir_any_yaw.torque"
SMALL_POLICY = dict(actor_hidden=(16,), critic_hidden=(16,), critic_epochs=1, ppo_epochs=1)


class LinearAgent(Agent):
    """Deterministic a = tanh(W s): the same transitions wherever it runs; records its fits."""

    def __init__(self, info):
        super().__init__(info, None)
        self.weights = np.random.default_rng(0).normal(scale=0.3, size=(12, info.observation_space.shape[0]))
        self.fits = []

    def draw_action(self, state):
        if state.ndim == 2:  # row by row: the same floating-point operations as for one state
            return np.stack([self.draw_action(s) for s in state])
        return np.tanh(self.weights @ state)

    def episode_start(self):
        pass

    def fit(self, dataset, **info):
        self.fits.append((dataset, info))


def test_world_i_reproduces_single_env_with_seed_plus_i():
    n, seed, steps = 3, 5, 150
    batched = BatchedLocoEnv(ENV, n, seed=seed)
    actions = np.random.default_rng(0).uniform(-0.6, 0.6, (steps, n, 12))
    obs = [batched.reset()[0]]
    resets = np.zeros(n, dtype=int)
    for t in range(steps):
        o, _, absorbing, _ = batched.step(actions[t])
        obs.append(o)
        if absorbing.any():
            resets += absorbing
            obs.append(batched.reset(mask=absorbing)[0])
    assert resets.sum() > 0  # worlds fell and were reset on their own
    for i in range(n):
        single = LocoEnv.make(ENV, seed=seed + i)
        expected = [single.reset()]
        for t in range(steps):
            o, _, absorbing, _ = single.step(actions[t, i])
            expected.append(o)
            if absorbing:
                expected.append(single.reset())
        got = batched_world_sequence(batched, actions, i, steps)
        np.testing.assert_array_equal(np.array(got), np.array(expected))


def batched_world_sequence(batched, actions, i, steps):
    """World i's observations in a fresh replay of the same batched run (resets included)."""
    batched.seed(5)
    seq = [batched.reset()[0][i]]
    for t in range(steps):
        o, _, absorbing, _ = batched.step(actions[t])
        seq.append(o[i])
        if absorbing.any():
            fresh = batched.reset(mask=absorbing)[0]
            if absorbing[i]:
                seq.append(fresh[i])
    return seq


def test_resets_touch_only_the_masked_worlds():
    batched = BatchedLocoEnv(ENV, 4, seed=0)
    before, _ = batched.reset()
    for _ in range(5):
        after, *_ = batched.step(np.zeros((4, 12)))
    mask = np.array([False, True, False, False])
    reset, _ = batched.reset(mask=mask)
    np.testing.assert_array_equal(reset[[0, 2, 3]], after[[0, 2, 3]])
    assert not np.array_equal(reset[1], after[1])
    frozen, *_ = batched.step(np.zeros((4, 12)), mask=np.array([True, False, True, True]))
    np.testing.assert_array_equal(frozen[1], reset[1])
    assert before.shape == (4, 37)
    with pytest.raises(ValueError, match=r"\(4, 12\)"):
        batched.step(np.zeros((3, 12)))
    with pytest.raises(ActionError, match="NaN"):
        batched.step(np.full((4, 12), np.nan))


CRITIC = ("joint_pos_rel", "last_action", "foot_contacts")


def test_reset_and_step_return_every_group_with_one_mask_signature():
    """The batched face: a reset gives every observation group as a step does (the critic's first
    observation without reaching into the core), noise-free and equal to ``observe``; ``reset`` and
    ``step`` take the same ``mask``; each world's groups equal ``LocoEnv(seed + i)``'s."""
    n, seed = 3, 2
    batched = BatchedLocoEnv(ENV, n, seed=seed, observation_groups={"critic": CRITIC})
    obs, info = batched.reset()
    assert set(info) == {"obs_critic"} and info["obs_critic"].shape == (n, batched.observations["critic"].dim)
    np.testing.assert_array_equal(info["obs_critic"], batched.observe("critic"))
    np.testing.assert_array_equal(obs, batched.observe("policy"))
    actions = np.random.default_rng(1).uniform(-0.3, 0.3, (4, n, 12))
    mask = np.array([True, False, True])
    rows = []
    for a in actions:
        step_obs, _, _, step_info = batched.step(a, mask=mask)
        rows.append((step_obs, step_info["obs_critic"]))
    again, again_info = batched.reset(mask=~mask)  # only world 1 restarts
    np.testing.assert_array_equal(again[mask], rows[-1][0][mask])
    np.testing.assert_array_equal(again_info["obs_critic"][mask], rows[-1][1][mask])
    for i in (0, 2):  # stepped every time: a single env with the same seed and actions agrees
        single = LocoEnv.make(ENV, seed=seed + i, observation_groups={"critic": CRITIC})
        np.testing.assert_array_equal(single.reset(), obs[i])
        for a, (step_obs, critic) in zip(actions, rows):
            o, _, _, single_info = single.step(a[i])
            np.testing.assert_array_equal(o, step_obs[i])
            np.testing.assert_array_equal(single_info["obs_critic"], critic[i])
    with pytest.raises(ValueError, match="no observation group 'disc'"):
        batched.observe("disc")
    with pytest.raises(ValueError, match="n_worlds"):
        BatchedLocoEnv(ENV, 0)


def test_batched_env_is_built_from_pieces_not_from_a_single_env():
    from mushroom_loco.environments import WorldPieces, pieces_of

    pieces = pieces_of(ENV, horizon=50)
    assert isinstance(pieces, WorldPieces) and pieces.horizon == 50
    batched = BatchedLocoEnv(pieces, 2, seed=0)
    assert batched.info.horizon == 50 and batched.dt == pytest.approx(0.01)
    assert not hasattr(batched, "env")
    assert batched.task == "8dir_any_yaw" and batched.reference is None  # the task's parts
    with pytest.raises(ValueError, match="already run an env"):
        BatchedLocoEnv(pieces, 2, seed=1)  # hooks and control modes hold one env's worlds
    with pytest.raises(TypeError, match="unknown env options"):
        BatchedLocoEnv(ENV, 2, horizn=50)
    with pytest.warns(DeprecationWarning, match="n_worlds"):
        assert BatchedLocoEnv(ENV, n_envs=2).n_worlds == 2


def test_vector_core_layout_matches_core_and_gives_same_gae():
    n, seed = 3, 11
    agent = LinearAgent(LocoEnv.make(ENV).info)
    batched = BatchedLocoEnv(ENV, n, seed=seed)
    VectorCore(agent, batched).learn(n_steps=n * 120, n_steps_per_fit=n * 120, quiet=True)
    dataset, info = agent.fits[0]
    assert len(dataset) == n * 120 and len(info["tracking_reward"]) == n * 120
    critic = build_policy_optimizer(batched.info, PolicyOptimizerConfig(kind="ppo", **SMALL_POLICY))._V
    gae_vector = gae(critic, dataset)
    for i in range(n):
        single = LinearAgent(batched.info)
        Core(single, LocoEnv.make(ENV, seed=seed + i)).learn(n_steps=120, n_steps_per_fit=120, quiet=True)
        segment = dataset[i * 120 : (i + 1) * 120]
        reference = single.fits[0][0]
        for got, want in zip(segment, reference):  # same transitions, in the same order
            for a, b in zip(got[:5], want[:5]):
                np.testing.assert_array_equal(a, b)
            assert got[5] == want[5] or (got is segment[-1] and got[5])  # segment end marked last
        for got, want in zip(gae_vector, gae(critic, reference)):
            np.testing.assert_allclose(got[i * 120 : (i + 1) * 120], want, rtol=1e-6, atol=1e-6)


def gae(critic, dataset):
    x, _, r, xn, absorbing, last = parse_dataset(dataset)
    return compute_gae(critic, x, xn, r, absorbing, last, 0.99, 0.95)


def test_vector_core_with_one_world_equals_core_for_mushroom_ppo():
    def collect(core_cls, env):
        torch.manual_seed(0)
        agent = build_policy_optimizer(env.info, PolicyOptimizerConfig(kind="ppo", **SMALL_POLICY))
        seen = []
        agent.fit = lambda dataset, **info: seen.append(dataset)
        core_cls(agent, env).learn(n_steps=200, n_steps_per_fit=100, quiet=True)
        return seen

    single = collect(Core, LocoEnv.make(ENV, seed=2))
    vector = collect(VectorCore, BatchedLocoEnv(ENV, 1, seed=2))
    assert len(single) == len(vector) == 2
    for ds_single, ds_vector in zip(single, vector):
        for got, want in zip(parse_dataset(ds_vector), parse_dataset(ds_single)):
            np.testing.assert_allclose(got[:-1], want[:-1], rtol=1e-6)


def test_evaluate_returns_whole_episodes_spread_over_worlds():
    batched = BatchedLocoEnv("UnitreeA1.straight.torque", 4, seed=0, horizon=30)
    agent = LinearAgent(batched.info)
    dataset = VectorCore(agent, batched).evaluate(n_episodes=6, quiet=True)
    lasts = [s[5] for s in dataset]
    assert sum(lasts) == 6 and lasts[-1]
    lengths = np.diff(np.r_[-1, np.flatnonzero(lasts)])
    assert lengths.max() <= 30


@pytest.mark.parametrize("algo", [GAIL, GAILfO, VAIL, VAILfO])
def test_vector_core_runs_each_agent(algo):
    batched = BatchedLocoEnv("UnitreeA1.straight.torque", 4, seed=0)
    rng = np.random.default_rng(0)
    demos = Demonstrations(
        rng.normal(size=(300, 37)), rng.normal(size=(300, 37)), rng.uniform(-1, 1, (300, 12))
    )
    agent = algo(
        batched.info,
        demos,
        PolicyOptimizerConfig(kind="ppo", **SMALL_POLICY),
        DiscriminatorConfig(hidden=(16,), batch_size=64, z_size=4, fit_every=1),
        seed=0,
    )
    VectorCore(agent, batched).learn(n_steps=240, n_steps_per_fit=80, quiet=True)
    assert agent.n_fits == 3 and np.isfinite(agent.fit_log[-1]["disc_loss"])


def test_batched_env_falls_where_single_env_falls():
    """Issue 10's cases (lying level, tilts just inside/outside the limits, standing) give the
    same absorbing flags after one step in the batched env as in the single env."""
    single = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    lying = single.robot.default_qpos.copy()
    lying[2] = 0.10
    cases = [lying, single.robot.default_qpos.copy()]
    for axis, limit in ((1, 0.2793), (2, 0.192)):
        for angle in (limit - 0.01, limit + 0.01, -limit - 0.01):
            qpos = single.robot.default_qpos.copy()
            qpos[3], qpos[3 + axis] = np.cos(angle / 2), np.sin(angle / 2)
            cases.append(qpos)
    states = [InitialState(q, np.zeros(single.model.nv)) for q in cases]
    batched = BatchedLocoEnv("UnitreeA1.straight.torque", len(states), seed=0)
    batched.reset(states=states)
    _, _, absorbing, _ = batched.step(np.zeros((len(states), 12)))
    expected = []
    for state in states:
        single.reset(state)
        expected.append(single.step(np.zeros(12))[2])
    np.testing.assert_array_equal(absorbing, expected)
    np.testing.assert_array_equal(absorbing, [True, False, False, True, True, False, True, True])

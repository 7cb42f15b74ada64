"""BatchedPPO, RolloutStorage and OnPolicyRunner: hand-computed GAE with a bootstrapped time-out,
the multi-critic advantage, learning a tiny batched task, save → load → act / continue, config
errors, and two iterations on the Go2 trot env.

GAE (Schulman et al., ICLR 2016) as the storage computes it, d_t = absorbing_t or time-out_t:

    δ_t = r_t + γ V(s_{t+1}) (1 − d_t) − V(s_t)
    A_t = δ_t + γ λ (1 − d_t) A_{t+1},    value target R_t = A_t + V(s_t)

where a time-out has already added γ V(s'_timeout) to its reward r_t (rsl_rl's bootstrap).
"""

import math

import numpy as np
import pytest
import torch
from mushroom_rl.core import Core, MDPInfo
from mushroom_rl.utils.spaces import Box

from mushroom_loco.algorithms import BatchedPPO, OnPolicyRunner, PPOConfig, RolloutStorage

TINY = dict(actor_hidden=(32, 32), critic_hidden=(32, 32))


class PointMasses:
    """N independent 1-D point masses x ← x + 0.1·a that should reach the origin; reward
    −|x| − 0.01|a|, episodes of ``horizon`` steps end in a time-out (never absorbing).
    Same ``reset(mask)`` / ``step(actions)`` / ``info["timeout"]`` API as ``BatchedLocoEnv``."""

    def __init__(self, n_worlds: int = 16, horizon: int = 50, seed: int = 0) -> None:
        self.n_worlds, self.horizon = n_worlds, horizon
        self.rng = np.random.default_rng(seed)
        self.x = np.zeros(n_worlds)
        self.t = np.zeros(n_worlds, dtype=int)
        self.info = MDPInfo(
            Box(-np.full(1, 10.0), np.full(1, 10.0)), Box(-np.ones(1), np.ones(1)), 0.99, horizon
        )

    def reset(self, mask: np.ndarray | None = None) -> tuple[np.ndarray, dict]:
        ids = np.arange(self.n_worlds) if mask is None else np.flatnonzero(mask)
        self.x[ids] = self.rng.uniform(-1.0, 1.0, len(ids))
        self.t[ids] = 0
        return self.x[:, None].copy(), {}

    def step(self, actions: np.ndarray) -> tuple:
        a = actions[:, 0]
        self.x = self.x + 0.1 * a
        self.t += 1
        reward = -np.abs(self.x) - 0.01 * np.abs(a)
        return (
            self.x[:, None].copy(),
            reward,
            np.zeros(self.n_worlds, dtype=bool),
            {"timeout": self.t >= self.horizon},
        )

    def set_training_progress(self, global_step: int | None = None, iteration: int | None = None) -> None:
        pass


def mean_episode_reward(agent: BatchedPPO, deterministic: bool, seed: int = 123) -> float:
    """Mean per-step reward of one 50-step episode of 64 worlds from seeded starts."""
    env = PointMasses(64, seed=seed)
    (obs, _), total = env.reset(), 0.0
    agent.deterministic = deterministic
    for _ in range(env.horizon):
        obs, reward, _, _ = env.step(agent.draw_action(obs))
        total += reward.mean()
    agent.deterministic = False
    return total / env.horizon


def fill(storage: RolloutStorage, rewards, values, absorbing, timeouts) -> None:
    """Steps of given rewards (T, N, G), values (T, N, G) and dones; other fields zero."""
    T, N = storage.n_steps, storage.n_worlds
    zeros_obs = torch.zeros(N, storage.obs.shape[-1])
    zeros_act = torch.zeros(N, storage.actions.shape[-1])
    for t in range(T):
        storage.add(
            zeros_obs,
            torch.zeros(N, storage.critic_obs.shape[-1]),
            zeros_act,
            torch.zeros(N),
            zeros_act,
            torch.ones_like(zeros_act),
            torch.as_tensor(values[t], dtype=torch.float32),
            torch.as_tensor(rewards[t], dtype=torch.float32),
            torch.as_tensor(absorbing[t]),
            torch.as_tensor(timeouts[t]),
        )


# (a) GAE by hand ------------------------------------------------------------------------------
def test_gae_hand_computed_with_a_bootstrapped_time_out_and_an_absorbing_end():
    gamma, lam = 0.99, 0.95  # γλ = 0.9405
    # one world, T = 4: V(s_t) = [1, 2, 3, 4], V(s_4) = 5 (last_values), r = 1 each step;
    # a time-out at t=1 with V(s'_timeout) = 10: r_1 = 1 + 0.99·10 = 10.9; absorbing at t=3
    values = np.array([1.0, 2.0, 3.0, 4.0]).reshape(4, 1, 1)
    rewards = np.array([1.0, 1.0 + gamma * 10.0, 1.0, 1.0]).reshape(4, 1, 1)
    absorbing = np.array([False, False, False, True]).reshape(4, 1)
    timeouts = np.array([False, True, False, False]).reshape(4, 1)
    # t=3 absorbing: δ = 1 − 4 = −3                        A = −3 (V(s_4) = 5 unused)
    # t=2:           δ = 1 + 0.99·4 − 3 = 1.96             A = 1.96 + 0.9405·(−3) = −0.8615
    # t=1 time-out:  δ = 10.9 − 2 = 8.9 (no V(s_2) = 3)    A = 8.9 (the episode ends)
    # t=0:           δ = 1 + 0.99·2 − 1 = 1.98             A = 1.98 + 0.9405·8.9 = 10.35045
    # value targets A + V = [11.35045, 10.9, 2.1385, 1.0]
    storage = RolloutStorage(4, 1, 1, 1, 1, 1)
    fill(storage, rewards, values, absorbing, timeouts)
    storage.compute_returns(torch.tensor([[5.0]]), gamma, lam)
    expected_adv = torch.tensor([10.35045, 8.9, -0.8615, -3.0]).reshape(4, 1, 1)
    torch.testing.assert_close(storage.advantages, expected_adv)
    torch.testing.assert_close(storage.returns, torch.tensor([11.35045, 10.9, 2.1385, 1.0]).reshape(4, 1, 1))


def test_process_step_bootstraps_time_outs_but_not_absorbing_states():
    info = PointMasses(3).info
    agent = BatchedPPO(info, PPOConfig(**TINY, normalize_observations=False), seed=0)
    last = agent.model.critics[0][-1]
    torch.nn.init.zeros_(last.weight)
    torch.nn.init.constant_(last.bias, 10.0)  # V(s) = 10 everywhere
    agent.init_storage(3, 1)
    agent.act(np.zeros((3, 1)))
    # world 0 times out (bootstraps), world 1 times out into a fall (no bootstrap), world 2 goes on
    agent.process_step(
        np.ones(3), np.array([False, True, False]), np.array([True, True, False]), np.full((3, 1), 7.0)
    )
    torch.testing.assert_close(agent.storage.rewards[0, :, 0], torch.tensor([1.0 + 0.99 * 10.0, 1.0, 1.0]))


# (b), (c) multi-critic advantages --------------------------------------------------------------
def reference_gae(r, v, last_v, done, gamma, lam):
    """Plain-Python GAE of one world and group."""
    adv, a = [0.0] * len(r), 0.0
    for t in reversed(range(len(r))):
        next_v = last_v if t == len(r) - 1 else v[t + 1]
        delta = r[t] + gamma * next_v * (1 - done[t]) - v[t]
        a = delta + gamma * lam * (1 - done[t]) * a
        adv[t] = a
    return adv


def random_storage(n_groups: int, seed: int = 0) -> tuple[RolloutStorage, dict]:
    rng = np.random.default_rng(seed)
    T, N = 6, 3
    data = dict(
        rewards=rng.normal(size=(T, N, n_groups)),
        values=rng.normal(size=(T, N, n_groups)),
        absorbing=rng.random((T, N)) < 0.15,
        timeouts=rng.random((T, N)) < 0.15,
        last=rng.normal(size=(N, n_groups)),
    )
    storage = RolloutStorage(T, N, 2, 2, 1, n_groups)
    fill(storage, data["rewards"], data["values"], data["absorbing"], data["timeouts"])
    storage.compute_returns(torch.as_tensor(data["last"], dtype=torch.float32), 0.99, 0.95)
    return storage, data


def test_two_critics_advantage_is_the_weighted_sum_of_normalized_per_group_gae():
    storage, d = random_storage(2)
    weights = (0.3, 0.7)
    done = (d["absorbing"] | d["timeouts"]).astype(float)
    T, N = done.shape
    combined = np.zeros((T, N))
    for g, w in enumerate(weights):
        adv = np.array(
            [
                reference_gae(
                    d["rewards"][:, i, g], d["values"][:, i, g], d["last"][i, g], done[:, i], 0.99, 0.95
                )
                for i in range(N)
            ]
        ).T  # (T, N)
        np.testing.assert_allclose(storage.advantages[..., g].numpy(), adv, rtol=1e-5, atol=1e-5)
        combined += w * (adv - adv.mean()) / (adv.std(ddof=1) + 1e-8)  # normalized over the T·N batch
    got = storage.policy_advantages(torch.tensor(weights))
    np.testing.assert_allclose(got.numpy(), combined, rtol=1e-4, atol=1e-5)


def test_one_critic_with_weight_one_is_the_usual_normalized_advantage_exactly():
    storage, _ = random_storage(1)
    adv = storage.advantages[..., 0]
    usual = (adv - adv.mean()) / (adv.std() + 1e-8)  # single-critic PPO's batch normalization
    assert torch.equal(storage.policy_advantages(torch.tensor([1.0])), usual)


# (d) learning ------------------------------------------------------------------------------------
def test_ppo_learns_to_bring_point_masses_to_the_origin():
    env = PointMasses(16, seed=0)
    agent = BatchedPPO(env.info, PPOConfig(**TINY), seed=0)
    random_score = mean_episode_reward(agent, deterministic=False)
    logs = OnPolicyRunner(env, agent, n_steps_per_env=50).learn(20)
    trained_score = mean_episode_reward(agent, deterministic=True)
    print(f"point masses: random {random_score:.3f}, trained {trained_score:.3f}")
    assert all(math.isfinite(log["value_loss"]) for log in logs)
    assert logs[-1]["n_episodes"] == 16  # every world times out once per 50-step rollout
    assert random_score < -0.4
    assert trained_score > -0.15


def test_a_fixed_std_stays_while_the_policy_learns_and_survives_save_load(tmp_path):
    env = PointMasses(8, seed=0)
    agent = BatchedPPO(env.info, PPOConfig(**{**TINY, "learn_std": False, "init_std": 0.3}), seed=0)
    before = [p.detach().clone() for p in agent.model.actor.parameters()]
    logs = OnPolicyRunner(env, agent, n_steps_per_env=20).learn(3)
    assert all(log["action_std"] == pytest.approx(0.3) for log in logs)
    assert any(not torch.equal(a, b) for a, b in zip(before, agent.model.actor.parameters()))
    learned = BatchedPPO(env.info, PPOConfig(**TINY), seed=0)
    OnPolicyRunner(PointMasses(8, seed=0), learned, n_steps_per_env=20).learn(3)
    assert float(learned.model.log_std.detach().exp().mean()) != pytest.approx(1.0)  # the default learns it
    loaded = BatchedPPO.load(agent.save(tmp_path / "fixed.pt"))
    assert not loaded.model.log_std.requires_grad and loaded.config.learn_std is False


# (e) saving ------------------------------------------------------------------------------------
def trained(seed: int = 0, n_iterations: int = 2) -> tuple[BatchedPPO, PointMasses]:
    env = PointMasses(8, seed=seed)
    agent = BatchedPPO(env.info, PPOConfig(**TINY), seed=seed)
    OnPolicyRunner(env, agent, n_steps_per_env=20).learn(n_iterations)
    return agent, env


def test_same_seed_gives_identical_runs():
    a, _ = trained(seed=3)
    b, _ = trained(seed=3)
    for (name, x), y in zip(a.model.state_dict().items(), b.model.state_dict().values()):
        assert torch.equal(x, y), name
    assert a.lr == b.lr


def test_save_load_acts_the_same_and_training_continues(tmp_path):
    agent, _ = trained()
    path = agent.save(tmp_path / "ppo.pt")
    payload = torch.load(path, weights_only=True)
    assert payload["agent_class"] == "BatchedPPO"
    loaded = BatchedPPO.load(path)
    obs = np.linspace(-1, 1, 10)[:, None]
    for deterministic in (True, False):  # the mean, then samples of the restored generator
        agent.deterministic = loaded.deterministic = deterministic
        np.testing.assert_array_equal(agent.draw_action(obs), loaded.draw_action(obs))
    agent.deterministic = loaded.deterministic = False
    for name, x in agent.model.state_dict().items():  # normalizer statistics included
        assert torch.equal(x, loaded.model.state_dict()[name]), name
    # both go on from the same state on identical envs: identical updates (optimizer state included)
    log_a = OnPolicyRunner(PointMasses(8, seed=9), agent, 20).learn(1)[0]
    log_b = OnPolicyRunner(PointMasses(8, seed=9), loaded, 20).learn(1)[0]
    assert log_a["value_loss"] == log_b["value_loss"] and math.isfinite(log_b["value_loss"])
    for name, x in agent.model.state_dict().items():
        assert torch.equal(x, loaded.model.state_dict()[name]), name
    assert loaded.n_updates == agent.n_updates == 3


# (f) configuration errors -------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        (dict(lr=-1e-3), "lr"),
        (dict(n_minibatches=0), "n_minibatches"),
        (dict(schedule="cosine"), "schedule"),
        (dict(gamma=1.5), "gamma"),
        (dict(reward_group_weights=()), "reward_group_weights"),
    ],
)
def test_bad_config_names_the_field(kwargs, field):
    with pytest.raises(ValueError, match=f"PPOConfig.{field}"):
        PPOConfig(**kwargs)


def test_weights_of_another_number_of_groups_than_the_runner_reads():
    env = PointMasses(2)
    agent = BatchedPPO(env.info, PPOConfig(**TINY, reward_group_weights=(1.0,)))
    with pytest.raises(ValueError, match="reward_group_weights"):
        OnPolicyRunner(env, agent, 4, reward_groups=("task", "imitation"))


# (g) the Go2 ---------------------------------------------------------------------------------------
def test_runner_on_go2_trot_with_two_critics_and_the_critic_group():
    from mushroom_loco.environments.core.batched import BatchedLocoEnv
    from mushroom_loco.environments.core.single import LocoEnv

    env = BatchedLocoEnv("UnitreeGo2.trot", 4, seed=0)
    critic_dim = env.core.observations["critic"].dim
    assert critic_dim != env.info.observation_space.shape[0]  # an asymmetric critic
    config = PPOConfig(actor_hidden=(16,), critic_hidden=(16,), reward_group_weights=(0.5, 0.5))
    agent = BatchedPPO(env.info, config, critic_obs_dim=critic_dim, seed=0)
    logs = OnPolicyRunner(env, agent, 8, reward_groups=("task", "imitation")).learn(2)
    env.close()
    assert [log["iteration"] for log in logs] == [1, 2]
    for log in logs:
        for key in ("mean_reward_task", "mean_reward_imitation", "policy_loss", "value_loss", "kl", "lr"):
            assert math.isfinite(log[key]), key
    # and the agent evaluates on one env through mushroom-rl's Core
    single = LocoEnv.make("UnitreeGo2.trot", seed=0)
    agent.deterministic = True
    dataset = Core(agent, single).evaluate(n_steps=5)
    assert len(dataset) == 5
    # and on the batched env through VectorCore (one batched policy call per step)
    from mushroom_loco.algorithms.vector_core import VectorCore

    env = BatchedLocoEnv("UnitreeGo2.trot", 2, seed=0, n_threads=1)
    episodes = VectorCore(agent, env).evaluate(n_episodes=2)
    assert sum(step[-1] for step in episodes) == 2


def test_action_prior_schedules_match_the_paper_at_the_same_fraction_of_training():
    from mushroom_loco.algorithms.action_prior import ActionPriorSchedule

    exp = ActionPriorSchedule("exponential", total_iterations=200)
    assert exp.weight(0) == 1.0
    assert exp.weight(200) == pytest.approx(0.99**240)  # the paper's end: 1000 iterations x 24 steps / 100
    assert exp.weight(100) == pytest.approx(0.99**120)  # half-way here = half-way there
    cosine = ActionPriorSchedule("cosine", total_iterations=100, constant=0.2, decay=0.6)
    assert [cosine.weight(i) for i in (0, 19, 20, 50, 80, 99)] == pytest.approx([1, 1, 1, 0.5, 0, 0])
    discrete = ActionPriorSchedule("discrete", total_iterations=10)
    assert [discrete.weight(i) for i in (0, 4, 5, 9, 10)] == [1.0, 1.0, 0.5, 0.5, 0.0]
    with pytest.raises(ValueError, match="kind"):
        ActionPriorSchedule("linear")


def test_runner_hands_the_prior_weight_to_the_env_and_evaluation_runs_without_it():
    from mushroom_loco.algorithms.action_prior import ActionPriorSchedule
    from mushroom_loco.environments.core.batched import BatchedLocoEnv
    from mushroom_loco.environments.core.single import LocoEnv

    env = BatchedLocoEnv("UnitreeGo2.trot", 2, seed=0, randomization=None, pushes=False)
    agent = BatchedPPO(
        env.info,
        PPOConfig(actor_hidden=(8,), critic_hidden=(8,), reward_group_weights=(0.5, 0.5)),
        critic_obs_dim=env.core.observations["critic"].dim,
        seed=0,
    )
    schedule = ActionPriorSchedule("discrete", total_iterations=2)
    runner = OnPolicyRunner(env, agent, 4, reward_groups=("task", "imitation"), prior_schedule=schedule)
    logs = runner.learn(2)
    assert [log["action_prior_weight"] for log in logs] == [1.0, 0.5]
    assert env.core.progress.action_prior_weight == 0.5
    single = LocoEnv.make("UnitreeGo2.trot", seed=0)  # a fresh env (evaluation, deployment): no prior
    assert single.core.progress.action_prior_weight == 0.0

"""GAIL / GAILfO / VAIL / VAILfO: the discriminator maths pinned on hand-set numbers, feature
selection, the VDB's dual update, separability, save → load behaviour, bad input."""

import numpy as np
import pytest
import torch
from mushroom_rl.core import Core
from point_mass import PointMass

from mushroom_loco.algorithms import (
    GAIL,
    VAIL,
    AdversarialComponent,
    CheckpointError,
    DemonstrationError,
    Demonstrations,
    DiscriminatorConfig,
    GAILfO,
    PolicyOptimizerConfig,
    TransitionFeatures,
    VAILfO,
    VariationalDiscriminator,
)
from mushroom_loco.algorithms.adversarial import LOSSES, REWARDS, ExpertSamples, bernoulli_entropy

SMALL_POLICY = dict(actor_hidden=(16,), critic_hidden=(16,), critic_epochs=1, ppo_epochs=1)
SMALL_DISC = dict(hidden=(16,), batch_size=64, z_size=4, fit_every=1)


imitation_reward = REWARDS.get("log_one_minus")


def test_reward_formula_on_hand_set_logits():
    logits = torch.tensor([-3.0, 0.0, 2.0])
    d = 1.0 / (1.0 + np.exp(-logits.numpy()))
    np.testing.assert_allclose(imitation_reward(logits).numpy(), -np.log(1.0 - d + 1e-8), rtol=1e-6)
    assert imitation_reward(torch.tensor([0.0])).item() == pytest.approx(np.log(2.0), rel=1e-6)
    # reward grows with expert-likeness
    assert np.all(np.diff(imitation_reward(logits).numpy()) > 0)


def test_loss_is_bce_minus_entropy_bonus_with_expert_label_one():
    model = AdversarialComponent(3, DiscriminatorConfig(hidden=(8,), entropy_coef=0.1))
    labels = model.labels(2, 2, np.random.default_rng(0))
    np.testing.assert_array_equal(labels.numpy(), [1.0, 1.0, 0.0, 0.0])
    logits = torch.tensor([2.0, -1.0, 0.5, -2.0])
    p = torch.sigmoid(logits)
    bce = -(labels * torch.log(p) + (1 - labels) * torch.log(1 - p)).mean()
    entropy = -(p * torch.log(p) + (1 - p) * torch.log(1 - p)).mean()
    loss = LOSSES.get("bce")(logits, labels) - 0.1 * bernoulli_entropy(logits).mean()
    assert loss.item() == pytest.approx((bce - 0.1 * entropy).item(), rel=1e-6)
    assert bernoulli_entropy(torch.tensor([0.0])).item() == pytest.approx(np.log(2.0), rel=1e-6)


def test_noisy_labels_stay_in_their_bands():
    model = AdversarialComponent(3, DiscriminatorConfig(hidden=(8,), label_noise=0.2))
    labels = model.labels(500, 500, np.random.default_rng(0)).numpy()
    assert labels[:500].min() >= 0.8 and labels[:500].max() <= 1.0 and labels[:500].std() > 0.03
    assert labels[500:].min() >= 0.0 and labels[500:].max() <= 0.2


def test_state_only_uses_next_states_and_state_action_uses_actions():
    s = np.arange(12, dtype=float).reshape(3, 4)
    a = -np.ones((3, 2))
    s2 = s + 100.0
    fo = TransitionFeatures(4, 2, state_only=True)(s, a, s2)
    sa = TransitionFeatures(4, 2, state_only=False)(s, a, s2)
    np.testing.assert_array_equal(fo, np.concatenate([s, s2], axis=1))
    np.testing.assert_array_equal(sa, np.concatenate([s, a], axis=1))


def test_mask_removes_masked_features_from_discriminator_input():
    mask = np.array([True, False, True, False])
    features = TransitionFeatures(4, 2, state_only=True, mask=mask)
    s = np.random.default_rng(0).normal(size=(5, 4))
    out = features(s, None, s + 1.0)
    assert out.shape == (5, 4) and features.size == 4
    np.testing.assert_allclose(out, np.concatenate([s[:, mask], s[:, mask] + 1.0], axis=1), rtol=1e-6)
    changed = s.copy()
    changed[:, ~mask] += 50.0  # masked features must not reach the discriminator
    np.testing.assert_array_equal(features(changed, None, changed + 1.0), out)
    with pytest.raises(ValueError, match="mask"):
        TransitionFeatures(4, 2, state_only=True, mask=np.zeros(4, dtype=bool))


def test_vdb_beta_dual_update_and_standard_normal_kl():
    vdb = VariationalDiscriminator(6, hidden=(8,), z_size=4, info_constraint=0.5, beta_0=0.1, beta_lr=0.01)
    vdb.dual_update(kl_mean=2.5)  # KL above I_c: β rises by lr·(KL − I_c)
    assert vdb.beta == pytest.approx(0.1 + 0.01 * 2.0)
    vdb.dual_update(kl_mean=0.0)  # below: β falls
    assert vdb.beta == pytest.approx(0.12 - 0.01 * 0.5)
    for _ in range(100):
        vdb.dual_update(kl_mean=0.0)
    assert vdb.beta == 0.0  # clipped at zero
    # an encoder that outputs μ = 0, log σ² = 0 is N(0, I): KL = 0
    torch.nn.init.zeros_(vdb.encoder[-1].weight)
    torch.nn.init.zeros_(vdb.encoder[-1].bias)
    _, kl = vdb(torch.randn(32, 6))
    assert kl.abs().max().item() < 1e-6


def test_vdb_kl_matches_closed_form():
    vdb = VariationalDiscriminator(3, hidden=(8,), z_size=2)
    x = torch.randn(5, 3)
    mu, log_var = vdb.encode(x)
    _, kl = vdb(x, sample=False)
    q = torch.distributions.Normal(mu, torch.exp(0.5 * log_var))
    p = torch.distributions.Normal(torch.zeros_like(mu), torch.ones_like(mu))
    expected = torch.distributions.kl_divergence(q, p).sum(-1)
    np.testing.assert_allclose(kl.detach().numpy(), expected.detach().numpy(), rtol=1e-5)


@pytest.mark.parametrize("variational", [False, True])
def test_discriminator_separates_two_gaussians(variational):
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    config = DiscriminatorConfig(
        hidden=(32, 32), lr=3e-3, batch_size=256, z_size=8, info_constraint=2.0, max_steps=0
    )
    expert = rng.normal(1.5, 1.0, size=(2000, 4)).astype(np.float32)
    model = AdversarialComponent(4, config, ExpertSamples(expert), variational=variational)
    for _ in range(30):
        stats = model.train(rng.normal(-1.5, 1.0, size=(1000, 4)).astype(np.float32), rng)
    assert stats["disc_acc_expert"] > 0.95 and stats["disc_acc_policy"] > 0.95
    policy_test = rng.normal(-1.5, 1.0, size=(500, 4)).astype(np.float32)
    assert model.reward(expert[:500]).mean() > model.reward(policy_test).mean() + 1.0


def expert_demos(env, n_episodes=3, noise=0.1, seed=0):
    rng = np.random.default_rng(seed)
    samples = []
    for _ in range(n_episodes):
        s = env.reset()
        for step in range(env.info.horizon):
            a = np.clip(PointMass.expert_action(s) + noise * rng.normal(size=2), -1, 1)
            s2, r, ab, _ = env.step(a)
            samples.append((s, a, r, s2, ab, step == env.info.horizon - 1))
            s = s2
    return Demonstrations.from_mushroom_dataset(samples)


ALGORITHMS = [GAIL, GAILfO, VAIL, VAILfO]


@pytest.mark.parametrize("algo", ALGORITHMS)
@pytest.mark.parametrize("optimizer", ["trpo", "ppo"])
def test_save_load_same_actions_and_discriminator_then_keep_training(algo, optimizer, tmp_path):
    torch.manual_seed(0)
    env = PointMass(seed=0)
    demos = expert_demos(env)
    agent = algo(
        env.info,
        demos,
        PolicyOptimizerConfig(kind=optimizer, **SMALL_POLICY),
        DiscriminatorConfig(**SMALL_DISC),
        seed=0,
    )
    Core(agent, env).learn(n_steps=400, n_steps_per_fit=200, quiet=True)
    assert len(agent.fit_log) == 2 and "disc_acc_expert" in agent.fit_log[0] and "beta" in agent.fit_log[0]
    path = agent.save(tmp_path / "agent.msh")
    torch.load(path, weights_only=True)  # loads without unpickling code
    loaded = type(agent).load(path, demonstrations=demos)
    states = np.random.default_rng(1).uniform(-1, 1, size=(20, 4))
    agent.deterministic = loaded.deterministic = True
    np.testing.assert_array_equal(
        np.stack([agent.draw_action(s) for s in states]), np.stack([loaded.draw_action(s) for s in states])
    )
    agent.deterministic = loaded.deterministic = False
    torch.manual_seed(5)
    a1 = agent.draw_action(states[0])
    torch.manual_seed(5)
    np.testing.assert_array_equal(a1, loaded.draw_action(states[0]))
    acts = demos.actions[:20]
    np.testing.assert_array_equal(
        agent.discriminator_output(states, acts, states + 0.1),
        loaded.discriminator_output(states, acts, states + 0.1),
    )
    assert (
        loaded.n_fits == agent.n_fits
        and loaded.reward_model.discriminator.beta == agent.reward_model.discriminator.beta
    )
    Core(loaded, env).learn(n_steps=200, n_steps_per_fit=200, quiet=True)  # training continues
    assert loaded.n_fits == agent.n_fits + 1


def test_state_action_variants_need_expert_actions(tmp_path):
    env = PointMass(seed=0)
    demos = expert_demos(env, n_episodes=1)
    no_actions = Demonstrations(demos.states, demos.next_states)
    with pytest.raises(DemonstrationError, match="fO variant"):
        GAIL(env.info, no_actions)
    GAILfO(env.info, no_actions)  # fine without actions
    with pytest.raises(DemonstrationError, match="features"):
        GAILfO(env.info, Demonstrations(demos.states[:, :3], demos.next_states[:, :3]))
    with pytest.raises(DemonstrationError, match="NaN"):
        Demonstrations(np.full((3, 4), np.nan), np.zeros((3, 4)))


def test_bad_options_and_bad_checkpoints_raise(tmp_path):
    with pytest.raises(ValueError, match="policy optimizer"):
        PolicyOptimizerConfig(kind="sac")
    with pytest.raises(ValueError, match="label_noise"):
        DiscriminatorConfig(label_noise=0.7)
    (tmp_path / "junk.msh").write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError):
        GAIL.load(tmp_path / "junk.msh")
    env = PointMass(seed=0)
    GAILfO(
        env.info,
        expert_demos(env, 1),
        PolicyOptimizerConfig(**SMALL_POLICY),
        DiscriminatorConfig(**SMALL_DISC),
    ).save(tmp_path / "fo.msh")
    with pytest.raises(CheckpointError, match="GAILfO"):
        VAIL.load(tmp_path / "fo.msh")
    with pytest.raises(FileNotFoundError):
        GAIL.load(tmp_path / "missing.msh")
    loaded = GAILfO.load(tmp_path / "fo.msh")  # without demonstrations: acts, cannot fit
    with pytest.raises(DemonstrationError, match="no demonstrations"):
        Core(loaded, env).learn(n_steps=10, n_steps_per_fit=10, quiet=True)


@pytest.mark.parametrize("fraction", [1.0, 0.25])
def test_env_reward_fraction_mixes_rewards(fraction):
    env = PointMass(seed=0)
    agent = GAILfO(
        env.info,
        expert_demos(env, 1),
        PolicyOptimizerConfig(kind="ppo", **SMALL_POLICY),
        DiscriminatorConfig(env_reward_fraction=fraction, **SMALL_DISC),
        seed=0,
    )
    relabeled = []
    fit_policy = agent.optimizer.fit
    agent.optimizer.fit = lambda dataset: (
        relabeled.append(np.array([s[2] for s in dataset])) or fit_policy(dataset)
    )
    env_rewards = []
    core = Core(
        agent, env, callbacks_fit=[lambda dataset: env_rewards.append(np.array([s[2] for s in dataset]))]
    )
    core.learn(n_steps=100, n_steps_per_fit=100, quiet=True)
    imitation = (relabeled[0] - fraction * env_rewards[0]) / (1.0 - fraction) if fraction < 1 else None
    if imitation is None:
        np.testing.assert_allclose(relabeled[0], env_rewards[0])
    else:
        assert np.all(imitation >= 0.0)  # −log(1 − D) is never negative
        assert imitation.mean() == pytest.approx(agent.fit_log[0]["imitation_reward"], rel=1e-5)
    assert agent.fit_log[0]["env_reward"] == pytest.approx(env_rewards[0].mean())


def test_fast_sampling_draws_the_numbers_mushroom_draws():
    env = PointMass(seed=0)
    agent = GAILfO(
        env.info,
        expert_demos(env, 1),
        PolicyOptimizerConfig(kind="ppo", std_0=0.3, **SMALL_POLICY),
        DiscriminatorConfig(**SMALL_DISC),
    )
    states = np.random.default_rng(0).uniform(-1, 1, size=(5, 4))
    for batch in (states, states[0]):
        torch.manual_seed(7)
        reference = agent.optimizer.policy.draw_action(batch)
        torch.manual_seed(7)
        np.testing.assert_array_equal(agent.draw_action(batch), reference)

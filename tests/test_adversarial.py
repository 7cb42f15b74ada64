"""The adversarial component's parts on hand-set numbers: losses, rewards, the gradient penalty
against finite differences on normalized inputs, ADD's zero positive, normalizer statistics, the
replay buffer, the presets, save → load."""

import pickle

import numpy as np
import pytest
import torch

from mushroom_loco.algorithms.adversarial import (
    LOSSES,
    PRESETS,
    REWARDS,
    AdversarialComponent,
    DiscriminatorConfig,
    ExpertSamples,
    FrameWindow,
    ReplayBuffer,
    ZeroSamples,
    gradient_penalty,
    preset,
)
from mushroom_loco.algorithms.normalization import MeanAbsNormalizer

LOGITS = torch.tensor([-3.0, -0.5, 0.0, 1.0, 4.0])


def test_bce_and_least_squares_losses_on_hand_set_outputs():
    logits = torch.tensor([2.0, -1.0, 0.5, -2.0])
    labels = torch.tensor([1.0, 1.0, 0.0, 0.0])
    p = 1.0 / (1.0 + np.exp(-logits.numpy()))
    bce = -np.mean([np.log(p[0]), np.log(p[1]), np.log(1 - p[2]), np.log(1 - p[3])])
    assert LOSSES.get("bce")(logits, labels).item() == pytest.approx(bce, rel=1e-6)
    # least squares: expert → +1, agent → −1; 0.5·(mean_e + mean_p) with equal halves
    expected = 0.5 * (((2 - 1) ** 2 + (-1 - 1) ** 2) / 2 + ((0.5 + 1) ** 2 + (-2 + 1) ** 2) / 2)
    assert LOSSES.get("least_squares")(logits, labels).item() == pytest.approx(expected, rel=1e-6)


def test_reward_forms_on_hand_set_logits():
    d = 1.0 / (1.0 + np.exp(-LOGITS.numpy().astype(float)))
    np.testing.assert_allclose(REWARDS.get("log_one_minus")(LOGITS), -np.log(1 - d + 1e-8), rtol=1e-5)
    np.testing.assert_allclose(
        REWARDS.get("clipped_log")(LOGITS), -np.log(np.maximum(1 - d, 1e-4)), rtol=1e-5
    )
    # the clip binds: D → 1 gives −log(1e-4), not infinity
    assert REWARDS.get("clipped_log")(torch.tensor([30.0])).item() == pytest.approx(-np.log(1e-4), rel=1e-5)
    ls = REWARDS.get("least_squares")(LOGITS).numpy()
    np.testing.assert_allclose(ls, np.maximum(0, 1 - 0.25 * (LOGITS.numpy() - 1) ** 2), rtol=1e-6)
    assert ls[3] == pytest.approx(1.0) and ls[0] == 0.0  # peak at d = 1, zero at d ≤ −1


def test_reward_scale_multiplies_the_style_reward():
    one = AdversarialComponent(3, DiscriminatorConfig(hidden=(8,), reward="clipped_log"))
    two = AdversarialComponent(3, DiscriminatorConfig(hidden=(8,), reward="clipped_log", reward_scale=2.0))
    two.discriminator.load_state_dict(one.discriminator.state_dict())
    x = np.random.default_rng(0).normal(size=(6, 3))
    np.testing.assert_allclose(two.reward(x), 2.0 * one.reward(x), rtol=1e-6)


def test_gradient_penalty_matches_finite_differences_on_normalized_inputs():
    torch.manual_seed(0)
    model = AdversarialComponent(3, DiscriminatorConfig(hidden=(5,), activation="tanh"))
    model.normalizer.update(torch.tensor([[10.0, -5.0, 0.0], [30.0, 5.0, 2.0], [20.0, 0.0, 1.0]]))
    x = torch.tensor([[12.0, 1.0, 0.5], [25.0, -2.0, 1.5]])
    z = model.normalizer(x).detach().double().requires_grad_(True)
    net = model.discriminator.net.double()
    logits = net(z).squeeze(-1)
    penalty = gradient_penalty(logits, z, slice(None)).item()
    # finite differences of D in the normalized coordinates
    h, fd = 1e-6, []
    with torch.no_grad():
        for row in z.detach():
            grad = [
                (net(row + h * e).item() - net(row - h * e).item()) / (2 * h)
                for e in torch.eye(3, dtype=torch.float64)
            ]
            fd.append(np.sum(np.square(grad)))
    assert penalty == pytest.approx(np.mean(fd), rel=1e-6)
    # in raw coordinates the penalty would differ by the normalizer's scale (AMP_for_hardware #27)
    raw = x.double().requires_grad_(True)
    raw_penalty = gradient_penalty(net(model.normalizer(raw)).squeeze(-1), raw, slice(None)).item()
    assert abs(raw_penalty - penalty) > 0.1 * penalty


def test_gradient_penalty_enters_the_loss_on_the_chosen_rows():
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    base = dict(hidden=(8,), entropy_coef=0.0, grad_penalty=10.0)
    batch = torch.randn(8, 3)
    values = {}
    for target in ("expert", "agent", "both"):
        torch.manual_seed(1)  # the same network for each target
        model = AdversarialComponent(3, DiscriminatorConfig(**base, grad_penalty_on=target))
        values[target] = float(model.loss(batch, 4, rng)[1]["grad_penalty"])
    assert values["both"] == pytest.approx(0.5 * (values["expert"] + values["agent"]), rel=1e-5)
    assert values["expert"] != pytest.approx(values["agent"])


def test_logit_regularization_and_weight_decay_add_their_terms():
    rng = np.random.default_rng(0)
    batch = torch.randn(8, 3)
    plain = AdversarialComponent(3, DiscriminatorConfig(hidden=(8,), entropy_coef=0.0))
    reg = AdversarialComponent(
        3, DiscriminatorConfig(hidden=(8,), entropy_coef=0.0, logit_reg=0.01, weight_decay=1e-4)
    )
    reg.discriminator.load_state_dict(plain.discriminator.state_dict())
    w_out = plain.discriminator.net[-1].weight
    all_w = sum(
        float((m.weight.detach() ** 2).sum())
        for m in plain.discriminator.net
        if isinstance(m, torch.nn.Linear)
    )
    diff = float(reg.loss(batch, 4, rng)[0].detach()) - float(plain.loss(batch, 4, rng)[0].detach())
    assert diff == pytest.approx(0.01 * float((w_out.detach() ** 2).sum()) + 1e-4 * all_w, rel=1e-4)


def test_add_positive_is_exactly_zero_after_normalization():
    model = AdversarialComponent(4, preset("ADD", hidden=(8,)), ZeroSamples(4))
    rng = np.random.default_rng(0)
    model.train(rng.normal(0.0, 3.0, size=(256, 4)), rng)
    assert isinstance(model.normalizer, MeanAbsNormalizer)
    assert torch.equal(model.normalizer(ZeroSamples(4).sample(5, rng)), torch.zeros(5, 4))
    assert float(model.normalizer.mean_abs.min()) > 1.0  # it learned the agent's scale (E|N(0, 3²)| ≈ 2.4)


def test_mean_abs_normalizer_statistics():
    norm = MeanAbsNormalizer(2)
    a, b = torch.tensor([[1.0, -4.0], [-3.0, 0.0]]), torch.tensor([[2.0, 2.0]])
    norm.update(a)
    norm.update(b)
    np.testing.assert_allclose(norm.mean_abs.numpy(), [(1 + 3 + 2) / 3, (4 + 0 + 2) / 3])
    np.testing.assert_allclose(norm(torch.tensor([[2.0, -1.0]])).numpy(), [[1.0, -0.5]], rtol=1e-6)


def test_running_standardizer_counts_each_expert_row_once_by_default():
    rng = np.random.default_rng(0)
    expert = rng.normal(5.0, 1.0, size=(300, 2)).astype(np.float32)
    agent_batches = [rng.normal(0.0, 1.0, size=(100, 2)).astype(np.float32) for _ in range(4)]
    once = AdversarialComponent(2, DiscriminatorConfig(hidden=(4,), batch_size=64), ExpertSamples(expert))
    legacy = AdversarialComponent(
        2, DiscriminatorConfig(hidden=(4,), batch_size=64, statistics="every_fit"), ExpertSamples(expert)
    )
    for batch in agent_batches:
        once.train(batch, rng)
        legacy.train(batch, rng)
    everything = np.concatenate([expert, *agent_batches])
    assert float(once.normalizer.count) == len(everything)
    np.testing.assert_allclose(once.normalizer.mean.numpy(), everything.mean(0), rtol=1e-5)
    np.testing.assert_allclose(once.normalizer.var.numpy(), everything.var(0), rtol=1e-4)
    assert float(legacy.normalizer.count) == 4 * 300 + 400  # the expert counted at every fit


def test_max_steps_caps_the_discriminator_steps_per_update():
    rng = np.random.default_rng(0)
    expert = ExpertSamples(rng.normal(size=(500, 3)))
    capped = AdversarialComponent(3, DiscriminatorConfig(hidden=(4,), batch_size=64, max_steps=3), expert)
    free = AdversarialComponent(
        3, DiscriminatorConfig(hidden=(4,), batch_size=64, max_steps=0, n_epochs=2), expert
    )
    assert capped.train(rng.normal(size=(1000, 3)), rng)["disc_steps"] == 3
    assert free.train(rng.normal(size=(1000, 3)), rng)["disc_steps"] == 2 * 32


def test_replay_buffer_keeps_the_newest_and_samples_uniformly():
    buffer = ReplayBuffer(capacity=5, size=1)
    buffer.add(torch.arange(3.0)[:, None])
    buffer.add(torch.arange(3.0, 8.0)[:, None])
    assert len(buffer) == 5 and sorted(buffer.data[:, 0].tolist()) == [3, 4, 5, 6, 7]
    counts = np.bincount(buffer.sample(50_000, np.random.default_rng(0))[:, 0].int().numpy(), minlength=8)
    assert counts[:3].sum() == 0
    np.testing.assert_allclose(counts[3:] / 50_000, 0.2, atol=0.01)
    restored = ReplayBuffer(capacity=5, size=1)
    restored.load_state_dict(pickle.loads(pickle.dumps(buffer.state_dict())))
    assert torch.equal(
        restored.sample(7, np.random.default_rng(1)), buffer.sample(7, np.random.default_rng(1))
    )
    with pytest.raises(ValueError, match="does not fit"):
        ReplayBuffer(capacity=2, size=1).load_state_dict(buffer.state_dict())


def test_replay_feeds_the_discriminator_older_agent_samples():
    rng = np.random.default_rng(0)
    model = AdversarialComponent(
        2,
        DiscriminatorConfig(hidden=(4,), batch_size=32, replay_size=1000, max_steps=2),
        ExpertSamples(np.ones((10, 2))),
    )
    for k in range(3):
        model.train(np.full((100, 2), float(k)), rng)
    assert len(model.replay) == 300 and set(np.unique(model.replay.data[:300].numpy())) == {0.0, 1.0, 2.0}


def test_save_load_gives_the_same_outputs():
    rng = np.random.default_rng(0)
    config = preset("AMP", hidden=(8,), batch_size=32, replay_size=100)
    model = AdversarialComponent(3, config, ExpertSamples(rng.normal(size=(50, 3))))
    model.train(rng.normal(size=(40, 3)), rng)
    state = pickle.loads(pickle.dumps(model.state_dict()))
    copy = AdversarialComponent(3, config, ExpertSamples(rng.normal(size=(50, 3))))
    copy.load_state_dict(state)
    x = rng.normal(size=(10, 3))
    np.testing.assert_array_equal(copy.reward(x), model.reward(x))
    np.testing.assert_array_equal(copy.logits(x), model.logits(x))
    assert torch.equal(copy.replay.data, model.replay.data)


def test_presets_are_value_sets_of_one_config():
    assert set(PRESETS.names()) >= {"GAIL", "GAILfO", "VAIL", "VAILfO", "AMP", "AMP_BCE", "ADD"}
    amp, bce, add = preset("AMP"), preset("AMP_BCE"), preset("ADD")
    assert (amp.loss, amp.grad_penalty, amp.grad_penalty_on, amp.reward, amp.reward_scale) == (
        "least_squares",
        10.0,
        "expert",
        "least_squares",
        2.0,
    )
    assert amp.env_reward_fraction == pytest.approx(0.3)
    assert (bce.loss, bce.reward, bce.logit_reg, bce.weight_decay, bce.grad_penalty_on) == (
        "bce",
        "clipped_log",
        0.01,
        1e-4,
        "both",
    )
    assert (add.normalizer, add.grad_penalty) == ("mean_abs", 2.0)
    assert all(p.max_steps >= 1 for p in (amp, bce, add))  # capped steps per update
    assert preset("GAIL").fit_every == 3 and preset("GAIL").max_steps == 0  # the thesis's update ratio
    assert preset("AMP", lr=1e-3).lr == 1e-3
    with pytest.raises(TypeError, match="unknown discriminator options"):
        preset("AMP", learning_rate=1e-3)
    with pytest.raises(ValueError, match="adversarial preset"):
        preset("WGAN")


@pytest.mark.parametrize(
    "bad",
    [
        dict(loss="hinge"),
        dict(reward="linear"),
        dict(normalizer="batch"),
        dict(grad_penalty_on="all"),
        dict(grad_penalty=-1.0),
        dict(statistics="never"),
        dict(max_steps=-1),
    ],
)
def test_bad_options_are_refused_naming_the_expectation(bad):
    with pytest.raises(ValueError, match="expected"):
        DiscriminatorConfig(**bad)


def test_positives_must_match_the_feature_size():
    with pytest.raises(ValueError, match="features"):
        AdversarialComponent(3, DiscriminatorConfig(hidden=(4,)), ExpertSamples(np.zeros((5, 4))))
    with pytest.raises(ValueError, match="finite"):
        ExpertSamples(np.full((3, 2), np.nan))


def test_frame_window_keeps_the_last_k_frames_per_world_and_restarts_at_reset():
    window = FrameWindow(n_worlds=2, size=1, n_frames=3)
    window.reset(np.arange(2), np.array([[0.0], [10.0]]))
    window.push(np.array([[1.0], [11.0]]))
    out = window.push(np.array([[2.0], [12.0]]))
    np.testing.assert_array_equal(out, [[0, 1, 2], [10, 11, 12]])
    window.reset(np.array([1]), np.array([[20.0]]))
    np.testing.assert_array_equal(window.push(np.array([[3.0], [21.0]])), [[1, 2, 3], [20, 20, 21]])

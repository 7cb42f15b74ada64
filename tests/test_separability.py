"""The separability diagnostics: AUC per feature, the linear probe, a discriminator's scores."""

import numpy as np
import pytest

from mushroom_loco.algorithms.adversarial import AdversarialComponent, ExpertSamples, preset
from mushroom_loco.evaluation.separability import (
    discriminator_scores,
    feature_auc,
    linear_probe,
    most_separating,
)


def test_auc_is_one_for_a_separating_feature_and_half_for_a_shared_one():
    rng = np.random.default_rng(0)
    positive = np.column_stack([rng.normal(0, 1, 500), rng.uniform(2, 3, 500), rng.normal(0, 1, 500)])
    negative = np.column_stack([rng.normal(0, 1, 400), rng.uniform(0, 1, 400), rng.uniform(-5, -4, 400)])
    areas = feature_auc(positive, negative)
    assert areas[1] == 1.0  # every positive above every negative
    assert abs(areas[0] - 0.5) < 0.06
    assert areas[2] == 1.0
    assert feature_auc(negative, positive)[1] == 0.0
    ties = feature_auc(np.zeros((3, 1)), np.zeros((5, 1)))
    assert ties[0] == 0.5  # ties count half
    top = most_separating(positive, negative, ["a", "b", "c"], top=2)
    assert {row["feature"] for row in top} == {"b", "c"}
    assert top[0]["positive_mean"] > top[0]["negative_mean"]


def test_linear_probe_separates_a_shifted_cloud_and_not_a_shared_one():
    rng = np.random.default_rng(1)
    direction = np.linspace(-1, 1, 8)
    same_a, same_b = rng.normal(size=(600, 8)), rng.normal(size=(600, 8))
    assert abs(linear_probe(same_a, same_b) - 0.5) < 0.08
    # a shift of 4 σ along an oblique direction (Bayes accuracy Φ(2) = 0.977), under 1 σ per feature
    shifted = rng.normal(size=(600, 8)) + 4.0 * direction / np.linalg.norm(direction)
    assert linear_probe(shifted, same_b) > 0.93
    assert linear_probe(shifted, same_b, seed=3) == linear_probe(shifted, same_b, seed=3)


def test_bad_inputs_name_what_was_expected():
    with pytest.raises(ValueError, match="same d"):
        feature_auc(np.zeros((5, 2)), np.zeros((5, 3)))
    with pytest.raises(ValueError, match="at least 2"):
        linear_probe(np.zeros((1, 2)), np.zeros((5, 2)))
    bad = np.zeros((4, 2))
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        feature_auc(bad, np.zeros((4, 2)))
    with pytest.raises(ValueError, match="3 feature names for 2"):
        most_separating(np.ones((4, 2)), np.zeros((4, 2)), ["a", "b", "c"])


def test_discriminator_scores_pay_the_trained_positives_more():
    rng = np.random.default_rng(2)
    expert = rng.normal(1.0, 0.3, size=(2000, 4)).astype(np.float32)
    agent = rng.normal(-1.0, 0.3, size=(2000, 4)).astype(np.float32)
    component = AdversarialComponent(4, preset("GAILfO", lr=1e-3, n_epochs=5), ExpertSamples(expert))
    for _ in range(5):
        component.train(agent, rng)
    on_expert, on_agent = discriminator_scores(component, expert), discriminator_scores(component, agent)
    assert on_expert["share_expert_like"] > 0.9 > 0.1 > on_agent["share_expert_like"]
    assert on_expert["reward"] > on_agent["reward"]
    with pytest.raises(ValueError, match=r"\(N, 4\)"):
        discriminator_scores(component, np.zeros((3, 5)))

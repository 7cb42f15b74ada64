"""How well can expert samples be told apart from a robot's, and which features tell them apart?

For adversarial imitation that stalls (a policy that stands while its discriminator is ≈ 100 %
sure), two questions decide where to look: does the discriminator pay a robot that moves like
the expert more than the stalled policy (then the reward is fine and the policy optimizer is
slow), and which features separate the expert from a robot that does walk in our env (what a
policy must match beyond walking, e.g. posture, and what a discriminator can latch onto).
``feature_auc`` ranks single features, ``linear_probe`` measures linear separability on held-out
samples, ``discriminator_scores`` reads a trained reward model on given samples.
"""

from __future__ import annotations

import numpy as np
import torch
from scipy.stats import rankdata


def _check_pair(positive: np.ndarray, negative: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    positive, negative = np.asarray(positive, dtype=float), np.asarray(negative, dtype=float)
    if positive.ndim != 2 or negative.ndim != 2 or positive.shape[1] != negative.shape[1]:
        raise ValueError(
            f"expected two (N, d) sample arrays with the same d, got {positive.shape} and {negative.shape}"
        )
    if len(positive) < 2 or len(negative) < 2:
        raise ValueError(f"need at least 2 samples of each kind, got {len(positive)} and {len(negative)}")
    if not (np.isfinite(positive).all() and np.isfinite(negative).all()):
        raise ValueError("samples hold NaN or inf entries")
    return positive, negative


def feature_auc(positive: np.ndarray, negative: np.ndarray) -> np.ndarray:
    """Per feature, the ROC AUC of "positive scores higher" (Mann-Whitney U / (n_p n_n), ties
    count half): 0.5 means the feature alone cannot tell the kinds apart, 0 or 1 that it can."""
    positive, negative = _check_pair(positive, negative)
    n_p, n_n = len(positive), len(negative)
    ranks = rankdata(np.concatenate([positive, negative]), axis=0)
    return (ranks[:n_p].sum(0) - n_p * (n_p + 1) / 2) / (n_p * n_n)


def most_separating(
    positive: np.ndarray, negative: np.ndarray, names: list[str] | None = None, top: int = 10
) -> list[dict]:
    """The ``top`` features whose AUC is farthest from 0.5, with both kinds' means."""
    positive, negative = _check_pair(positive, negative)
    names = names or [f"x[{i}]" for i in range(positive.shape[1])]
    if len(names) != positive.shape[1]:
        raise ValueError(f"{len(names)} feature names for {positive.shape[1]} features")
    areas = feature_auc(positive, negative)
    order = np.argsort(-np.abs(areas - 0.5), kind="stable")[:top]
    return [
        {
            "feature": names[i],
            "auc": float(areas[i]),
            "positive_mean": float(positive[:, i].mean()),
            "negative_mean": float(negative[:, i].mean()),
        }
        for i in order
    ]


def linear_probe(positive: np.ndarray, negative: np.ndarray, seed: int = 0, l2: float = 1e-4) -> float:
    """Held-out accuracy of a logistic regression (standardized inputs, L-BFGS, weight decay
    ``l2``) trained on half of an equal number of samples of each kind and tested on the rest:
    ≈ 0.5 for kinds a linear boundary cannot split, ≈ 1 for linearly separable ones."""
    positive, negative = _check_pair(positive, negative)
    rng = np.random.default_rng(seed)
    n = min(len(positive), len(negative))
    x = np.concatenate(
        [positive[rng.permutation(len(positive))[:n]], negative[rng.permutation(len(negative))[:n]]]
    )
    y = np.concatenate([np.ones(n), np.zeros(n)])
    order = rng.permutation(2 * n)
    x, y = x[order], y[order]
    train, test = slice(0, n), slice(n, 2 * n)
    mean, std = x[train].mean(0), x[train].std(0) + 1e-6
    x = torch.as_tensor((x - mean) / std, dtype=torch.float64)
    y = torch.as_tensor(y, dtype=torch.float64)
    model = torch.nn.Linear(x.shape[1], 1, dtype=torch.float64)
    torch.nn.init.zeros_(model.weight)
    torch.nn.init.zeros_(model.bias)
    optimizer = torch.optim.LBFGS(model.parameters(), max_iter=200, line_search_fn="strong_wolfe")

    def closure():
        optimizer.zero_grad()
        loss = torch.nn.functional.binary_cross_entropy_with_logits(model(x[train]).squeeze(1), y[train])
        loss = loss + l2 * model.weight.pow(2).sum()
        loss.backward()
        return loss

    optimizer.step(closure)
    with torch.no_grad():
        predicted = model(x[test]).squeeze(1) > 0
    return float((predicted == (y[test] > 0.5)).double().mean())


def discriminator_scores(reward_model, inputs: np.ndarray) -> dict[str, float]:
    """A trained ``AdversarialComponent``'s view of samples: the mean reward it pays and the
    share it calls expert-like (logit > 0)."""
    inputs = np.asarray(inputs, dtype=np.float32)
    if inputs.ndim != 2 or inputs.shape[1] != reward_model.n_input:
        raise ValueError(f"expected inputs of shape (N, {reward_model.n_input}), got {inputs.shape}")
    logits = reward_model.logits(inputs)
    return {
        "reward": float(reward_model.reward_from_logits(logits).mean()),
        "share_expert_like": float((logits > 0).mean()),
        "samples": len(inputs),
    }


__all__ = ["discriminator_scores", "feature_auc", "linear_probe", "most_separating"]

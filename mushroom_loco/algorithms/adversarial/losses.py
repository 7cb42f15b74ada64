"""Discriminator losses and regularizers, as functions of logits and the network.

Both losses are means over the pooled batch (positives first, then agent samples, equal halves),
which is 0.5·(mean over positives + mean over agent samples):
  bce            binary cross-entropy with logits, labels 1 (positive) and 0 (agent);
  least_squares  (d − y)², targets y = +1 / −1 (AMP, Peng 2021; AMP_for_hardware), from labels
                 as y = 2·label − 1 so label noise means the same in both.
"""

from __future__ import annotations

from collections.abc import Callable

import torch
import torch.nn as nn
import torch.nn.functional as F

from mushroom_loco.registry import Registry

LOSSES: Registry[Callable[[torch.Tensor, torch.Tensor], torch.Tensor]] = Registry("discriminator loss")
GRADIENT_PENALTY_TARGETS = ("expert", "agent", "both")


def bce_loss(logits: torch.Tensor, labels: torch.Tensor) -> torch.Tensor:
    return F.binary_cross_entropy_with_logits(logits, labels)


def least_squares_loss(logits: torch.Tensor, labels: torch.Tensor) -> torch.Tensor:
    return torch.mean((logits - (2.0 * labels - 1.0)) ** 2)


LOSSES.register("bce", bce_loss)
LOSSES.register("least_squares", least_squares_loss)


def bernoulli_entropy(logits: torch.Tensor) -> torch.Tensor:
    """H(Bernoulli(sigmoid(l))) = −p log p − (1 − p) log(1 − p), stable in the logits."""
    p = torch.sigmoid(logits)
    return -(p * F.logsigmoid(logits) + (1.0 - p) * F.logsigmoid(-logits))


def gradient_penalty(logits: torch.Tensor, inputs: torch.Tensor, rows: slice) -> torch.Tensor:
    """E‖∂D/∂x‖² over ``rows`` of the batch, x the *normalized* inputs the logits were computed
    from (``inputs.requires_grad``); differentiable (the graph is kept for the loss)."""
    (grad,) = torch.autograd.grad(logits[rows].sum(), inputs, create_graph=True)
    return torch.sum(grad[rows] ** 2, dim=-1).mean()


def penalty_rows(target: str, n_positive: int) -> slice:
    """The batch rows a gradient penalty is taken on (positives are the first ``n_positive``)."""
    return {"expert": slice(0, n_positive), "agent": slice(n_positive, None), "both": slice(None)}[target]


def squared_weights(network: nn.Module) -> torch.Tensor:
    """Σ‖W‖² over the weights of all linear layers (biases excluded), for weight decay."""
    return sum(torch.sum(m.weight**2) for m in network.modules() if isinstance(m, nn.Linear))

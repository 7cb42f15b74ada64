"""Discriminators for adversarial imitation: a plain MLP classifier (GAIL, GAILfO) and the
variational discriminator bottleneck (VAIL, VAILfO; Peng et al. 2019).

Both map normalized inputs to logits D(x) (expert → 1) and expose the same hooks, so the
adversarial component never branches on the kind: ``regularizer`` adds the bottleneck term to the
loss (nothing for the plain one), ``dual_update`` moves β after each step, ``from_normalized``
runs the network on inputs already normalized (gradient penalties differentiate there) and
``output_weight`` is the last layer's weight (logit regularization). The input normalizer is the
module's ``standardizer`` whatever its kind, so checkpoints of before the normalizer became a
choice load unchanged.
"""

from __future__ import annotations

import torch
import torch.nn as nn

from mushroom_loco.algorithms.networks import mlp
from mushroom_loco.algorithms.normalization import RunningStandardizer


def _normalizer(n_input: int, normalizer: nn.Module | None) -> nn.Module:
    return RunningStandardizer(n_input) if normalizer is None else normalizer


class Discriminator(nn.Module):
    """MLP on normalized inputs → one logit."""

    def __init__(
        self,
        n_input: int,
        hidden: tuple[int, ...] = (512, 256),
        activation: str = "tanh",
        normalizer: nn.Module | None = None,
    ) -> None:
        super().__init__()
        self.standardizer = _normalizer(n_input, normalizer)
        self.net = mlp(n_input, 1, tuple(hidden), activation)

    def forward(self, x: torch.Tensor, sample: bool = True) -> tuple[torch.Tensor, torch.Tensor]:
        """Logits (N,) and a per-sample KL (zeros here: no bottleneck)."""
        return self.from_normalized(self.standardizer(x), sample)

    def from_normalized(self, z: torch.Tensor, sample: bool = True) -> tuple[torch.Tensor, torch.Tensor]:
        logits = self.net(z).squeeze(-1)
        return logits, torch.zeros_like(logits)

    @property
    def output_weight(self) -> torch.Tensor:
        return self.net[-1].weight

    def regularizer(self, kl: torch.Tensor) -> torch.Tensor:
        return torch.zeros((), dtype=kl.dtype)

    def dual_update(self, kl_mean: float) -> None:
        """No dual variable to move."""

    @property
    def beta(self) -> float:
        return 0.0


class VariationalDiscriminator(nn.Module):
    """Encoder → (μ, log σ²) → z ~ N(μ, σ²) → linear decoder → logit.

    Loss term β (E[KL(q(z|x) ‖ N(0, I))] − I_c); after each step
    β ← max(0, β + lr_β (KL − I_c)) (the thesis, eq. 3.6). Rewards use z = μ (``sample=False``).
    """

    def __init__(
        self,
        n_input: int,
        hidden: tuple[int, ...] = (512, 256),
        activation: str = "tanh",
        z_size: int = 128,
        info_constraint: float = 1.0,
        beta_0: float = 0.1,
        beta_lr: float = 1e-5,
        normalizer: nn.Module | None = None,
    ) -> None:
        super().__init__()
        self.standardizer = _normalizer(n_input, normalizer)
        self.encoder = mlp(n_input, 2 * z_size, tuple(hidden), activation)
        self.decoder = nn.Linear(z_size, 1)
        self.z_size = z_size
        self.info_constraint = info_constraint
        self.beta_lr = beta_lr
        self.register_buffer("_beta", torch.tensor(float(beta_0), dtype=torch.float64))

    def encode(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        mu, log_var = self.encoder(self.standardizer(x)).split(self.z_size, dim=-1)
        return mu, log_var

    def forward(self, x: torch.Tensor, sample: bool = True) -> tuple[torch.Tensor, torch.Tensor]:
        return self.from_normalized(self.standardizer(x), sample)

    def from_normalized(self, z: torch.Tensor, sample: bool = True) -> tuple[torch.Tensor, torch.Tensor]:
        mu, log_var = self.encoder(z).split(self.z_size, dim=-1)
        z = mu + torch.exp(0.5 * log_var) * torch.randn_like(mu) if sample else mu
        # KL(N(μ, σ²) ‖ N(0, I)) = ½ Σ (μ² + σ² − log σ² − 1)
        kl = 0.5 * torch.sum(mu**2 + torch.exp(log_var) - log_var - 1.0, dim=-1)
        return self.decoder(z).squeeze(-1), kl

    @property
    def output_weight(self) -> torch.Tensor:
        return self.decoder.weight

    def regularizer(self, kl: torch.Tensor) -> torch.Tensor:
        return self._beta.to(kl.dtype) * (kl.mean() - self.info_constraint)

    def dual_update(self, kl_mean: float) -> None:
        self._beta.fill_(max(0.0, float(self._beta) + self.beta_lr * (kl_mean - self.info_constraint)))

    @property
    def beta(self) -> float:
        return float(self._beta)

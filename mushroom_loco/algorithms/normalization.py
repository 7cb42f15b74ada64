"""Running standardization of discriminator inputs, as a torch module so its statistics
save with the network and gradients flow through it (gradient penalties need that)."""

from __future__ import annotations

import torch
import torch.nn as nn


class RunningStandardizer(nn.Module):
    """x ↦ (x − mean) / sqrt(var + eps) with mean/var merged batch by batch (Chan et al.)."""

    def __init__(self, size: int, eps: float = 1e-8, clip: float = 10.0) -> None:
        super().__init__()
        self.register_buffer("mean", torch.zeros(size, dtype=torch.float64))
        self.register_buffer("var", torch.ones(size, dtype=torch.float64))
        self.register_buffer("count", torch.zeros((), dtype=torch.float64))
        self.eps = eps
        self.clip = clip

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        x = x.detach().to(torch.float64).reshape(-1, self.mean.shape[0])
        n = x.shape[0]
        if n == 0:
            return
        batch_mean = x.mean(0)
        batch_var = x.var(0, unbiased=False)
        total = self.count + n
        delta = batch_mean - self.mean
        self.mean += delta * n / total
        self.var.copy_((self.var * self.count + batch_var * n + delta**2 * self.count * n / total) / total)
        self.count.copy_(total)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        std = torch.sqrt(self.var + self.eps).to(x.dtype)
        return torch.clamp((x - self.mean.to(x.dtype)) / std, -self.clip, self.clip)


class MeanAbsNormalizer(nn.Module):
    """x ↦ x / max(mean|x|, floor), the running mean of |x| per feature, no centering: ADD's
    normalizer (Zhang et al. 2025; MimicKit floors it at 1e-4), under which the zero vector, its
    positive sample, stays exactly zero."""

    def __init__(self, size: int, floor: float = 1e-4, clip: float = 10.0) -> None:
        super().__init__()
        self.register_buffer("mean_abs", torch.ones(size, dtype=torch.float64))
        self.register_buffer("count", torch.zeros((), dtype=torch.float64))
        self.floor = floor
        self.clip = clip

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        x = x.detach().to(torch.float64).reshape(-1, self.mean_abs.shape[0])
        n = x.shape[0]
        if n == 0:
            return
        total = self.count + n
        if self.count == 0:
            self.mean_abs.copy_(x.abs().mean(0))
        else:
            self.mean_abs += (x.abs().mean(0) - self.mean_abs) * n / total
        self.count.copy_(total)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.clamp(x / torch.clamp(self.mean_abs, min=self.floor).to(x.dtype), -self.clip, self.clip)


class NoNormalizer(nn.Module):
    """Identity with the normalizers' ``update``, for inputs already on a sensible scale."""

    def update(self, x: torch.Tensor) -> None:
        """Nothing to track."""

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x


NORMALIZERS = {"running": RunningStandardizer, "mean_abs": MeanAbsNormalizer, "none": NoNormalizer}

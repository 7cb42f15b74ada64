"""Where the discriminator's positive samples come from:

  ExpertSamples        fixed expert feature rows (GAIL family; AMP from a demonstration array)
  MotionLibrarySamples features of states sampled from a ``MotionLibrary`` (clip by weight, time
                       uniform, interpolated), computed by the env's own observation terms
  ZeroSamples          the zero vector (ADD: the reference − agent difference of a perfect agent)

Each draws ``sample(n, rng)`` rows and says which rows the normalizer should count
(``statistics_rows``): every row once, whatever the normalizer's ``statistics`` mode.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch


class PositiveSamples:
    """Base: ``size`` features per row."""

    size: int

    def sample(self, n: int, rng: np.random.Generator) -> torch.Tensor:
        raise NotImplementedError

    def statistics_rows(self, n_agent: int, rng: np.random.Generator) -> torch.Tensor | None:
        """Rows not yet counted by the normalizer (None: nothing to add)."""
        return None

    def all_rows(self) -> torch.Tensor | None:
        """Every row, for the ``every_fit`` statistics of before issue 14 (fixed sources only)."""
        return None

    def evaluation_rows(self, rng: np.random.Generator) -> torch.Tensor:
        """Rows to measure the discriminator's accuracy on."""
        return self.sample(4096, rng)


class ExpertSamples(PositiveSamples):
    def __init__(self, rows: np.ndarray) -> None:
        rows = np.asarray(rows, dtype=np.float32)
        if rows.ndim != 2 or len(rows) == 0 or not np.isfinite(rows).all():
            raise ValueError(f"expert features must be a finite, non-empty (N, size) array, got {rows.shape}")
        self.rows = torch.as_tensor(rows)
        self.size = rows.shape[1]
        self._counted = False

    def __len__(self) -> int:
        return len(self.rows)

    def sample(self, n: int, rng: np.random.Generator) -> torch.Tensor:
        return self.rows[rng.integers(len(self.rows), size=n)]

    def statistics_rows(self, n_agent: int, rng: np.random.Generator) -> torch.Tensor | None:
        if self._counted:
            return None
        self._counted = True
        return self.rows

    def all_rows(self) -> torch.Tensor:
        return self.rows

    def evaluation_rows(self, rng: np.random.Generator) -> torch.Tensor:
        return self.sample(min(len(self.rows), 4096), rng)

    def state_dict(self) -> dict:
        return {"counted": self._counted}

    def load_state_dict(self, state: dict) -> None:
        self._counted = bool(state["counted"])


class MotionLibrarySamples(PositiveSamples):
    """Fresh reference features per draw: ``library.sample_features(feature_fn, n, rng, n_frames)``.

    Args:
        library: a ``mushroom_loco.datasets.MotionLibrary``;
        feature_fn: (qpos, qvel) → features, e.g. ``lambda q, v: env.obs_from_state(q, v, group="disc")``;
        n_frames: K of a K-frame window (2: (s, s')).
    """

    def __init__(
        self, library, feature_fn: Callable[[np.ndarray, np.ndarray], np.ndarray], n_frames: int = 2
    ):
        self.library, self.feature_fn, self.n_frames = library, feature_fn, int(n_frames)
        probe = library.sample_features(feature_fn, 1, np.random.default_rng(0), n_frames=self.n_frames)
        self.size = probe.shape[1]

    def sample(self, n: int, rng: np.random.Generator) -> torch.Tensor:
        rows = self.library.sample_features(self.feature_fn, n, rng, n_frames=self.n_frames)
        return torch.as_tensor(np.asarray(rows, dtype=np.float32))

    def statistics_rows(self, n_agent: int, rng: np.random.Generator) -> torch.Tensor:
        return self.sample(n_agent, rng)


class ZeroSamples(PositiveSamples):
    """ADD's positive: a perfect agent's difference to its reference. Not counted by the normalizer
    (a mean-|x| normalizer maps it to zero whatever it has seen)."""

    def __init__(self, size: int) -> None:
        self.size = int(size)

    def sample(self, n: int, rng: np.random.Generator) -> torch.Tensor:
        return torch.zeros((n, self.size), dtype=torch.float32)

    def evaluation_rows(self, rng: np.random.Generator) -> torch.Tensor:
        return self.sample(1, rng)

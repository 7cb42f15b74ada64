"""A ring buffer of agent samples for the discriminator (AMP's replay of policy transitions):
it keeps the newest ``capacity`` rows and samples uniformly among them."""

from __future__ import annotations

import numpy as np
import torch


class ReplayBuffer:
    def __init__(self, capacity: int, size: int) -> None:
        if capacity < 1 or size < 1:
            raise ValueError(f"a replay buffer needs capacity >= 1 and size >= 1, got {capacity}, {size}")
        self.capacity = int(capacity)
        self.data = torch.zeros((self.capacity, size), dtype=torch.float32)
        self.n_added = 0  # rows ever added; the next goes to n_added % capacity

    def __len__(self) -> int:
        return min(self.n_added, self.capacity)

    def add(self, rows: torch.Tensor) -> None:
        rows = torch.as_tensor(rows, dtype=torch.float32)[-self.capacity :]
        slots = (self.n_added + np.arange(len(rows))) % self.capacity
        self.data[torch.as_tensor(slots)] = rows
        self.n_added += len(rows)

    def sample(self, n: int, rng: np.random.Generator) -> torch.Tensor:
        if len(self) == 0:
            raise ValueError("the replay buffer is empty")
        return self.data[torch.as_tensor(rng.integers(len(self), size=n))]

    def state_dict(self) -> dict:
        return {"data": self.data[: len(self)].clone(), "n_added": int(self.n_added)}

    def load_state_dict(self, state: dict) -> None:
        stored = state["data"]
        if stored.shape[1] != self.data.shape[1] or len(stored) > self.capacity:
            raise ValueError(
                f"replay state of {tuple(stored.shape)} does not fit a buffer of {tuple(self.data.shape)}"
            )
        self.data[: len(stored)] = stored
        self.n_added = int(state["n_added"])

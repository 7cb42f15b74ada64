"""Expert demonstrations as the imitation agents consume them: observation pairs (and the
expert's actions for state-action variants), built from a trajectory dataset or from a
mushroom-rl dataset of expert rollouts."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from mushroom_rl.utils.dataset import parse_dataset

from mushroom_loco.datasets import TrajectoryDataset, to_transitions


class DemonstrationError(ValueError):
    """Malformed demonstrations (shapes, NaN, missing actions)."""


@dataclass
class Demonstrations:
    """Aligned rows: ``states[i]`` → ``next_states[i]`` under ``actions[i]`` (if known)."""

    states: np.ndarray
    next_states: np.ndarray
    actions: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.states = np.asarray(self.states, dtype=np.float32)
        self.next_states = np.asarray(self.next_states, dtype=np.float32)
        if self.states.ndim != 2 or self.states.shape != self.next_states.shape:
            raise DemonstrationError(
                f"states and next_states must be (N, obs_dim) of the same shape, got {self.states.shape} "
                f"and {self.next_states.shape}"
            )
        if self.actions is not None:
            self.actions = np.asarray(self.actions, dtype=np.float32)
            if self.actions.ndim != 2 or len(self.actions) != len(self.states):
                raise DemonstrationError(
                    f"actions must be (N={len(self.states)}, act_dim), got {self.actions.shape}"
                )
        for name in ("states", "next_states", "actions"):
            value = getattr(self, name)
            if value is not None and not np.isfinite(value).all():
                raise DemonstrationError(f"{name} contain NaN or inf")
        if len(self.states) == 0:
            raise DemonstrationError("demonstrations are empty")

    def __len__(self) -> int:
        return len(self.states)

    @classmethod
    def from_trajectories(
        cls,
        dataset: TrajectoryDataset,
        obs_fn: Callable[[np.ndarray, np.ndarray, np.ndarray | None], np.ndarray],
        with_actions: bool = False,
    ) -> Demonstrations:
        """Observation pairs of a trajectory dataset through the env's ``obs_from_state``."""
        states, next_states = to_transitions(dataset, obs_fn)
        actions = None
        if with_actions:
            if dataset.actions is None:
                raise DemonstrationError("the dataset stores no actions; state-action imitation needs them")
            keep = np.concatenate([np.arange(s.start, s.stop - 1) for s in dataset.trajectory_slices()])
            actions = dataset.actions[keep]
        return cls(states, next_states, actions)

    @classmethod
    def from_mushroom_dataset(cls, dataset: list) -> Demonstrations:
        """From a list of (s, a, r, s', absorbing, last) samples collected with ``Core``."""
        states, actions, _, next_states, _, _ = parse_dataset(dataset)
        return cls(states, next_states, actions)

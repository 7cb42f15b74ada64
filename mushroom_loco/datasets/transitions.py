"""Turning trajectories into the (obs, next_obs) / (obs, action) arrays imitation learners consume.

The observation function belongs to the environment; here it is applied once to all rows
(fast, and the same code path as in the environment), then rows are paired inside
trajectories only, since the last row of one trajectory is not followed by the first of
the next.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .format import DatasetError, TrajectoryDataset

ObsFn = Callable[[np.ndarray, np.ndarray, "np.ndarray | None"], np.ndarray]


def observations(dataset: TrajectoryDataset, obs_fn: ObsFn) -> np.ndarray:
    """``obs_fn(qpos, qvel, goals)`` for all N rows in one call, checked to be (N, obs_dim)."""
    obs = np.asarray(obs_fn(dataset.qpos, dataset.qvel, dataset.goals))
    if obs.ndim != 2 or obs.shape[0] != len(dataset):
        raise ValueError(f"obs_fn must return an array of shape ({len(dataset)}, obs_dim), got {obs.shape}")
    return obs


def transition_indices(dataset: TrajectoryDataset) -> np.ndarray:
    """Rows t whose successor t + 1 is in the same trajectory (N - n_trajectories of them)."""
    return np.flatnonzero(~dataset.last)


def to_transitions(dataset: TrajectoryDataset, obs_fn: ObsFn) -> tuple[np.ndarray, np.ndarray]:
    """(obs, next_obs) for every consecutive pair of rows inside a trajectory."""
    obs = observations(dataset, obs_fn)
    idx = transition_indices(dataset)
    return obs[idx], obs[idx + 1]


def to_state_actions(dataset: TrajectoryDataset, obs_fn: ObsFn) -> tuple[np.ndarray, np.ndarray]:
    """(obs, actions) for every row, for behaviour cloning."""
    if dataset.actions is None:
        raise DatasetError(
            "actions",
            "dataset has no actions; record them when generating the data, or use to_transitions "
            "for state-only imitation",
        )
    return observations(dataset, obs_fn), dataset.actions

"""Combining and splitting datasets by whole trajectories.

Splits never cut a trajectory: a test set made of rows of training trajectories would
leak (neighbouring rows are nearly identical).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence

import numpy as np

from .format import DatasetError, TrajectoryDataset
from .validation import validate


def concatenate(datasets: Sequence[TrajectoryDataset]) -> TrajectoryDataset:
    """Stack datasets of the same robot, joints, frequency and fields into one.

    Metadata comes from the first dataset; differing ``source`` strings are joined with " + ".
    """
    datasets = list(datasets)
    if not datasets:
        raise DatasetError("datasets", "concatenate needs at least one dataset")
    first = datasets[0]
    for k, ds in enumerate(datasets):
        validate(ds, velocity_tolerance=None)
        if k:
            _check_compatible(first, ds, k)

    names = first.row_arrays().keys()
    arrays = {name: np.concatenate([getattr(ds, name) for ds in datasets], axis=0) for name in names}
    offsets = np.cumsum([0] + [len(ds) for ds in datasets[:-1]])
    split_points = np.concatenate(
        [
            np.asarray(ds.split_points[:-1], dtype=np.int64) + off
            for ds, off in zip(datasets, offsets, strict=True)
        ]
        + [np.array([sum(len(ds) for ds in datasets)], dtype=np.int64)]
    )
    metadata = copy.deepcopy(first.metadata)
    sources = list(dict.fromkeys(ds.metadata["source"] for ds in datasets))
    metadata["source"] = " + ".join(sources)
    return TrajectoryDataset(
        split_points=split_points, metadata=metadata, action_mode=first.action_mode, **arrays
    )


def _check_compatible(a: TrajectoryDataset, b: TrajectoryDataset, k: int) -> None:
    def fail(field: str, what: str, x: object, y: object) -> None:
        raise DatasetError(field, f"cannot concatenate: dataset {k} has {what} {y!r}, dataset 0 has {x!r}")

    if a.robot != b.robot:
        fail("metadata.robot", "robot", a.robot, b.robot)
    if a.joint_names != b.joint_names:
        fail("joint_names", "joint names", a.joint_names, b.joint_names)
    if not math.isclose(a.frequency, b.frequency, rel_tol=1e-9):
        fail("metadata.frequency", "frequency (resample one of them first)", a.frequency, b.frequency)
    if a.present_fields() != b.present_fields():
        fail(
            _first_difference(a.present_fields(), b.present_fields()),
            "optional fields",
            a.present_fields(),
            b.present_fields(),
        )
    if a.action_mode != b.action_mode:
        fail("action_mode", "action_mode", a.action_mode, b.action_mode)
    if a.goals is not None and a.goal_names != b.goal_names:
        fail("metadata.goal_names", "goal names", a.goal_names, b.goal_names)
    for name, arr in a.row_arrays().items():
        other = getattr(b, name)
        if arr.shape[1:] != other.shape[1:]:
            fail(name, f"{name} row shape", arr.shape[1:], other.shape[1:])


def _first_difference(x: tuple[str, ...], y: tuple[str, ...]) -> str:
    diff = sorted(set(x) ^ set(y))
    return diff[0] if diff else "datasets"


def split(dataset: TrajectoryDataset, trajectory_indices: Sequence[int] | np.ndarray) -> TrajectoryDataset:
    """The trajectories at ``trajectory_indices`` (in that order) as a new dataset."""
    n = dataset.n_trajectories
    idx = np.asarray(trajectory_indices, dtype=np.int64).reshape(-1)
    if idx.size == 0:
        raise DatasetError("split_points", "select at least one trajectory")
    if idx.min() < -n or idx.max() >= n:
        raise IndexError(f"trajectory indices {idx.tolist()} out of range for {n} trajectories")
    idx = idx % n
    sp = np.asarray(dataset.split_points, dtype=np.int64)
    starts, stops = sp[idx], sp[idx + 1]
    lengths = stops - starts
    # Row index of every selected sample: start of its trajectory + position inside it.
    new_split = np.concatenate([[0], np.cumsum(lengths)])
    rows = np.repeat(starts - new_split[:-1], lengths) + np.arange(new_split[-1])
    return dataset.take_rows(rows, new_split)


def train_test_split(
    dataset: TrajectoryDataset, test_fraction: float, seed: int | None = None
) -> tuple[TrajectoryDataset, TrajectoryDataset]:
    """Random (train, test) split by whole trajectories; both keep the original order.

    The test set gets round(test_fraction * n_trajectories) trajectories, at least one and
    leaving at least one for training.
    """
    n = dataset.n_trajectories
    if not 0.0 < test_fraction < 1.0:
        raise ValueError(f"test_fraction must be in (0, 1), got {test_fraction}")
    if n < 2:
        raise DatasetError("split_points", f"need at least 2 trajectories to split, got {n}")
    n_test = min(max(int(round(test_fraction * n)), 1), n - 1)
    perm = np.random.default_rng(seed).permutation(n)
    test_idx = np.sort(perm[:n_test])
    train_idx = np.sort(perm[n_test:])
    return split(dataset, train_idx), split(dataset, test_idx)

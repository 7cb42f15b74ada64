"""Reading results folders: every ``metrics.csv`` below a folder, grouped by configuration (the
path between the folder and the seed directory, e.g. ``algorithm_GAILfO/control_torque``)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np


class ResultsError(ValueError):
    """A results folder that is missing, empty or holds an unreadable metrics file."""


def load_results(folder: str | Path) -> dict[str, dict[int, dict[str, np.ndarray]]]:
    """{config: {seed: {column: values per epoch}}} for every run below ``folder``."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ResultsError(f"results folder {folder} does not exist")
    files = sorted(folder.rglob("metrics.csv"))
    if not files:
        raise ResultsError(f"no metrics.csv below {folder}: has any experiment finished an epoch there?")
    results: dict[str, dict[int, dict[str, np.ndarray]]] = {}
    for path in files:
        run_dir = path.parent
        try:
            seed = int(run_dir.name)
        except ValueError:
            raise ResultsError(
                f"{path}: expected it inside a seed folder (<config>/<seed>/metrics.csv)"
            ) from None
        config = str(run_dir.parent.relative_to(folder)) if run_dir.parent != folder else "."
        results.setdefault(config, {})[seed] = read_metrics_file(path)
    return results


def read_metrics_file(path: Path) -> dict[str, np.ndarray]:
    try:
        with path.open(newline="") as f:
            rows = list(csv.DictReader(f))
        if not rows or "epoch" not in rows[0]:
            raise ValueError("no rows with an 'epoch' column")
        return {key: np.array([float(row[key]) for row in rows]) for key in rows[0]}
    except (ValueError, TypeError, KeyError, csv.Error) as err:
        raise ResultsError(f"{path} is not a readable metrics file ({err})") from None


def grid_axes(configs: list[str]) -> dict[str, dict[str, list[str]]]:
    """{axis: {value: [configs]}} from path parts named ``<axis>_<value>`` (experiment_launcher's
    ``key__`` folders)."""
    axes: dict[str, dict[str, list[str]]] = {}
    for config in configs:
        for part in Path(config).parts:
            axis, sep, value = part.rpartition("_")
            axis = axis.rstrip("_")
            if sep and axis:
                axes.setdefault(axis, {}).setdefault(value, []).append(config)
    return axes

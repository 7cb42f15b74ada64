"""Reading results folders: every ``metrics.csv`` below a folder, grouped by configuration (the
path between the folder and the seed directory, e.g. ``algorithm_GAILfO/control_torque``)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

# {config: {seed: {column: values per epoch}}}
Results = dict[str, dict[int, dict[str, np.ndarray]]]


class ResultsError(ValueError):
    """A results folder that is missing, empty or holds an unreadable metrics file."""


def load_results(folder: str | Path) -> Results:
    """{config: {seed: {column: values per epoch}}} for every run below ``folder``."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ResultsError(f"results folder {folder} does not exist")
    files = sorted(folder.rglob("metrics.csv"))
    if not files:
        raise ResultsError(f"no metrics.csv below {folder}: has any experiment finished an epoch there?")
    results: Results = {}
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


def as_results(source: str | Path | Results) -> Results:
    """A results folder's runs, or runs already loaded (so a report reads the folder once)."""
    return source if isinstance(source, dict) else load_results(source)


def read_metrics_file(path: Path) -> dict[str, np.ndarray]:
    try:
        with path.open(newline="") as f:
            rows = list(csv.DictReader(f))
        if not rows or "epoch" not in rows[0]:
            raise ValueError("no rows with an 'epoch' column")
        return {key: np.array([float(row[key]) for row in rows]) for key in rows[0]}
    except (ValueError, TypeError, KeyError, csv.Error) as err:
        raise ResultsError(f"{path} is not a readable metrics file ({err})") from None


def split_part(part: str) -> tuple[str, str]:
    """(axis, value) of one folder name; ("", part) for a folder that names no axis.

    experiment_launcher writes ``<key>__`` as ``<key>___<value>`` (keys and values may hold single
    underscores: ``prior_kind___cosine``, ``method___motion_imitation``); other names split at
    their last underscore (``control_torque``).
    """
    if "___" in part:
        axis, _, value = part.partition("___")
    else:
        axis, _, value = part.rpartition("_")
        axis = axis.rstrip("_")
    return (axis, value) if axis and value else ("", part)


def config_labels(config: str) -> dict[str, str]:
    """{axis: value} of a configuration's folder names."""
    return dict(pair for pair in map(split_part, Path(config).parts) if pair[0])


def grid_axes(configs: list[str]) -> dict[str, dict[str, list[str]]]:
    """{axis: {value: [configs]}} from path parts named ``<axis>_<value>`` (experiment_launcher's
    ``key__`` folders)."""
    axes: dict[str, dict[str, list[str]]] = {}
    for config in configs:
        for axis, value in config_labels(config).items():
            axes.setdefault(axis, {}).setdefault(value, []).append(config)
    return axes


def ordered(values, order: tuple[str, ...] = ()) -> list[str]:
    """``values`` with those named in ``order`` first, in that order, and the rest sorted."""
    values = set(values)
    return [v for v in order if v in values] + sorted(values - set(order))


def split_by(
    results: Results, axis: str, first: str | None = None
) -> dict[tuple[str, str], list[dict[str, np.ndarray]]]:
    """{(label, value of ``axis``): the runs of that configuration} — the lines of a panel, the rows
    of a table column.

    The label names the configuration's other axes that vary (``first`` always, and first):
    just the value when that is one axis (``apex``), else ``axis=value, ...``; "all" when none.
    Configurations whose labels coincide (folders that name no axis) are refused, not pooled.
    """
    labels = {config: config_labels(config) for config in results}
    axes = ordered({a for ls in labels.values() for a in ls} - {axis})
    varying = [a for a in axes if a == first or len({ls.get(a) for ls in labels.values()}) > 1]
    if first in varying:
        varying = [first] + [a for a in varying if a != first]
    groups: dict[tuple[str, str], list[dict[str, np.ndarray]]] = {}
    owner: dict[tuple[str, str], str] = {}
    for config, runs in results.items():
        ls = labels[config]
        named = [(a, ls.get(a, "—")) for a in varying]
        label = named[0][1] if len(named) == 1 else ", ".join(f"{a}={v}" for a, v in named) or "all"
        key = (label, ls.get(axis, "all"))
        if key in owner:
            raise ResultsError(
                f"{owner[key]} and {config} have the same labels {key}; pass a narrower folder"
            )
        owner[key] = config
        groups[key] = [runs[seed] for seed in sorted(runs)]
    return groups

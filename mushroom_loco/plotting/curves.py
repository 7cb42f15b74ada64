"""Seed-averaged curves: mean and 95 % Student-t interval over seeds, against epochs or samples;
one figure per grid axis, or one per column with a panel per value of an axis (e.g. per gait).

With fewer than ``MIN_SEEDS_FOR_BAND`` seeds a t-interval is mostly its t-factor (12.7 for two
seeds) and leaves the metric's range (R < 0), so the seeds themselves are drawn instead; with more,
the band is clipped to the metric's range where one is known (``METRIC_RANGES``). The legend says
which.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import stats

from mushroom_loco.plotting.results import Results, ResultsError, as_results, grid_axes, ordered, split_by
from mushroom_loco.utils.files import atomic_path

MIN_SEEDS_FOR_BAND = 3
# the ranges metrics cannot leave, by column-name prefix (the thesis's R: at most 1000 terms in [0, 1])
METRIC_RANGES = {
    "R": (0.0, 1000.0),
    "length": (0.0, np.inf),
    "episode_length": (0.0, np.inf),
    "fall_rate": (0.0, 1.0),
    "disc_acc": (0.0, 1.0),
    "vel_rms": (0.0, np.inf),
    "vel_x_rms": (0.0, np.inf),
    "height_rms": (0.0, np.inf),
    "touchdowns_per_s": (0.0, np.inf),
}


def metric_range(column: str) -> tuple[float, float] | None:
    """The range of ``column`` (``METRIC_RANGES``, longest matching prefix), or None if unknown."""
    matches = [k for k in METRIC_RANGES if column == k or column.startswith(k + "_")]
    return METRIC_RANGES[max(matches, key=len)] if matches else None


def seed_average(runs: list[dict[str, np.ndarray]], column: str, x: str = "epoch"):
    """(x, mean, low, high) over runs, cut to the epochs every run has reached.

    The interval is mean ± t_{0.975, n−1} · s / √n; a single run gives a zero-width band.
    """
    if not runs:
        raise ResultsError("no runs to average")
    missing = [i for i, run in enumerate(runs) if column not in run or x not in run]
    if missing:
        raise ResultsError(
            f"column {column!r} or {x!r} missing in {len(missing)} run(s); have {sorted(runs[missing[0]])}"
        )
    n_epochs = min(len(run[column]) for run in runs)
    values = np.stack([run[column][:n_epochs] for run in runs])
    mean = values.mean(axis=0)
    if len(runs) > 1:
        half = stats.t.ppf(0.975, len(runs) - 1) * values.std(axis=0, ddof=1) / np.sqrt(len(runs))
    else:
        half = np.zeros_like(mean)
    return runs[0][x][:n_epochs], mean, mean - half, mean + half


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _draw(ax, lines: dict[str, list[dict[str, np.ndarray]]], column: str, x: str) -> None:
    """One mean line per entry of ``lines`` with its 95 % band (clipped to the metric's range), or
    with its seeds as thin lines when there are fewer than ``MIN_SEEDS_FOR_BAND``."""
    bounds = metric_range(column)
    for label, runs in lines.items():
        xs, mean, low, high = seed_average(runs, column, x)
        if len(runs) < MIN_SEEDS_FOR_BAND:
            (line,) = ax.plot(xs, mean, label=f"{label} (mean, n={len(runs)}; thin: the seeds)")
            for run in runs:
                ax.plot(xs, run[column][: len(xs)], color=line.get_color(), lw=0.7, alpha=0.5)
            continue
        clipped = ""
        if bounds is not None:
            low, high = np.clip(low, *bounds), np.clip(high, *bounds)
            clipped = f", 95 % CI clipped to [{bounds[0]:g}, {bounds[1]:g}]"
        ax.plot(xs, mean, label=f"{label} (n={len(runs)}{clipped})")
        ax.fill_between(xs, low, high, alpha=0.25)
    ax.set_xlabel(x.replace("_", " "))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100)
    _pyplot().close(fig)
    return path


def plot_grid_curves(
    folder: str | Path | Results, out_dir: str | Path, column: str = "R_deterministic", x: str = "epoch"
) -> list[Path]:
    """One PNG per grid axis (plus one over all configurations) of ``column`` against ``x``."""
    plt = _pyplot()
    results = as_results(folder)
    groups = {"configuration": {config: [config] for config in results}}
    groups.update(grid_axes(list(results)))
    written = []
    for axis, values in groups.items():
        fig, ax = plt.subplots(figsize=(6.5, 4))
        lines = {
            value: [run for config in configs for run in results[config].values()]
            for value, configs in sorted(values.items())
        }
        _draw(ax, lines, column, x)
        ax.set_ylabel(column)
        ax.set_title(f"{column} by {axis} (mean over seeds)")
        written.append(_save(fig, Path(out_dir) / f"{column}_by_{axis}.png"))
    return written


def plot_panel_curves(
    folder: str | Path | Results,
    out_dir: str | Path,
    columns: tuple[str, ...],
    x: str = "env_steps",
    panel: str = "gait",
    line: str | None = "method",
    order: tuple[str, ...] = (),
) -> list[Path]:
    """One PNG per column, ``<column>_by_<panel>.png``: a panel per value of the axis ``panel``
    (in ``order`` first), a line per configuration in it (labelled by ``line`` and whatever else
    varies), so methods compare within a gait and no two configurations are pooled."""
    plt = _pyplot()
    groups = split_by(as_results(folder), panel, first=line)
    panels = ordered({value for _, value in groups}, order)
    written = []
    for column in columns:
        fig, axes = plt.subplots(1, len(panels), figsize=(4.5 * len(panels), 3.6), squeeze=False, sharey=True)
        for ax, value in zip(axes[0], panels):
            _draw(ax, {label: runs for (label, v), runs in sorted(groups.items()) if v == value}, column, x)
            ax.set_title(f"{panel} {value}")
        axes[0, 0].set_ylabel(column)
        fig.suptitle(f"{column} (mean over seeds)")
        written.append(_save(fig, Path(out_dir) / f"{column}_by_{panel}.png"))
    return written

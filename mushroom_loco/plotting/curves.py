"""Seed-averaged curves: mean and 95 % Student-t interval over seeds, one figure per grid axis."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import stats

from mushroom_loco.plotting.results import ResultsError, grid_axes, load_results
from mushroom_loco.utils.files import atomic_path


def seed_average(runs: list[dict[str, np.ndarray]], column: str, x: str = "epoch"):
    """(x, mean, low, high) over runs, cut to the epochs every run has reached.

    The interval is mean ± t_{0.975, n−1} · s / √n; a single run gives a zero-width band.
    """
    if not runs:
        raise ResultsError("no runs to average")
    missing = [i for i, run in enumerate(runs) if column not in run]
    if missing:
        raise ResultsError(f"column {column!r} missing in {len(missing)} run(s); have {sorted(runs[0])}")
    n_epochs = min(len(run[column]) for run in runs)
    values = np.stack([run[column][:n_epochs] for run in runs])
    mean = values.mean(axis=0)
    if len(runs) > 1:
        half = stats.t.ppf(0.975, len(runs) - 1) * values.std(axis=0, ddof=1) / np.sqrt(len(runs))
    else:
        half = np.zeros_like(mean)
    return runs[0][x][:n_epochs], mean, mean - half, mean + half


def plot_grid_curves(folder: str | Path, out_dir: str | Path, column: str = "R_deterministic") -> list[Path]:
    """One PNG per grid axis (plus one over all configurations) of ``column`` against epochs."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    results = load_results(folder)
    out_dir = Path(out_dir)
    groups = {"configuration": {config: [config] for config in results}}
    groups.update(grid_axes(list(results)))
    written = []
    for axis, values in groups.items():
        fig, ax = plt.subplots(figsize=(6.5, 4))
        for value, configs in sorted(values.items()):
            runs = [run for config in configs for run in results[config].values()]
            x, mean, low, high = seed_average(runs, column)
            ax.plot(x, mean, label=f"{value} (n={len(runs)})")
            ax.fill_between(x, low, high, alpha=0.25)
        ax.set_xlabel("epoch")
        ax.set_ylabel(column)
        ax.set_title(f"{column} by {axis} (mean, 95 % CI over seeds)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = out_dir / f"{column}_by_{axis}.png"
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=100)
        plt.close(fig)
        written.append(path)
    return written

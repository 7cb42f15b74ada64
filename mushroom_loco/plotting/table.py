"""Results table (markdown): final and best R and episode length per configuration over seeds."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import stats

from mushroom_loco.plotting.results import load_results


def _mean_ci(values: np.ndarray) -> str:
    if len(values) < 2:
        return f"{values.mean():.1f}"
    half = stats.t.ppf(0.975, len(values) - 1) * values.std(ddof=1) / np.sqrt(len(values))
    return f"{values.mean():.1f} ± {half:.1f}"


def results_table(
    folder: str | Path, column: str = "R_deterministic", length_column: str = "length_deterministic"
) -> str:
    """Markdown table; each cell is mean ± 95 % t-interval over the configuration's seeds."""
    results = load_results(folder)
    lines = [
        f"| configuration | seeds | epochs | final {column} | best {column} | final {length_column} |",
        "|---|---|---|---|---|---|",
    ]
    for config, runs in sorted(results.items()):
        finals = np.array([run[column][-1] for run in runs.values()])
        bests = np.array([run[column].max() for run in runs.values()])
        lengths = np.array([run[length_column][-1] for run in runs.values()])
        epochs = min(len(run["epoch"]) for run in runs.values())
        lines.append(
            f"| {config} | {len(runs)} | {epochs} | {_mean_ci(finals)} | {_mean_ci(bests)} | "
            f"{_mean_ci(lengths)} |"
        )
    return "\n".join(lines) + "\n"

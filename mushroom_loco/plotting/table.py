"""Markdown results tables, every cell a mean ± 95 % t-interval over seeds: final and best values per
configuration, and Table 2-style pivots (rows = method, columns = gait) at the final or the best
epoch, with the samples and minutes each run took to first reach a threshold."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import stats

from mushroom_loco.plotting.results import Results, ResultsError, as_results, ordered, split_by

NEVER = "—"


def mean_ci(values, digits: int = 1) -> str:
    """``mean ± half-width`` of the 95 % Student-t interval; the mean alone for one value."""
    values = np.asarray(values, dtype=float)
    if len(values) < 2:
        return f"{values.mean():.{digits}f}"
    half = stats.t.ppf(0.975, len(values) - 1) * values.std(ddof=1) / np.sqrt(len(values))
    return f"{values.mean():.{digits}f} ± {half:.{digits}f}"


def best_index(values: np.ndarray, lower_is_better: bool = False) -> int:
    """The first epoch with the best value (errors: the lowest)."""
    return int(np.argmin(values) if lower_is_better else np.argmax(values))


def results_table(
    folder: str | Path | Results,
    column: str = "R_deterministic",
    length_column: str = "length_deterministic",
    lower_is_better: bool = False,
    digits: int = 1,
) -> str:
    """Markdown table; each cell is mean ± 95 % t-interval over the configuration's seeds."""
    results = as_results(folder)
    lines = [
        f"| configuration | seeds | epochs | final {column} | best {column} | final {length_column} |",
        "|---|---|---|---|---|---|",
    ]
    for config, runs in sorted(results.items()):
        _require(runs.values(), (column, length_column), config)
        finals = [run[column][-1] for run in runs.values()]
        bests = [run[column][best_index(run[column], lower_is_better)] for run in runs.values()]
        lengths = [run[length_column][-1] for run in runs.values()]
        epochs = min(len(run["epoch"]) for run in runs.values())
        lines.append(
            f"| {config} | {len(runs)} | {epochs} | {mean_ci(finals, digits)} | {mean_ci(bests, digits)} | "
            f"{mean_ci(lengths, digits)} |"
        )
    return "\n".join(lines) + "\n"


def _require(runs, columns, where: str) -> None:
    for run in runs:
        missing = [c for c in columns if c not in run]
        if missing:
            raise ResultsError(f"{where}: no column {missing} in its metrics; have {sorted(run)}")


def _markdown(groups: dict, columns_axis: str, rows: str, order: tuple[str, ...], cell) -> list[str]:
    """Rows (labels sorted) × columns (``order`` first) of ``cell(runs)``; empty cells for pairs
    that were not run."""
    labels = sorted({label for label, _ in groups})
    values = ordered({value for _, value in groups}, order)
    lines = [f"| {rows} | " + " | ".join(f"{columns_axis} {v}" for v in values) + " |"]
    lines.append("|---" * (len(values) + 1) + "|")
    for label in labels:
        cells = [cell(groups[(label, v)]) if (label, v) in groups else "" for v in values]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return lines


def _caption(groups: dict) -> str:
    seeds = sorted({len(runs) for runs in groups.values()})
    epochs = sorted({len(run["epoch"]) for runs in groups.values() for run in runs})
    span = lambda v: str(v[0]) if len(v) == 1 else f"{v[0]}–{v[-1]}"  # noqa: E731
    return f"mean ± 95 % t-interval over seeds; seeds per cell {span(seeds)}, epochs run {span(epochs)}"


def pivot_table(
    folder: str | Path | Results,
    columns_axis: str = "gait",
    rows: str = "method",
    values: tuple[str, ...] = ("vel_rms", "height_rms"),
    at: str = "final",
    best_column: str = "vel_rms",
    lower_is_better: bool = True,
    digits: int = 3,
    order: tuple[str, ...] = (),
) -> str:
    """Rows = ``rows`` (and any other axis that varies), columns = values of ``columns_axis``; a
    cell holds ``values`` joined by " / ", each mean ± CI over seeds of the final epoch
    (``at="final"``) or of each seed's best epoch by ``best_column`` (``at="best"``)."""
    if at not in ("final", "best"):
        raise ValueError(f"at must be 'final' or 'best', got {at!r}")
    groups = split_by(as_results(folder), columns_axis, first=rows)
    needed = values + ((best_column,) if at == "best" else ())
    for key, runs in groups.items():
        _require(runs, needed, f"{key}")

    def cell(runs: list[dict[str, np.ndarray]]) -> str:
        picks = [-1 if at == "final" else best_index(run[best_column], lower_is_better) for run in runs]
        return " / ".join(mean_ci([run[v][i] for run, i in zip(runs, picks)], digits) for v in values)

    return "\n".join(_markdown(groups, columns_axis, rows, order, cell) + ["", _caption(groups)]) + "\n"


def first_crossing(run: dict[str, np.ndarray], column: str, threshold: float, lower_is_better: bool = True):
    """Index of the first epoch whose ``column`` is below ``threshold`` (above, when higher is
    better), or None."""
    hits = np.flatnonzero(run[column] < threshold if lower_is_better else run[column] > threshold)
    return int(hits[0]) if len(hits) else None


def format_steps(steps: float) -> str:
    if steps >= 1e6:
        return f"{steps / 1e6:.2f} M"
    if steps >= 1e3:
        return f"{steps / 1e3:.1f} k"
    return f"{steps:.0f}"


def threshold_table(
    folder: str | Path | Results,
    threshold: float,
    column: str = "vel_rms",
    columns_axis: str = "gait",
    rows: str = "method",
    lower_is_better: bool = True,
    order: tuple[str, ...] = (),
) -> str:
    """Samples (``env_steps``) and wall minutes (``wall_time``) to the first epoch with ``column``
    past ``threshold``: means over the seeds that got there, "(k/n)" when not all did, "—" when
    none did."""
    groups = split_by(as_results(folder), columns_axis, first=rows)
    for key, runs in groups.items():
        _require(runs, (column, "env_steps"), f"{key}")

    def cell(runs: list[dict[str, np.ndarray]]) -> str:
        hits = [
            (run, i)
            for run in runs
            if (i := first_crossing(run, column, threshold, lower_is_better)) is not None
        ]
        if not hits:
            return NEVER
        text = format_steps(np.mean([run["env_steps"][i] for run, i in hits]))
        if all("wall_time" in run for run, _ in hits):
            text += f" / {np.mean([run['wall_time'][i] for run, i in hits]) / 60:.1f} min"
        return text + (f" ({len(hits)}/{len(runs)})" if len(hits) < len(runs) else "")

    sign = "<" if lower_is_better else ">"
    caption = (
        f"samples / wall minutes to the first epoch with {column} {sign} {threshold:g} (mean over seeds)"
    )
    return "\n".join(_markdown(groups, columns_axis, rows, order, cell) + ["", caption]) + "\n"


def tracking_report(
    folder: str | Path | Results,
    threshold: float = 0.2,
    columns_axis: str = "gait",
    rows: str = "method",
    values: tuple[str, ...] = ("vel_rms", "height_rms"),
    best_column: str = "vel_rms",
    order: tuple[str, ...] = (),
) -> str:
    """The APEX study's Table 2 in markdown: tracking errors at the final and at the best epoch,
    and the cost of reaching ``threshold``."""
    results = as_results(folder)
    names = " / ".join(values)
    sections = [
        (
            f"## {names}, final epoch",
            pivot_table(results, columns_axis, rows, values, "final", best_column, order=order),
        ),
        (
            f"## {names}, best epoch by {best_column}",
            pivot_table(results, columns_axis, rows, values, "best", best_column, order=order),
        ),
        (
            f"## To {best_column} < {threshold:g}",
            threshold_table(results, threshold, best_column, columns_axis, rows, order=order),
        ),
    ]
    return "\n".join(f"{title}\n\n{table}" for title, table in sections)

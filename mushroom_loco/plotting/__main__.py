"""Plots and a results table from a results folder.

python -m mushroom_loco.plotting logs/a1_irl --out logs/a1_irl/plots
python -m mushroom_loco.plotting logs/apex_go2_table2/grid___table2 --threshold 0.2

``--study`` picks what to draw (``auto``: ``apex`` when the runs log ``vel_rms``): ``irl`` (the
thesis) curves of return and episode length against epochs, one figure per grid axis, and a table
of final and best values; ``apex`` (APEX Table 2) curves of the tracking errors, episode length and
prior weight against samples, a panel per gait and a line per method, and the Table 2-style tables
at the final and the best epoch with the samples and minutes to ``--threshold``.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, replace
from pathlib import Path

from mushroom_loco.plotting import (
    ResultsError,
    load_results,
    plot_grid_curves,
    plot_panel_curves,
    results_table,
    tracking_report,
)
from mushroom_loco.utils.files import atomic_path


@dataclass(frozen=True)
class Study:
    """What one study's report draws."""

    columns: tuple[str, ...]
    x: str
    panel: str | None = None  # None: a figure per grid axis; else a panel per value of this axis
    order: tuple[str, ...] = ()


STUDIES = {
    "irl": Study(("R_deterministic", "length_deterministic"), "epoch"),
    "apex": Study(
        ("vel_rms", "height_rms", "episode_length", "action_prior_weight"),
        "env_steps",
        panel="gait",
        order=("pace", "pronk", "trot", "canter"),  # Table 2's order
    ),
}


def report(folder: Path, out: Path, study: str, threshold: float, **overrides) -> tuple[list[Path], str]:
    """(figures written, markdown table) of one results folder."""
    results = load_results(folder)
    if study == "auto":
        study = (
            "apex" if any("vel_rms" in run for runs in results.values() for run in runs.values()) else "irl"
        )
    chosen = replace(STUDIES[study], **{k: v for k, v in overrides.items() if v is not None})
    # runs of the APEX authors' evaluation also log Table 2's forward-only error: it leads
    forward = study == "apex" and all(
        "vel_x_rms" in run for runs in results.values() for run in runs.values()
    )
    if forward:
        chosen = replace(chosen, columns=("vel_x_rms", *chosen.columns))
    if chosen.panel is None:
        figures = [p for column in chosen.columns for p in plot_grid_curves(results, out, column, chosen.x)]
    else:
        figures = plot_panel_curves(results, out, chosen.columns, chosen.x, chosen.panel, order=chosen.order)
    if study == "apex":
        values = ("vel_x_rms", "vel_rms", "height_rms") if forward else ("vel_rms", "height_rms")
        table = tracking_report(
            results,
            threshold,
            columns_axis=chosen.panel or "gait",
            values=values,
            best_column=values[0],
            order=chosen.order,
        )
    else:
        table = results_table(results, *chosen.columns[:2])
    return figures, table


def main(argv: list[str] | None = None, prog: str | None = None) -> int:
    from mushroom_loco.utils.command_line import HelpFormatter  # each option's default on its help line

    parser = argparse.ArgumentParser(prog=prog, description=__doc__, formatter_class=HelpFormatter)
    parser.add_argument("results", type=Path, help="results folder: every metrics.csv below it is read")
    parser.add_argument(
        "--out", type=Path, default=None, help="folder for the figures (default <results>/plots)"
    )
    parser.add_argument(
        "--study",
        choices=("auto", *STUDIES),
        default="auto",
        help="what to draw: irl (the thesis), apex (Table 2), auto (apex when the runs log vel_rms)",
    )
    parser.add_argument(
        "--columns", type=lambda text: tuple(text.split(",")), default=None, help="comma-separated metrics"
    )
    parser.add_argument("--x", default=None, help="x axis column (epoch, env_steps, wall_time)")
    parser.add_argument("--panel", default=None, help="apex: the axis with a panel per value (default gait)")
    parser.add_argument(
        "--threshold", type=float, default=0.2, help="apex: vel RMS (m/s) whose first crossing is timed"
    )
    args = parser.parse_args(argv)
    out = args.out or args.results / "plots"
    try:
        figures, table = report(
            args.results, out, args.study, args.threshold, columns=args.columns, x=args.x, panel=args.panel
        )
    except ResultsError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    with atomic_path(out / "results.md") as tmp:
        tmp.write_text(table)
    print(table)
    print("wrote", ", ".join(str(p) for p in figures + [out / "results.md"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())

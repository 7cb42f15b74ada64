"""Plots and a results table from a results folder.

python -m mushroom_loco.plotting logs/a1_irl --out logs/a1_irl/plots
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from mushroom_loco.plotting import ResultsError, plot_grid_curves, results_table
from mushroom_loco.utils.files import atomic_path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("results", type=Path)
    parser.add_argument(
        "--out", type=Path, default=None, help="folder for the figures (default <results>/plots)"
    )
    args = parser.parse_args(argv)
    out = args.out or args.results / "plots"
    try:
        figures = [
            p
            for column in ("R_deterministic", "length_deterministic")
            for p in plot_grid_curves(args.results, out, column)
        ]
        table = results_table(args.results)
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

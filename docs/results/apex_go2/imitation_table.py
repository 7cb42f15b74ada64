"""Appendix A.6's measure beside Table 2's: how well each method imitates, not only tracks.

The paper's Figure 13 tells the single critic from APEX by the imitation rewards over training
(end-effector positions, joint angles), which the velocity error does not show. This prints, per
gait and method, the training episodes' imitation rewards averaged over the last epochs of each run
(``episode_reward_imitation_*`` in metrics.csv), mean ± spread over seeds, and the best vel_x_rms.

    python docs/results/apex_go2/imitation_table.py docs/results/apex_go2/authors/runs [--last 5]
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path

import numpy as np

TERMS = ("episode_reward_imitation_joint_angles", "episode_reward_imitation_foot_positions")


def run_summary(metrics: Path, last: int) -> dict[str, float]:
    """The last ``last`` epochs' mean imitation rewards and the run's best vel_x_rms."""
    with metrics.open() as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{metrics} has no rows")
    tail = rows[-last:]
    out = {term: float(np.mean([float(r[term]) for r in tail])) for term in TERMS if term in rows[0]}
    out["best_vel_x_rms"] = min(float(r["vel_x_rms"]) for r in rows)
    out["epochs"] = len(rows)
    return out


def collect(folder: Path, last: int) -> dict[tuple[str, str], list[dict]]:
    """(gait, method) -> one summary per seed, from <folder>/<gait>/<method>/<seed>/metrics.csv or
    the launcher's gait___<gait>/method___<method>/<seed>/ layout."""
    cells = defaultdict(list)
    for metrics in sorted(folder.rglob("metrics.csv")):
        seed_dir = metrics.parent
        if not seed_dir.name.isdigit():  # a lone run's folder, not a seed of a (gait, method) cell
            continue
        method, gait = seed_dir.parent.name, seed_dir.parent.parent.name
        method, gait = method.removeprefix("method___"), gait.removeprefix("gait___")
        cells[gait, method].append(run_summary(metrics, last))
    return cells


def spread(values: list[float]) -> str:
    if len(values) == 1:
        return f"{values[0]:.2f}"
    return f"{np.mean(values):.2f} ± {np.std(values, ddof=1):.2f}"


def markdown(cells: dict[tuple[str, str], list[dict]]) -> str:
    lines = [
        "| gait | method | seeds | joint-angle reward | foot-position reward | best vel_x_rms |",
        "|---|---|---|---|---|---|",
    ]
    for (gait, method), runs in sorted(cells.items()):
        joint = [r.get(TERMS[0], np.nan) for r in runs]
        foot = [r.get(TERMS[1], np.nan) for r in runs]
        best = [r["best_vel_x_rms"] for r in runs]
        lines.append(
            f"| {gait} | {method} | {len(runs)} | {spread(joint)} | {spread(foot)} | "
            + ", ".join(f"{b:.3f}" for b in best)
            + " |"
        )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, help="runs below it (…/<gait>/<method>/<seed>/metrics.csv)")
    parser.add_argument("--last", type=int, default=5, help="epochs averaged at the end of each run")
    args = parser.parse_args()
    if args.last < 1:
        parser.error("--last must be at least 1")
    print(markdown(collect(args.folder, args.last)))


if __name__ == "__main__":
    main()

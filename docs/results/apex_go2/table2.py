"""Table 2 of the APEX paper as it prints it — velocity and height RMS error per gait, in the training
simulator and sim-to-sim — for every (gait, method) cell measured so far, mean ± 95 % t-interval over
seeds with the seed count, the paper's number beside each.

Training half: each run's best epoch by ``vel_x_rms`` (its ``height_rms`` at that epoch) from the
committed ``runs/<gait>/<method>/<seed>/metrics.csv``, plus ``recorded_runs.json``: runs whose
folders were lost with an old checkout, their best vel_x_rms as the report that measured them
printed it (no height). Sim-to-sim half: every ``sim2sim.json`` under the results folder (the
report's ONNX deployment of each best agent, MuJoCo and PyBullet; the paper's second engine is
MuJoCo, ours are both, PyBullet being the one the policy never trained in).

    python docs/results/apex_go2/table2.py docs/results/apex_go2/authors [--out table2.md]
"""

from __future__ import annotations

import argparse
import csv
import json
from collections import defaultdict
from pathlib import Path

import numpy as np
from scipy import stats

GAITS = ("pace", "pronk", "trot", "canter")
METHODS = ("apex", "amp", "motion_imitation", "single_critic")
# the paper's Table 2: (training velocity, training height, sim-to-sim velocity, sim-to-sim height)
PAPER = {
    ("apex", "pace"): (0.047, 0.006, 0.071, 0.093),
    ("apex", "pronk"): (0.087, 0.038, 0.071, 0.028),
    ("apex", "trot"): (0.088, 0.014, 0.129, 0.024),
    ("apex", "canter"): (0.152, 0.031, 0.225, 0.045),
    ("amp", "pace"): (0.052, 0.037, 0.284, 0.028),
    ("amp", "pronk"): (0.052, 0.035, 0.434, 0.039),
    ("amp", "trot"): (0.0777, 0.009, 0.452, 0.037),
    ("amp", "canter"): (0.192, 0.029, 0.624, 0.071),
    ("motion_imitation", "pace"): (0.473, 0.018, 0.467, 0.092),
    ("motion_imitation", "pronk"): (0.9999, 0.0435, 0.9999, 0.044),
    ("motion_imitation", "trot"): (1.500, 0.053, 1.500, 0.034),
    ("motion_imitation", "canter"): (2.000, 0.049, 2.000, 0.010),
}


def best_epoch(metrics: Path) -> dict[str, float]:
    with metrics.open() as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{metrics} has no rows")
    best = min(rows, key=lambda r: float(r["vel_x_rms"]))
    last = rows[-1]
    return {
        "vel_x_rms": float(best["vel_x_rms"]),
        "height_rms": float(best["height_rms"]),
        "samples_M": float(last["env_steps"]) / 1e6,
        "wall_min": float(last["wall_time"]) / 60,
    }


def training_cells(results: Path) -> dict[tuple[str, str], dict[int, dict]]:
    """(method, gait) -> seed -> best epoch, from the committed runs and the recorded lost ones."""
    cells: dict[tuple[str, str], dict[int, dict]] = defaultdict(dict)
    for metrics in sorted((results / "runs").glob("*/*/*/metrics.csv")):
        seed, method, gait = (
            metrics.parent.name,
            metrics.parent.parent.name,
            metrics.parent.parent.parent.name,
        )
        if seed.isdigit() and gait in GAITS and method in METHODS:
            cells[method, gait][int(seed)] = best_epoch(metrics)
    recorded = results / "recorded_runs.json"
    if recorded.exists():
        for key, run in json.loads(recorded.read_text())["runs"].items():
            gait, method, seed = key.split("/")
            cells[method, gait].setdefault(int(seed), {"height_rms": float("nan"), **run})
    return cells


def sim2sim_cells(results: Path) -> dict[tuple[str, str, str], dict[int, dict]]:
    """(method, gait, engine) -> seed -> the deployment's metrics, from every sim2sim.json."""
    cells: dict[tuple[str, str, str], dict[int, dict]] = defaultdict(dict)
    for path in sorted(results.rglob("sim2sim.json")):
        for key, engines in json.loads(path.read_text()).items():
            env_name, method, seed = key.split("/")
            gait = env_name.split(".")[-1]
            for engine, metrics in engines.items():
                cells[method, gait, engine][int(seed)] = metrics
    return cells


def interval(values: list[float]) -> str:
    values = [v for v in values if np.isfinite(v)]
    if not values:
        return "—"
    if len(values) == 1:
        return f"{values[0]:.3f} (1)"
    mean, sem = float(np.mean(values)), float(stats.sem(values))
    return f"{mean:.3f} ± {stats.t.ppf(0.975, len(values) - 1) * sem:.3f} ({len(values)})"


def markdown(results: Path) -> str:
    training, deployed = training_cells(results), sim2sim_cells(results)
    header = "| method | error | " + " | ".join(f"{g} (paper)" for g in GAITS) + " |"
    rule = "|---|---|" + "---|" * len(GAITS)
    lines = [
        "## Training simulator (best epoch by vel_x_rms; mean ± 95 % t-interval (seeds))",
        "",
        header,
        rule,
    ]
    for method in METHODS:
        for column, name in ((0, "vel_x_rms"), (1, "height_rms")):
            cells = []
            for gait in GAITS:
                seeds = training.get((method, gait), {})
                paper = PAPER.get((method, gait))
                ours = interval([run[name] for run in seeds.values()])
                cells.append(f"{ours} ({paper[column]})" if paper else ours)
            lines.append(f"| {method} | {name} | " + " | ".join(cells) + " |")
    for engine in ("mujoco", "pybullet"):
        lines += [
            "",
            f"## Sim-to-sim: {engine} (the best agents from their ONNX files, 8 worlds × 500 steps)",
            "",
        ]
        lines += [header.replace("error", "error / falls"), rule]
        for method in METHODS:
            for column, name in ((2, "vel_x_rms"), (3, "height_rms")):
                cells = []
                for gait in GAITS:
                    seeds = deployed.get((method, gait, engine), {})
                    ours = interval([run[name] for run in seeds.values()])
                    if name == "vel_x_rms" and seeds:
                        ours += f", falls {np.mean([run['fall_rate'] for run in seeds.values()]):.2f}"
                    paper = PAPER.get((method, gait))
                    cells.append(f"{ours} ({paper[column]})" if paper else ours)
                lines.append(f"| {method} | {name} | " + " | ".join(cells) + " |")
    runs = [run for seeds in training.values() for run in seeds.values() if "samples_M" in run]
    if runs:
        lines += [
            "",
            f"Samples per run {min(r['samples_M'] for r in runs):.2f}-"
            f"{max(r['samples_M'] for r in runs):.2f} M "
            f"(the paper: 98 M for APEX); wall {min(r['wall_min'] for r in runs):.0f}-"
            f"{max(r['wall_min'] for r in runs):.0f} min per run on one core. The paper has no "
            "single-critic row (appendix A.6 shows it in a figure); its sim-to-sim engine is MuJoCo, "
            "our policies trained in MuJoCo, so PyBullet is the second engine here.",
        ]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("results", type=Path, help="the study's results folder (runs/, sim2sim.json files)")
    parser.add_argument("--out", type=Path, default=None, help="also write the table here")
    args = parser.parse_args()
    table = markdown(args.results)
    if args.out:
        args.out.write_text(table)
    print(table)


if __name__ == "__main__":
    main()

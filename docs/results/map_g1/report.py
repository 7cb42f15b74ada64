"""Issue 15's measured results: AMP and ADD on the G1 with and without wrist-force curricula (MAP's
Table 1 metrics, seed means ± std), under test forces the policies did not train on, and the
paper's curves (episode length, discriminator reward, discriminator loss).

    python docs/results/map_g1/report.py outputs/map_g1 --out docs/results/map_g1

Reads ``<root>/<method>_<forces>/<seed>/`` folders of ``mushroom_loco.experiments.map_g1`` runs
(metrics.csv; test_forces.json of finished runs).
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mushroom_loco.experiments.common.runner import read_metrics  # noqa: E402

TABLE_COLUMNS = (
    "episode_length",
    "body_pos_error",
    "pose_error",
    "root_pos_error",
    "root_vel_error",
    "end_effector_error",
)
CURVES = (
    ("episode_length", "evaluation episode length (s)"),
    ("train_episode_length", "training episode length (steps)"),
    ("style_reward", "discriminator reward"),
    ("disc_loss", "discriminator loss"),
    ("force_scale_z", "curriculum: wrist force |z| (N)"),
)


def load(root: Path, partial: bool = False) -> dict[str, dict[int, dict]]:
    """{config: {seed: {"rows": metrics rows, "test": test_forces.json or None}}} of the finished runs
    (``done``), or of every run with rows when ``partial``."""
    runs: dict[str, dict[int, dict]] = {}
    for metrics in sorted(root.glob("*/*/metrics.csv")):
        seed_dir = metrics.parent
        if not partial and not (seed_dir / "done").exists():
            continue
        rows = read_metrics(seed_dir)
        if not rows:
            continue
        test = seed_dir / "test_forces.json"
        runs.setdefault(seed_dir.parent.name, {})[int(seed_dir.name)] = {
            "rows": rows,
            "test": json.loads(test.read_text()) if test.exists() else None,
        }
    if not runs:
        raise SystemExit(f"no runs with metrics.csv under {root}")
    return runs


def mean_std(values: list[float]) -> str:
    values = [v for v in values if np.isfinite(v)]
    if not values:
        return "–"
    return f"{np.mean(values):.3f} ± {np.std(values):.3f}" if len(values) > 1 else f"{values[0]:.3f}"


def table1(runs: dict) -> list[dict]:
    """Last epoch of every seed (evaluated without forces), MAP's Table 1 columns."""
    out = []
    for config, seeds in runs.items():
        last = [s["rows"][-1] for s in seeds.values()]
        row = {"config": config, "seeds": len(last), "env_steps": int(min(r["env_steps"] for r in last))}
        row.update({c: mean_std([r.get(c, float("nan")) for r in last]) for c in TABLE_COLUMNS})
        out.append(row)
    return out


def test_table(runs: dict, metric: str) -> list[dict]:
    """``metric`` of each finished run's best agent under each test-force condition."""
    out = []
    for config, seeds in runs.items():
        tests = [s["test"] for s in seeds.values() if s["test"]]
        if not tests:
            continue
        row = {"config": config, "seeds": len(tests)}
        row.update({name: mean_std([t[name][metric] for t in tests]) for name in tests[0]})
        out.append(row)
    return out


class ZeroAction:
    """A policy that holds the PD centre (the clip's mean pose): what the metrics read without learning."""

    deterministic = True

    def draw_action(self, obs):
        return np.zeros((len(obs), 29))


def zero_action_row(n_envs: int = 16, n_steps: int = 300, seed: int = 200_000) -> dict:
    """MAP metrics of ``ZeroAction`` on UnitreeG1.walk without forces (RSI as in training)."""
    from mushroom_loco.environments.core.batched import BatchedLocoEnv
    from mushroom_loco.evaluation.map_metrics import MapEvaluator

    env = BatchedLocoEnv("UnitreeG1.walk", n_envs, seed=seed, n_threads=1)
    metrics = MapEvaluator(env, n_steps)(ZeroAction())
    env.close()
    row = {"config": "zero action (no learning)", "seeds": 1, "env_steps": 0}
    row.update({c: f"{metrics[c]:.3f}" for c in TABLE_COLUMNS})
    return row


def write(rows: list[dict], out: Path, name: str) -> str:
    if not rows:
        return "(no finished runs)"
    keys = list(rows[0])
    with (out / f"{name}.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, keys)
        writer.writeheader()
        writer.writerows(rows)
    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    lines += ["| " + " | ".join(str(v) for v in r.values()) + " |" for r in rows]
    text = "\n".join(lines)
    (out / f"{name}.md").write_text(text + "\n")
    return text


def curves(runs: dict, out: Path) -> Path:
    fig, axes = plt.subplots(1, len(CURVES), figsize=(4.3 * len(CURVES), 3.3))
    for ax, (column, title) in zip(axes, CURVES):
        for config, seeds in runs.items():
            series = [
                (
                    np.array([r["env_steps"] for r in s["rows"]]),
                    np.array([r.get(column, np.nan) for r in s["rows"]]),
                )
                for s in seeds.values()
            ]
            n = min(len(x) for x, _ in series)
            x = series[0][0][:n]
            y = np.array([v[:n] for _, v in series], dtype=float)
            mean = np.nanmean(y, axis=0)
            line = ax.plot(x / 1e6, mean, label=f"{config} ({len(series)})")[0]
            if len(series) > 1:
                ax.fill_between(x / 1e6, np.nanmin(y, 0), np.nanmax(y, 0), color=line.get_color(), alpha=0.15)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("samples (M)")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    path = out / "map_g1_curves.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("root", type=Path, help="folder of <method>_<forces>/<seed>/ runs")
    parser.add_argument("--out", type=Path, default=Path("docs/results/map_g1"))
    parser.add_argument("--partial", action="store_true", help="include runs that are not done yet")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    runs = load(args.root, args.partial)
    print("## Table 1 (last epoch, evaluated without forces)\n")
    print(write(table1(runs) + [zero_action_row()], args.out, "table1"))
    for metric in ("episode_length", "body_pos_error"):
        print(f"\n## {metric} under test forces (best agent)\n")
        print(write(test_table(runs, metric), args.out, f"test_forces_{metric}"))
    print(f"\nwrote {curves(runs, args.out)}")


if __name__ == "__main__":
    main()

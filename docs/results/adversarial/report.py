"""Issue 14's measured results: the adversarial baselines on the Go2 beside APEX at equal samples
(Table 2's metrics), their discriminator curves (the collapse signs: accuracy pinned near 1,
style reward falling), and the A1 comparison of AMP with GAILfO/VAILfO at equal steps.

    python docs/results/adversarial/report.py --go2 amp=outputs/adv/trot_amp/0 \\
        --go2 apex=outputs/apex_go2/gait___trot/method___apex/0 ... --budget 1228800 \\
        --a1 AMP=outputs/a1_amp/AMP/0 ... --out docs/results/adversarial
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mushroom_loco.experiments.common.runner import read_metrics  # noqa: E402

GO2_COLUMNS = ("vel_rms", "height_rms", "episode_length", "fall_rate", "forward_speed")
A1_COLUMNS = (
    "R_stochastic",
    "R_deterministic",
    "length_stochastic",
    "disc_acc_expert",
    "disc_acc_policy",
)


def parse_runs(items: list[str]) -> dict[str, list[dict]]:
    runs = {}
    for item in items:
        label, _, path = item.partition("=")
        rows = read_metrics(path)
        if not rows:
            raise SystemExit(f"no metrics.csv rows in {path}")
        runs[label] = rows
    return runs


def at_budget(rows: list[dict], budget: int) -> dict:
    """The last epoch row within ``budget`` samples (and the best vel_rms up to there)."""
    within = [r for r in rows if r["env_steps"] <= budget] or rows[:1]
    return within[-1]


def table(runs: dict[str, list[dict]], columns: tuple[str, ...], budget: int | None) -> list[dict]:
    out = []
    for label, rows in runs.items():
        row = at_budget(rows, budget) if budget else rows[-1]
        out.append(
            {"run": label, "env_steps": row["env_steps"], **{c: row.get(c, float("nan")) for c in columns}}
        )
    return out


def write(rows: list[dict], out: Path, name: str) -> str:
    keys = list(rows[0])
    with (out / f"{name}.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, keys)
        writer.writeheader()
        writer.writerows(rows)
    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    for r in rows:
        lines.append(
            "| " + " | ".join(f"{v:.3f}" if isinstance(v, float) else str(v) for v in r.values()) + " |"
        )
    return "\n".join(lines)


def curves(
    runs: dict[str, list[dict]], columns: tuple[str, ...], out: Path, name: str, x: str = "env_steps"
) -> None:
    fig, axes = plt.subplots(1, len(columns), figsize=(4.2 * len(columns), 3.2))
    for ax, column in zip(axes, columns):
        for label, rows in runs.items():
            points = [(r[x], r[column]) for r in rows if column in r]
            if points:
                ax.plot(*zip(*points), label=label)
        ax.set_xlabel(x)
        ax.set_title(column)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / f"{name}.png", dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--go2", action="append", default=[], help="label=run folder (metrics.csv)")
    parser.add_argument("--a1", action="append", default=[], help="label=run folder (metrics.csv)")
    parser.add_argument("--budget", type=int, default=None, help="compare the Go2 runs at this many samples")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--tag", default="", help="suffix of the Go2 file names, e.g. trot")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    if args.go2:
        go2 = parse_runs(args.go2)
        tag = f"_{args.tag}" if args.tag else ""
        print(write(table(go2, GO2_COLUMNS, args.budget), args.out, f"go2_table{tag}"))
        curves(go2, ("vel_rms", "height_rms", "episode_length"), args.out, f"go2_curves{tag}")
        adversarial = {k: v for k, v in go2.items() if "disc_acc_expert" in v[0]}
        if adversarial:
            curves(
                adversarial,
                ("disc_acc_expert", "disc_acc_policy", "style_reward", "disc_loss"),
                args.out,
                f"go2_discriminator{tag}",
            )
    if args.a1:
        a1 = parse_runs(args.a1)
        print(write(table(a1, A1_COLUMNS, None), args.out, "a1_table"))
        curves(a1, ("R_stochastic", "disc_acc_expert", "disc_acc_policy"), args.out, "a1_curves")


if __name__ == "__main__":
    main()

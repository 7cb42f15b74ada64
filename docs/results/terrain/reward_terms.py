"""What each reward term pays per second of a training episode, epoch by epoch, for APEX runs (terrain
or flat): why a policy that walked gives up walking as the action prior fades.

metrics.csv's ``episode_reward_<term>`` is a term's weighted sum over a training episode (weights
include the control step); divided by the episode's seconds it is the rate the term pays, which
compares a short walking episode with a long standing one. Beside it: the prior's weight, the
evaluation's forward speed against its command, and the velocity kernel exp(−(v* − v)² / σ) at that
speed (σ 0.25, legged_gym's): what tracking the command can pay at the speed the policy reaches.

    python docs/results/terrain/reward_terms.py RUN_DIR [RUN_DIR ...] --out DIR [--epochs 1,10,15,30]
"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CONTROL_DT = 0.02  # s per control step of the Go2 tasks (50 Hz)
TRACKING_SIGMA = 0.25
PREFIX = "episode_reward_"


def read_rows(run_dir: Path) -> list[dict[str, float]]:
    with open(run_dir / "metrics.csv") as f:
        return [
            {k: float(v) if v not in ("", None) else math.nan for k, v in row.items()}
            for row in csv.DictReader(f)
        ]


def rates(row: dict[str, float]) -> dict[str, float]:
    """Each term's pay per second of the epoch's training episodes."""
    seconds = row["train_episode_length"] * CONTROL_DT
    return {k[len(PREFIX) :]: row[k] / seconds for k in row if k.startswith(PREFIX)}


def kernel(row: dict[str, float]) -> float:
    return math.exp(-((row["command_speed"] - row["forward_speed"]) ** 2) / TRACKING_SIGMA)


def table(name: str, rows: list[dict[str, float]], epochs: list[int]) -> list[str]:
    terms = list(rates(rows[0]))
    lines = [
        f"### {name}",
        "",
        "| epoch | prior w | episode s | forward / command (m/s) | kernel | "
        + " | ".join(terms)
        + " | sum |",
        "|---" * (6 + len(terms)) + "|",
    ]
    for row in rows:
        if int(row["epoch"]) not in epochs:
            continue
        r = rates(row)
        lines.append(
            f"| {int(row['epoch'])} | {row['action_prior_weight']:.2f} | "
            f"{row['train_episode_length'] * CONTROL_DT:.1f} | {row['forward_speed']:.2f} / "
            f"{row['command_speed']:.2f} | {kernel(row):.3f} | "
            + " | ".join(f"{r[t]:+.3f}" for t in terms)
            + f" | {sum(r.values()):+.3f} |"
        )
    return lines + [""]


def plot(runs: dict[str, list[dict[str, float]]], out: Path) -> None:
    terms = sorted({t for rows in runs.values() for t in rates(rows[0])})
    fig, axes = plt.subplots(len(runs), 1, figsize=(9, 3.2 * len(runs)), squeeze=False, sharex=True)
    for ax, (name, rows) in zip(axes[:, 0], runs.items()):
        epochs = [row["epoch"] for row in rows]
        for i, term in enumerate(terms):  # one colour per term in every panel
            if PREFIX + term in rows[0]:
                ax.plot(epochs, [rates(row)[term] for row in rows], color=plt.cm.tab20(i), label=term)
        ax.plot(epochs, [row["action_prior_weight"] for row in rows], "k--", label="prior weight")
        ax.set_title(name, fontsize=9)
        ax.set_ylabel("reward / s")
        ax.axhline(0.0, color="grey", lw=0.5)
    handles = {
        h.get_label(): h for ax in axes[:, 0] for h in ax.get_lines() if not h.get_label().startswith("_")
    }
    fig.legend(handles.values(), handles.keys(), fontsize=7, ncol=4, loc="upper center")
    axes[-1, 0].set_xlabel("epoch")
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(out, dpi=110)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run folders holding metrics.csv")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--epochs", default="1,5,10,15,20,25,30", help="epochs listed in the table")
    args = parser.parse_args()
    epochs = [int(e) for e in args.epochs.split(",")]
    runs = {str(run): read_rows(run) for run in args.runs}
    args.out.mkdir(parents=True, exist_ok=True)
    lines = [line for name, rows in runs.items() for line in table(name, rows, epochs)]
    (args.out / "reward_terms.md").write_text("\n".join(lines))
    plot(runs, args.out / "reward_terms.png")
    print("\n".join(lines))


if __name__ == "__main__":
    main()

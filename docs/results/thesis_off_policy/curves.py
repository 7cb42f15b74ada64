"""The off-policy runs' learning curves beside the thesis's bar, as the thesis plots them: R and the
episode length (deterministic and stochastic policy) against environment steps, one line per run
folder, grouped by algorithm (its colour), and steps to R >= 900 / 980 per run as a table. Runs of
one task per figure (the title names it).

    python docs/results/thesis_off_policy/curves.py docs/results/thesis_off_policy/runs/* \
        --out docs/results/thesis_off_policy
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

THESIS_STEPS_TO_980 = 3.03e6  # VAILfO-TRPO, stochastic, mean over 3 seeds (docs/results/thesis)
BARS = (900.0, 980.0)


def read_run(folder: Path) -> tuple[str, list[dict], str]:
    """The run's algorithm label, metrics rows and task (straight | 8dir | 8dir_any_yaw)."""
    config = json.loads((folder / "config.json").read_text())
    task = config.get("env_name", "UnitreeA1.straight.torque").split(".")[1]
    label = config.get("algorithm", "DACfO")  # the first runs predate the option: DACfO
    if config.get("sac_absorbing_value", "learned") != "learned":
        label += f" ({config['sac_absorbing_value']} absorbing value)"
    if config.get("heading_frame"):
        label += ", heading frame"
    if config.get("init_agent"):
        label += ", warm start"
    with (folder / "metrics.csv").open() as f:
        rows = [{k: float(v) for k, v in row.items() if v not in ("", None)} for row in csv.DictReader(f)]
    return label, rows, task


def first_step(rows: list[dict], column: str, bar: float) -> float | None:
    return next((row["env_steps"] for row in rows if row.get(column, float("-inf")) >= bar), None)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", type=Path, nargs="+", help="run folders (config.json, metrics.csv)")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--name", default="curves.png", help="the figure's file name in --out")
    args = parser.parse_args()
    runs = [(folder, *read_run(folder)) for folder in args.runs]
    colours = {label: f"C{k}" for k, label in enumerate(dict.fromkeys(label for _, label, _, _ in runs))}
    tasks = sorted({task for _, _, _, task in runs})
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5), sharex=True, sharey="row")
    for column, policy in enumerate(("deterministic", "stochastic")):
        for _, label, rows, _ in runs:
            steps = [row["env_steps"] / 1e6 for row in rows]
            for row_index, key in enumerate(("R", "length")):
                axes[row_index, column].plot(
                    steps, [row[f"{key}_{policy}"] for row in rows], color=colours[label], lw=1.2, label=label
                )
        axes[0, column].axhline(980.0, color="k", ls="--", lw=0.8)
        if tasks == ["straight"]:  # standing still on the 0.51 m/s goal
            axes[0, column].axhline(771.0, color="grey", ls=":", lw=0.8)
        axes[0, column].set(title=f"{policy} policy")
        axes[1, column].set(xlabel="environment steps (M)")
        for axis in axes[:, column]:
            axis.grid(alpha=0.3)
    axes[0, 0].set_ylabel("R (the thesis's return, 1000 steps)")
    axes[1, 0].set_ylabel("episode length (steps; 1000 = no fall)")
    handles = {label: h for h, label in zip(*axes[0, 0].get_legend_handles_labels())}
    axes[0, 1].legend(handles.values(), handles.keys(), loc="lower right", fontsize=8)
    fig.suptitle(
        f"A1 {', '.join(tasks)}, torque control, pure imitation (no task reward); dashed: R = 980"
        + (", dotted: standing still" if tasks == ["straight"] else "")
        + "\nthe thesis's VAILfO-TRPO reaches 980 (stoch.) on the straight task at "
        + f"{THESIS_STEPS_TO_980 / 1e6:.2f} M steps",
        fontsize=10,
    )
    fig.tight_layout()
    args.out.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out / args.name, dpi=110)
    lines = [
        "| run | algorithm | steps | "
        + " | ".join(f"to R ≥ {b:.0f} ({p[:4]}.)" for b in BARS for p in ("det", "sto"))
        + " |",
        "|---|---|---|" + "---|" * 2 * len(BARS),
    ]
    for folder, label, rows, _ in runs:
        cells = []
        for bar in BARS:
            for policy in ("deterministic", "stochastic"):
                step = first_step(rows, f"R_{policy}", bar)
                cells.append("—" if step is None else f"{step / 1e3:.0f} k")
        lines.append(
            f"| {folder.name} | {label} | {rows[-1]['env_steps'] / 1e3:.0f} k | " + " | ".join(cells) + " |"
        )
    print("\n".join(lines))


if __name__ == "__main__":
    main()

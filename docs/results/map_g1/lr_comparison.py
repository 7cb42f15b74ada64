"""Which learning-rate schedule for MAP's [1024, 512] nets? ADD on the G1 without forces under five
schedules (the launcher's ``lr`` grid), seed means over the first 8 epochs (262 k samples; issue 29).

    python docs/results/map_g1/lr_comparison.py outputs/map_g1 --study docs/results/map_g1/runs \
        --out docs/results/map_g1/lr

Reads ``<root>/lr_<schedule>/<seed>/metrics.csv``; the study's own runs (``<study>/add_none_<seed>.csv``,
KL-adaptive from 1e-4, the same command but longer) stand for ``adaptive1e-4`` (their first 8 epochs).
Writes lr_comparison.md, lr_comparison.png and each run's rows as ``<schedule>_<seed>.csv``.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mushroom_loco.experiments.common.runner import read_metrics  # noqa: E402

N_EPOCHS = 8
SCHEDULES = ("adaptive1e-4", "fixed1e-4", "fixed3e-4", "fixed1e-3", "adaptive_kl0.05")
KEPT = (
    "epoch",
    "env_steps",
    "lr",
    "kl",
    "action_std",
    "train_episode_length",
    "episode_length",
    "style_reward",
)


def read_csv(path: Path) -> list[dict]:
    with path.open() as f:
        return [
            {k: float(v) if v not in ("", None) else np.nan for k, v in row.items()}
            for row in csv.DictReader(f)
        ]


def load(root: Path, study: Path) -> dict[str, dict[int, list[dict]]]:
    runs: dict[str, dict[int, list[dict]]] = {name: {} for name in SCHEDULES}
    for path in sorted(study.glob("add_none_*.csv")):
        runs["adaptive1e-4"][int(path.stem.rsplit("_", 1)[1])] = read_csv(path)[:N_EPOCHS]
    for name in SCHEDULES:
        for seed_dir in sorted((root / f"lr_{name}").glob("[0-9]*")):
            rows = read_metrics(seed_dir)
            if len(rows) >= N_EPOCHS:
                runs[name][int(seed_dir.name)] = rows[:N_EPOCHS]
    return {name: seeds for name, seeds in runs.items() if seeds}


def column(seeds: dict[int, list[dict]], key: str) -> np.ndarray:
    """(n_seeds, N_EPOCHS) of ``key``."""
    return np.array([[row.get(key, np.nan) for row in rows] for rows in seeds.values()], dtype=float)


def mean_std(values: np.ndarray, digits: int = 2) -> str:
    values = values[np.isfinite(values)]
    if values.size == 0:
        return "–"
    if values.size == 1:
        return f"{values[0]:.{digits}f}"
    return f"{values.mean():.{digits}f} ± {values.std(ddof=1):.{digits}f}"


def table(runs: dict) -> str:
    lines = [
        "| schedule | seeds | training episode length (steps), epochs 1-8 (seed mean) | "
        "evaluation episode length at 262 k (s) | lr at the end | mean KL per update | action std at the end |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, seeds in runs.items():
        train = np.nanmean(column(seeds, "train_episode_length"), axis=0)
        kl = np.nanmean(column(seeds, "kl"), axis=1)
        lines.append(
            f"| {name} | {len(seeds)} | {' '.join(f'{v:.1f}' for v in train)} | "
            f"{mean_std(column(seeds, 'episode_length')[:, -1])} | "
            f"{mean_std(column(seeds, 'lr')[:, -1], 6)} | {mean_std(kl, 4)} | "
            f"{mean_std(column(seeds, 'action_std')[:, -1])} |"
        )
    return "\n".join(lines)


def plot(runs: dict, out: Path) -> Path:
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.4))
    for name, seeds in runs.items():
        steps = column(seeds, "env_steps")[0] / 1e3
        for ax, key in zip(axes, ("train_episode_length", "episode_length", "lr")):
            values = column(seeds, key)
            mean = np.nanmean(values, axis=0)
            (line,) = ax.plot(steps, mean, label=f"{name} ({len(seeds)})")
            if len(seeds) > 1:
                ax.fill_between(
                    steps, np.nanmin(values, 0), np.nanmax(values, 0), color=line.get_color(), alpha=0.15
                )
    axes[0].set(xlabel="samples (k)", ylabel="steps", title="training episode length")
    axes[1].set(xlabel="samples (k)", ylabel="s", title="evaluation episode length")
    axes[2].set(xlabel="samples (k)", ylabel="lr", title="learning rate", yscale="log")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    path = out / "lr_comparison.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("root", type=Path, help="folder of the lr_<schedule> runs")
    parser.add_argument("--study", type=Path, required=True, help="folder of the study's add_none_<seed>.csv")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    runs = load(args.root, args.study)
    if not runs:
        raise SystemExit(f"no finished lr runs under {args.root}")
    for name, seeds in runs.items():
        for seed, rows in seeds.items():
            with (args.out / f"{name}_{seed}.csv").open("w", newline="") as f:
                writer = csv.DictWriter(f, KEPT, extrasaction="ignore")
                writer.writeheader()
                writer.writerows([{k: row.get(k, "") for k in KEPT} for row in rows])
    text = table(runs)
    (args.out / "lr_comparison.md").write_text(text + "\n")
    plot(runs, args.out)
    print(text)


if __name__ == "__main__":
    main()

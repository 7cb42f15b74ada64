"""Issue 16's table and curves from run folders: steps and wall minutes to R >= 900 and >= 980,
best R (mean ± 95 % t-interval over seeds), and at the best epoch the forward speed and the
touchdowns per foot per second (the expert trots at ~2).

    python docs/results/time_to_walk/report.py --out docs/results/time_to_walk \
        "faithful=outputs/time_to_walk/faithful" "fast=outputs/time_to_walk/fast" ...

Each LABEL=FOLDER holds one sub-folder per seed (``<results_dir>/<seed>/metrics.csv``). Runs of
the thesis experiment (``imitation``) give two rows and two line styles, ``R_deterministic`` and
``R_stochastic`` (the thesis's pick: "we only evaluate the stochastic policies"); fast runs one,
``R`` (deterministic, 1000 steps from dataset starts).
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np
from scipy import stats

THRESHOLDS = (900.0, 980.0)


def read_rows(path: Path) -> list[dict[str, float]]:
    with path.open() as f:
        return [
            {k: float(v) if v not in ("", "nan") else float("nan") for k, v in row.items()}
            for row in csv.DictReader(f)
        ]


def r_columns(rows: list[dict]) -> tuple[str, ...]:
    return ("R",) if "R" in rows[0] else ("R_deterministic", "R_stochastic")


def column_label(label: str, column: str) -> str:
    return f"{label}, stochastic R" if column == "R_stochastic" else label


def run_summary(rows: list[dict], column: str) -> dict[str, float]:
    r = np.array([row[column] for row in rows])
    steps = np.array([row["env_steps"] for row in rows])
    wall = np.array([row["wall_time"] for row in rows]) / 60.0
    best = int(np.nanargmax(r))
    out = {
        "best_R": float(r[best]),
        "best_steps": float(steps[best]),
        "epochs": len(rows),
        "steps": float(steps[-1]),
    }
    for threshold in THRESHOLDS:
        hit = np.flatnonzero(r >= threshold)
        out[f"steps_to_{threshold:.0f}"] = float(steps[hit[0]]) if len(hit) else float("nan")
        out[f"minutes_to_{threshold:.0f}"] = float(wall[hit[0]]) if len(hit) else float("nan")
    for key in ("forward_speed", "touchdowns_per_s", "episode_length", "length_deterministic"):
        if key in rows[best]:
            out[key] = rows[best][key]
    return out


def mean_ci(values: list[float]) -> str:
    values = np.asarray(values, dtype=float)
    done = values[np.isfinite(values)]
    if len(done) == 0:
        return "not reached" if len(values) else "–"
    text = f"{done.mean():.3g}"
    if len(done) > 1:
        half = stats.t.ppf(0.975, len(done) - 1) * done.std(ddof=1) / np.sqrt(len(done))
        text += f" ± {half:.2g}"
    if len(done) < len(values):
        text += f" ({len(done)}/{len(values)} seeds)"
    return text


def table(configs: dict[str, Path]) -> tuple[str, list[dict]]:
    lines = [
        "| configuration | seeds | steps run | best R | steps to R≥900 | min to R≥900 | steps to R≥980 "
        "| min to R≥980 | speed at best (m/s) | touchdowns/s/foot at best |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    records = []
    for label, folder in configs.items():
        by_column: dict[str, list[dict]] = {}
        for metrics in sorted(folder.glob("*/metrics.csv")):
            rows = read_rows(metrics)
            for column in r_columns(rows) if rows else ():
                name = column_label(label, column)
                by_column.setdefault(name, []).append(run_summary(rows, column))
                records.append({"configuration": name, "seed": metrics.parent.name, **by_column[name][-1]})
        lines += [_row(name, summaries) for name, summaries in by_column.items()]
    return "\n".join(lines) + "\n", records


def _cell(summaries: list[dict], key: str, scale: float = 1.0, unit: str = "") -> str:
    if not any(key in s for s in summaries):
        return "–"  # not measured by this experiment
    text = mean_ci([s.get(key, float("nan")) / scale for s in summaries])
    if text == "not reached" or not unit:
        return text
    return text.replace(" (", f" {unit} (", 1) if "(" in text else f"{text} {unit}"


def _row(label: str, summaries: list[dict]) -> str:
    cells = [
        _cell(summaries, "steps", 1e6, "M"),
        _cell(summaries, "best_R"),
        _cell(summaries, "steps_to_900", 1e6, "M"),
        _cell(summaries, "minutes_to_900"),
        _cell(summaries, "steps_to_980", 1e6, "M"),
        _cell(summaries, "minutes_to_980"),
        _cell(summaries, "forward_speed"),
        _cell(summaries, "touchdowns_per_s"),
    ]
    return f"| {label} | {len(summaries)} | " + " | ".join(cells) + " |"


def curves(configs: dict[str, Path], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    for label, folder in configs.items():
        color = None
        for k, metrics in enumerate(sorted(folder.glob("*/metrics.csv"))):
            rows = read_rows(metrics)
            if not rows:
                continue
            x = [row["env_steps"] / 1e6 for row in rows]
            for column in r_columns(rows):
                (line,) = ax.plot(
                    x,
                    [row[column] for row in rows],
                    color=color,
                    lw=1,
                    ls="--" if column == "R_stochastic" else "-",
                    label=column_label(label, column) if k == 0 else None,
                )
                color = line.get_color()
    ax.axhline(771, color="gray", ls=":", lw=1, label="stays put (771)")
    ax.axhline(980, color="black", ls="--", lw=0.8, label="R = 980")
    ax.set_xlabel("env steps (M)")
    ax.set_ylabel("R (deterministic; dashed: stochastic)")
    ax.set_ylim(0, 1000)
    ax.set_title("R per run (each seed a line)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def zoo_table() -> str:
    """The shipped policies' cards as a table (metrics measured by ``zoo.export``: 16 worlds × 1000 steps)."""
    from mushroom_loco.zoo import ZOO

    lines = [
        "| policy | env | trained | R (mean / min over worlds) | speed (m/s) | touchdowns/s/foot (expert) |",
        "|---|---|---|---|---|---|",
    ]
    for name in ZOO.names():
        entry = ZOO.get(name)
        m, t = entry.metrics, entry.training
        expert = np.mean(entry.expert_gait.get("touchdowns_per_s", [np.nan]))
        steps = t.get("env_steps_to_best", 0) / 1e6
        lines.append(
            f"| {name} | {entry.env_name} | {t.get('experiment')}, {steps:.2f} M steps "
            f"| {m['R']:.1f} / {m['R_min']:.1f} | {m['forward_speed']:.2f} "
            f"| {m['touchdowns_per_s']:.2f} ({expert:.2f}) |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("configs", nargs="*", help="LABEL=FOLDER")
    parser.add_argument("--zoo", action="store_true", help="write zoo.md, the shipped policies' table")
    parser.add_argument("--out", type=Path, default=Path("docs/results/time_to_walk"))
    parser.add_argument("--name", default="table")
    args = parser.parse_args(argv)
    if args.zoo:
        text = zoo_table()
        (args.out / "zoo.md").write_text(text)
        print(text)
        return 0
    configs = dict(item.split("=", 1) for item in args.configs)
    configs = {label: Path(folder) for label, folder in configs.items()}
    text, records = table(configs)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / f"{args.name}.md").write_text(text)
    if records:
        keys = list(dict.fromkeys(k for r in records for k in r))
        with (args.out / f"{args.name}.csv").open("w", newline="") as f:
            writer = csv.DictWriter(f, keys)
            writer.writeheader()
            writer.writerows(records)
    curves(configs, args.out / f"{args.name}_curves.png")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

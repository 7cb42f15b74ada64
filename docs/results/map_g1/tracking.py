"""Can the G1 references be walked? DeepMimic tracking policies (``--method deepmimic``) judged over
the whole clip, and their learning curves (issue 29).

    python docs/results/map_g1/tracking.py outputs/map_g1/deepmimic_walk --out docs/results/map_g1/tracking

Each RUN is a folder of seed folders of ``mushroom_loco.experiments.map_g1`` runs. The best agent of
every seed (by evaluation episode length) is run deterministically for the clip's whole length
(``MapEvaluator`` with n_steps = the clip's frames; the env's horizon is raised to match) from two
kinds of start: random clip frames in the clip's state (RSI, as in training) and the clip's first
frame. A world "tracks the clip" when it neither falls nor leaves the pose-error bound (1 m) for the
whole window. Writes tracking.md, tracking.json and tracking_curves.png.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mushroom_loco.algorithms.ppo import BatchedPPO  # noqa: E402
from mushroom_loco.environments.core.batched import BatchedLocoEnv  # noqa: E402
from mushroom_loco.environments.tasks.unitree_g1 import G1_TASKS  # noqa: E402
from mushroom_loco.evaluation.map_metrics import MapEvaluator  # noqa: E402
from mushroom_loco.experiments.common.runner import read_metrics  # noqa: E402
from mushroom_loco.experiments.map_g1 import evaluation_env_options  # noqa: E402

SEED_OFFSET = 300_000  # fresh worlds: neither the training nor the per-epoch evaluation ones
COLUMNS = (
    "episode_length",
    "fall_rate",
    "body_pos_error",
    "pose_error",
    "root_pos_error",
    "end_effector_error",
)


def whole_clip(agent, env_name: str, options: dict, n_worlds: int, seed: int, rsi: bool) -> dict:
    """``MapEvaluator`` metrics over the clip's whole length; ``tracked`` = 1 − fall_rate."""
    env = BatchedLocoEnv(env_name, n_worlds, seed=seed, reference_state_init=rsi, **options)
    n_steps = int(env.core.pieces.task_parts["reference"].length)
    metrics = MapEvaluator(env, n_steps)(agent)
    env.close()
    metrics.update(window_s=n_steps * env.dt, tracked=1.0 - metrics["fall_rate"])
    return metrics


def evaluate_run(seed_dir: Path, n_worlds: int) -> dict:
    config = json.loads((seed_dir / "config.json").read_text())
    rows = read_metrics(seed_dir)
    best = json.loads((seed_dir / "best.json").read_text()) if (seed_dir / "best.json").exists() else {}
    at_best = next((r for r in rows if int(r["epoch"]) == int(best.get("epoch", -1))), rows[-1])
    agent = BatchedPPO.load(seed_dir / "agent_best.pt")
    env_name, options = config.get("env_name", "UnitreeG1.walk"), evaluation_env_options(config)
    seed = int(config.get("seed", 0)) + SEED_OFFSET
    return {
        "clip": config.get("clip") or G1_TASKS.get(env_name.split(".")[1]).clip,
        "seed": int(config.get("seed", 0)),
        "best_epoch": int(best.get("epoch", rows[-1]["epoch"])),
        "env_steps": int(at_best["env_steps"]),  # the best agent's, not the run's total
        "wall_min": float(at_best["wall_time"]) / 60.0,
        "run_env_steps": int(rows[-1]["env_steps"]),
        "best": best,
        "rsi": whole_clip(agent, env_name, options, n_worlds, seed, rsi=True),
        "first_frame": whole_clip(agent, env_name, options, n_worlds, seed, rsi=False),
        "curve": {
            "env_steps": [int(r["env_steps"]) for r in rows],
            "episode_length": [float(r["episode_length"]) for r in rows],
            "imitation": [float(r.get("mean_reward_imitation", np.nan)) for r in rows],
        },
    }


def table(results: list[dict]) -> str:
    head = (
        "| clip | seed | best epoch | samples to it | wall (min) | start | window (s) | tracked | "
        "episode length (s) | "
        "body pos err (m) | pose err (rad) | root pos err (m) | end-effector err (m) |"
    )
    lines = [head, "|" + "---|" * 13]
    for r in results:
        for start in ("rsi", "first_frame"):
            m = r[start]
            lines.append(
                f"| {r['clip']} | {r['seed']} | {r['best_epoch']} | {r['env_steps']:,} | "
                f"{r['wall_min']:.0f} | "
                f"{'random frame' if start == 'rsi' else 'frame 0'} | {m['window_s']:.1f} | "
                f"{m['tracked']:.2f} | {m['episode_length']:.2f} | {m['body_pos_error']:.3f} | "
                f"{m['pose_error']:.3f} | {m['root_pos_error']:.3f} | {m['end_effector_error']:.3f} |"
            )
    return "\n".join(lines)


def curves(results: list[dict], out: Path) -> Path:
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.3))
    for r in results:
        label = f"{r['clip']} seed {r['seed']}"
        steps = np.array(r["curve"]["env_steps"]) / 1e6
        axes[0].plot(steps, r["curve"]["episode_length"], label=label)
        axes[1].plot(steps, r["curve"]["imitation"], label=label)
    axes[0].set(xlabel="samples (M)", ylabel="evaluation episode length (s)", title="10 s windows, RSI")
    axes[1].set(xlabel="samples (M)", ylabel="DeepMimic reward per step", title="training")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    path = out / "tracking_curves.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("runs", nargs="+", type=Path, help="folders of seed folders")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--worlds", type=int, default=16)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    seed_dirs = sorted(d for run in args.runs for d in run.iterdir() if (d / "agent_best.pt").exists())
    if not seed_dirs:
        raise SystemExit(f"no seed folder with agent_best.pt under {args.runs}")
    results = [evaluate_run(d, args.worlds) for d in seed_dirs]
    text = table(results)
    (args.out / "tracking.md").write_text(text + "\n")
    (args.out / "tracking.json").write_text(json.dumps(results, indent=1))
    curves(results, args.out)
    print(text)


if __name__ == "__main__":
    main()

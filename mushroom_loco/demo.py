"""The README's main job: the thesis pipeline end to end at a small budget.

1. generate a short A1 straight-walk dataset with the MPC expert (MuJoCo, 2 noise seeds);
2. train GAILfO (TRPO) on ``UnitreeA1.straight.torque`` for 2 seeds with the vector core;
3. write seed-averaged curves, a results table, the foot-height (gait) plot and a video of the
   best agent;
4. play the A1 policy shipped in the model zoo (``mushroom_loco.zoo``, trained with the fast
   configuration): a video and the foot-height plot of a robot that walks, with its R, speed and
   touchdown frequency beside the expert's; then print where everything is.

    python -m mushroom_loco.demo [--out outputs/demo] [--epochs 6] [--full]

``--full`` runs the thesis's full-length grids locally instead (launchers/a1_irl, days of compute).
"""

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

from mushroom_loco.utils.command_line import output_location

os.environ.setdefault("MUJOCO_GL", "egl")

from mushroom_loco.algorithms import GAILfO  # noqa: E402
from mushroom_loco.datasets import save_dataset  # noqa: E402
from mushroom_loco.environments import LocoEnv  # noqa: E402
from mushroom_loco.experiments.imitation import experiment  # noqa: E402
from mushroom_loco.expert_generation.pipeline import GenerationConfig, generate  # noqa: E402
from mushroom_loco.plotting import plot_grid_curves, results_table  # noqa: E402
from mushroom_loco.plotting.gait import gait_report  # noqa: E402
from mushroom_loco.utils.files import atomic_path  # noqa: E402
from mushroom_loco.zoo import load_policy  # noqa: E402

ENV = "UnitreeA1.straight.torque"
ZOO_POLICY = "a1_straight"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--out", type=output_location, default=Path("outputs/demo"))
    parser.add_argument("--epochs", type=int, default=6)
    parser.add_argument("--steps-per-epoch", type=int, default=20_000)
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument(
        "--full", action="store_true", help="run the full-length thesis grids (launchers/a1_irl)"
    )
    args = parser.parse_args(argv)
    if args.full:
        launcher = Path(__file__).resolve().parents[1] / "launchers" / "a1_irl" / "launcher.py"
        return subprocess.call([sys.executable, str(launcher), "--grid", "all", "--local"])

    t0 = time.perf_counter()
    out = args.out
    expert_path = out / "expert_straight.npz"
    if not expert_path.exists():
        print("1/4 generating MPC demonstrations (MuJoCo, straight, 2 noise seeds × 20 s)")
        dataset, _ = generate(
            GenerationConfig(directions=(0.0,), n_noise_seeds=2, samples_per_trajectory=10_000)
        )
        save_dataset(dataset, expert_path)
    runs = out / "runs" / "algorithm__GAILfO"
    for seed in range(args.seeds):
        print(
            f"2/4 training GAILfO, seed {seed} "
            f"({args.epochs} epochs x {args.steps_per_epoch} steps, 8 worlds)"
        )
        experiment(
            env_name=ENV,
            algorithm="GAILfO",
            dataset_path=str(expert_path),
            n_epochs=args.epochs,
            n_steps_per_epoch=args.steps_per_epoch,
            n_steps_per_fit=1000,
            n_eval_episodes=4,
            n_worlds=8,
            checkpoint_every=2,
            seed=seed,
            results_dir=str(runs),
        )
    print("3/4 plots, table, gait and video")
    plots = out / "plots"
    figures = [
        p
        for column in ("R_deterministic", "length_deterministic")
        for p in plot_grid_curves(out / "runs", plots, column)
    ]
    table = results_table(out / "runs")
    with atomic_path(plots / "results.md") as tmp:
        tmp.write_text(table)
    agent = GAILfO.load(runs / "0" / "agent_best.msh")
    report = gait_report(agent, LocoEnv.make(ENV, seed=123), plots, n_steps=500)
    print(f"4/4 the shipped policy {ZOO_POLICY!r} (model zoo): video, foot heights, gait numbers")
    zoo = play_zoo_policy(ZOO_POLICY, out / "zoo")
    print(table)
    print(zoo["summary"])
    for path in [*figures, plots / "results.md", report["foot_heights"], report["video"], *zoo["files"]]:
        print("wrote", path)
    print(f"done in {time.perf_counter() - t0:.0f} s")
    return 0


def play_zoo_policy(name: str, out_dir: Path, n_steps: int = 500) -> dict:
    """Video and foot heights of a zoo policy's deterministic episode, and its gait numbers (R over
    1000 steps of 4 worlds, speed, touchdowns per foot) beside those of its expert."""
    policy = load_policy(name)
    env = LocoEnv.make(policy.entry.env_name, seed=123, **policy.env_options())
    report = gait_report(policy.agent, env, out_dir, n_steps=n_steps)
    metrics = policy.evaluate(n_worlds=4)
    rates = policy.entry.expert_gait.get("touchdowns_per_s")
    expert = sum(rates) / len(rates) if rates else None
    summary = (
        f"zoo {name}: R {metrics['R']:.1f} over {metrics['episode_length']:.0f} steps, "
        f"{metrics['forward_speed']:.2f} m/s, {metrics['touchdowns_per_s']:.2f} touchdowns/s per foot"
        + (f" (expert {expert:.2f})" if expert else "")
    )
    with atomic_path(out_dir / "metrics.json") as tmp:
        tmp.write_text(json.dumps(metrics, indent=1))
    return {"summary": summary, "files": [report["foot_heights"], report["video"], out_dir / "metrics.json"]}


if __name__ == "__main__":
    sys.exit(main())

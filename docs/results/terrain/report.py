"""A terrain run's report (issue 27): success, distance, falls and the gait per fixed tile
(``TerrainEvaluator``: stairs up and down, or slopes up and down, at chosen levels), the same
agent's gait on flat ground beside it, the curriculum levels over training, and a video per tile.

    python docs/results/terrain/report.py \\
        outputs/apex_terrain/terrain___stairs/gait___trot/init___flat_apex/0 \\
        --out docs/results/terrain/trot_stairs --levels 2,4,5,7 [--agent agent_best.pt] [--video]

``--command V`` asks every world for V m/s forward, no yaw (a policy trained on sampled commands is
judged at one speed; one trained on its clip's is asked a speed it never saw). ``--agent`` may name
an agent file outside the run (e.g. the flat-ground policy it started from) to measure the same
tiles before fine-tuning.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: offscreen videos without a display

from mushroom_loco.algorithms.ppo import BatchedPPO
from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.mdp.terrain_curriculum import TERRAIN_PRESETS, TerrainCurriculum
from mushroom_loco.evaluation.footfalls import contact_statistics
from mushroom_loco.evaluation.gait import gait_metrics, mean_gait_metrics
from mushroom_loco.evaluation.terrain import TILE_GAIT_KEYS, TerrainEvaluator
from mushroom_loco.experiments.apex import evaluation_env_options
from mushroom_loco.plotting.gait import gait_report


def step_size(terrain: str, kind: str, level: int) -> str:
    """The tile's feature at a level, in words (step height or slope angle)."""
    config = TERRAIN_PRESETS[terrain]
    difficulty = config.difficulty(level)
    if kind.startswith("stairs"):
        return f"{100 * config.at('step_height', difficulty):.1f} cm steps"
    if kind.startswith("slope"):
        return f"{np.degrees(np.arctan(config.at('slope', difficulty))):.1f}°"
    return f"difficulty {difficulty:.2f}"


def flat_gait(agent, env_name: str, options: dict, n_worlds: int, n_steps: int, seed: int) -> dict:
    """The gait numbers and pairing of the same deterministic policy on flat ground."""
    flat = {k: v for k, v in options.items() if not k.startswith("terrain")}
    env = BatchedLocoEnv(env_name, n_worlds, seed=seed, n_threads=1, **flat)
    env.set_training_progress(action_prior_weight=0.0)
    agent.deterministic = True
    obs, _ = env.reset()
    core, feet = env.core, env.core.robot.feet
    contacts, heights = (
        np.zeros((n_steps, n_worlds, len(feet)), bool),
        np.zeros((n_steps, n_worlds, len(feet))),
    )
    alive, length = np.ones(n_worlds, bool), np.zeros(n_worlds, int)
    for t in range(n_steps):
        obs, _, absorbing, info = env.step(
            np.asarray(agent.draw_action(obs)).reshape(n_worlds, -1), mask=alive
        )
        view = core.view()
        contacts[t], heights[t] = view.foot_contacts, view.site_positions(feet)[..., 2]
        length += alive
        alive &= ~(absorbing | info["timeout"])
    gait = mean_gait_metrics(
        [gait_metrics(contacts[: length[i], i], heights[: length[i], i], core.dt) for i in range(n_worlds)]
    )
    return {
        **{key: gait[key] for key in TILE_GAIT_KEYS},
        "pairing": contact_statistics(contacts[: length[0], 0], feet).pairing,
        "fall_rate": float(np.mean(length < n_steps)),
    }


def curriculum_plot(run_dir: Path, path: Path) -> Path | None:
    """terrain_level_mean / _max over training from the run's metrics.csv."""
    metrics = run_dir / "metrics.csv"
    if not metrics.exists():
        return None
    rows = list(csv.DictReader(metrics.open()))
    if not rows or "terrain_level_mean" not in rows[0]:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps = [float(r["env_steps"]) / 1e6 for r in rows]
    fig, ax = plt.subplots(figsize=(6, 3))
    ax.plot(steps, [float(r["terrain_level_mean"]) for r in rows], label="mean level")
    ax.plot(steps, [float(r["terrain_level_max"]) for r in rows], label="highest level")
    ax.set_xlabel("samples (M)")
    ax.set_ylabel("terrain level")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path, help="a terrain run folder (config.json)")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--agent", default="agent_best.pt", help="agent file: in the run folder, or a path")
    parser.add_argument("--levels", default="4,5", help="comma-separated levels of the run's tile types")
    parser.add_argument("--worlds", type=int, default=8, help="worlds per tile")
    parser.add_argument("--n_steps", type=int, default=500)
    parser.add_argument("--video", action="store_true", help="also a video and foot heights per tile")
    parser.add_argument(
        "--command",
        type=float,
        default=None,
        help="a fixed forward command (m/s, no yaw) for every world instead of the run's own (the clip's, "
        "or drawn from the ranges for a --sampled_commands run)",
    )
    args = parser.parse_args()
    config = json.loads((args.run_dir / "config.json").read_text())
    terrain = config.get("terrain")
    if not terrain:
        raise SystemExit(f"{args.run_dir} trained on flat ground (no terrain in its config.json)")
    agent_path = args.run_dir / args.agent if (args.run_dir / args.agent).exists() else Path(args.agent)
    agent = BatchedPPO.load(agent_path)
    options = {**evaluation_env_options(config), "pushes": False}
    if args.command is not None:
        from mushroom_loco.environments.mdp.commands import VelocityCommand

        command = (args.command, args.command)
        options.update(sampled_commands=True, commands=VelocityCommand(command, (0.0, 0.0), (0.0, 0.0)))
    types = TERRAIN_PRESETS[terrain].types
    tiles = [(kind, int(level)) for level in args.levels.split(",") for kind in types]
    env = BatchedLocoEnv(
        config["env_name"],
        args.worlds * len(tiles),
        seed=1,
        n_threads=1,
        **{**options, "terrain_curriculum": False},
    )
    per_tile = TerrainEvaluator(env, tiles, n_steps=args.n_steps)(agent)
    for (kind, level), row in zip(tiles, per_tile.values()):
        row["feature"] = step_size(terrain, kind, level)
    flat = flat_gait(agent, config["env_name"], options, args.worlds, args.n_steps, seed=1)
    args.out.mkdir(parents=True, exist_ok=True)
    curriculum = curriculum_plot(args.run_dir, args.out / "curriculum_levels.png")
    result = {"run": str(args.run_dir), "agent": str(agent_path), "tiles": per_tile, "flat": flat}
    (args.out / "terrain_eval.json").write_text(json.dumps(result, indent=1))
    lines = [
        "| tile | feature | success [95 %] | distance (m) | fall rate | touchdowns/s | periodicity "
        "| double steps | pairing |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for tile, row in per_tile.items():
        lines.append(
            f"| {tile} | {row['feature']} | {row['success_rate']:.2f} "
            f"[{row['success_interval'][0]:.2f}, {row['success_interval'][1]:.2f}] | {row['distance']:.2f} | "
            f"{row['fall_rate']:.2f} | {row.get('touchdowns_per_s', float('nan')):.2f} | "
            f"{row.get('periodicity', float('nan')):.2f} | "
            f"{row.get('double_step_fraction', float('nan')):.2f} | "
            f"{row['pairing']} |"
        )
    lines.append(
        f"| flat ground | — | — | — | {flat['fall_rate']:.2f} | {flat['touchdowns_per_s']:.2f} | "
        f"{flat['periodicity']:.2f} | {flat['double_step_fraction']:.2f} | {flat['pairing']} |"
    )
    table = "\n".join(lines) + "\n"
    (args.out / "terrain_eval.md").write_text(table)
    print(table)
    if curriculum:
        print(f"curriculum levels: {curriculum}")
    if args.video:
        for kind, level in tiles:
            video_env = LocoEnv.make(config["env_name"], seed=1, **{**options, "terrain_curriculum": False})
            placing = next(h for h in video_env.core.hooks if isinstance(h, TerrainCurriculum))
            placing.types[:] = types.index(kind) if kind in types else 0
            placing.levels[:] = level
            gait_report(agent, video_env, args.out / f"{kind}_{level}")


if __name__ == "__main__":
    main()

"""The multi-gait policy shown as the APEX paper shows it (section 2.3): Figure 4's footfalls per
held gait, gait switches within episodes, and Figure 14's velocity sweep per gait, for one run's
best agent (deterministic policy, prior off, pushes off).

    python docs/results/apex_go2/multi_gait_report.py outputs/apex_multi_commands/method___apex/0 \\
        --out docs/results/apex_go2/authors/multi_gait
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from mushroom_loco.algorithms.ppo import BatchedPPO
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.evaluation.multi_gait import gait_switching, held_gait_footfalls, velocity_sweep
from mushroom_loco.experiments.apex import evaluation_env_options
from mushroom_loco.plotting.gait_pattern import gait_pattern, plot_gait_pattern
from mushroom_loco.plotting.velocity_sweep import plot_velocity_sweep

FORWARD = (0.0, 0.5, 1.0, 1.5, 2.0)
YAW = (-1.5, 0.0, 1.5)


def multi_gait_report(
    run_dir: Path, out: Path, agent_file: str = "agent_best.pt", n_steps: int = 500, seed: int = 1
) -> dict:
    """Writes gait_pattern.png, velocity_sweep.png and multi_gait.json under ``out``; returns the json."""
    config = json.loads((run_dir / "config.json").read_text())
    if not config["env_name"].endswith(".gaits"):
        raise ValueError(f"{run_dir} trained {config['env_name']}, not a multi-gait task (UnitreeGo2.gaits)")
    agent = BatchedPPO.load(run_dir / agent_file)
    options = {**evaluation_env_options(config), "pushes": False}
    fixed = {**options, "sampled_commands": False}  # Figure 4: each clip's own speed
    env = BatchedLocoEnv(config["env_name"], 1, seed=seed, n_threads=1, **fixed)
    dt, feet = env.core.dt, env.core.robot.feet
    patterns = gait_pattern(agent, env, n_steps=min(n_steps, 150))
    plot_gait_pattern(patterns, feet, dt, out / "gait_pattern.png")
    held = held_gait_footfalls(agent, env, n_steps=n_steps)
    switching_env = BatchedLocoEnv(
        config["env_name"], 16, seed=seed, n_threads=1, gait_switch_interval=2.0, **fixed
    )
    switching = gait_switching(agent, switching_env, n_steps=n_steps)
    sweep_env = BatchedLocoEnv(
        config["env_name"],
        len(FORWARD) * len(YAW),
        seed=seed,
        n_threads=1,
        **{**options, "sampled_commands": True, "command_interval": None},
    )
    sweep = [
        row for gait in held for row in velocity_sweep(agent, sweep_env, gait, FORWARD, YAW, n_steps=250)
    ]
    plot_velocity_sweep(sweep, out / "velocity_sweep.png")
    result = {
        "run": str(run_dir),
        "agent": agent_file,
        "held_gaits": held,
        "gait_switching": {"interval_s": 2.0, "worlds": 16, "steps": n_steps, **switching},
        "velocity_sweep": sweep,
    }
    out.mkdir(parents=True, exist_ok=True)
    (out / "multi_gait.json").write_text(json.dumps(result, indent=1))
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path, help="a run folder of UnitreeGo2.gaits")
    parser.add_argument("--out", type=Path, required=True, help="where the figures and json go")
    parser.add_argument("--agent", default="agent_best.pt", help="agent file in the run folder")
    parser.add_argument("--n_steps", type=int, default=500, help="steps per held gait and switching rollout")
    args = parser.parse_args()
    result = multi_gait_report(args.run_dir, args.out, args.agent, args.n_steps)
    print(json.dumps({k: v for k, v in result.items() if k != "velocity_sweep"}, indent=1))
    for row in result["velocity_sweep"]:
        print(
            f"{row['gait']:7s} vx {row['command_vx']:.1f} yaw {row['command_yaw']:+.1f}: "
            f"vel_x_rms {row['vel_x_rms']:.3f} yaw_rms {row['yaw_rms']:.3f}{' fell' if row['fell'] else ''}"
        )


if __name__ == "__main__":
    main()

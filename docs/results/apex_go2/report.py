"""The APEX study's report from a results folder: seed-averaged curves and Table 2-style tables
(``python -m mushroom_loco.plotting``), and for each run's best agent a deployment rollout with the
prior off: contact statistics of the feet (which pairs move together, duty factors, touchdowns per
second) beside the reference clip's, a foot-height plot and a video.

    python docs/results/apex_go2/report.py outputs/apex --out docs/results/apex_go2 [--video]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from mushroom_loco.algorithms.ppo import BatchedPPO
from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.evaluation.footfalls import footfall_summary
from mushroom_loco.experiments.apex import evaluation_env_options
from mushroom_loco.plotting.__main__ import report
from mushroom_loco.plotting.gait import gait_report
from mushroom_loco.plotting.gait_pattern import reference_contacts


def deployment_contacts(
    agent: BatchedPPO, env_name: str, n_steps: int, seed: int, **env_options
) -> np.ndarray:
    """(n, 4) foot contacts of one world, deterministic policy, prior off, no pushes; ``env_options``
    for the env a method needs (tracking, discriminator features)."""
    env = BatchedLocoEnv(env_name, 1, seed=seed, n_threads=1, **{"pushes": False, **env_options})
    env.set_training_progress(action_prior_weight=0.0)
    agent.deterministic = True
    obs, _ = env.reset()
    contacts = []
    for _ in range(n_steps):
        obs, _, absorbing, info = env.step(np.asarray(agent.draw_action(obs)).reshape(1, -1))
        contacts.append(env.core.view().foot_contacts[0].copy())
        if absorbing[0] or info["timeout"][0]:
            break
    agent.deterministic = False
    return np.array(contacts)


def sim_to_sim(run_dir: Path, config: dict, n_worlds: int = 8, n_steps: int = 500) -> dict:
    """The run's best agent exported to ONNX and evaluated in C MuJoCo and PyBullet (the nominal
    robot, pushes off)."""
    import tempfile

    from mushroom_loco.deployment.onnx_policy import export_onnx
    from mushroom_loco.deployment.sim_to_sim import evaluate_in_engines

    options = {"pushes": False, "randomization": None}
    with tempfile.TemporaryDirectory() as folder:
        path = export_onnx(
            BatchedPPO.load(run_dir / "agent_best.pt"),
            Path(folder) / "policy.onnx",
            {"env_name": config["env_name"], "env_options": {**evaluation_env_options(config), **options}},
        )
        return evaluate_in_engines(path, n_worlds, n_steps, seed=1)


def sim_to_sim_table(engines: dict) -> str:
    """Markdown: each best agent's tracking in the training engine and in PyBullet."""
    lines = [
        "## Sim-to-sim: the best agents from their ONNX files"
        " (8 worlds × 500 steps, nominal robot, pushes off)",
        "",
        "| run | engine | vel_x_rms | vel_rms | height_rms | episode length | fall rate |",
        "|---|---|---|---|---|---|---|",
    ]
    for label, results in engines.items():
        for engine, m in results.items():
            lines.append(
                f"| {label} | {engine} | {m['vel_x_rms']:.3f} | {m['vel_rms']:.3f} | {m['height_rms']:.3f} | "
                f"{m['episode_length']:.0f} | {m['fall_rate']:.2f} |"
            )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=Path, help="results folder (runs below it)")
    parser.add_argument("--out", type=Path, required=True, help="where the report goes")
    parser.add_argument("--threshold", type=float, default=0.3, help="vel RMS threshold for the steps table")
    parser.add_argument("--n_steps", type=int, default=300, help="deployment rollout length")
    parser.add_argument("--video", action="store_true", help="also render a video per best agent")
    parser.add_argument(
        "--sim2sim",
        action="store_true",
        help="also each best agent from its ONNX file in C MuJoCo and PyBullet",
    )
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    _, tables = report(args.folder, args.out, "apex", args.threshold)
    gaits, engines = {}, {}
    for best in sorted(args.folder.rglob("agent_best.pt")):
        run_dir = best.parent
        config = json.loads((run_dir / "config.json").read_text())
        env_name = config["env_name"]
        label = f"{env_name}/{config['method']}/{run_dir.name}"
        agent = BatchedPPO.load(best)
        options = evaluation_env_options(config)  # what the run's policy observes (the MDP reading)
        env = LocoEnv.make(env_name, **options)
        dt, feet = env.info.dt, env.robot.feet
        contacts = deployment_contacts(agent, env_name, args.n_steps, seed=1, **options)
        gaits[label] = footfall_summary(contacts, feet, dt)
        if args.sim2sim:
            engines[label] = sim_to_sim(run_dir, config)
        if env.reference is not None and f"reference/{env_name}" not in gaits:
            gaits[f"reference/{env_name}"] = footfall_summary(
                reference_contacts(env.reference.clip), feet, dt
            )
        if args.video:
            video_env = LocoEnv.make(env_name, seed=1, pushes=False)
            gait_report(agent, video_env, args.out / label.replace("/", "_"))
    (args.out / "gaits.json").write_text(json.dumps(gaits, indent=2))
    if engines:
        (args.out / "sim2sim.json").write_text(json.dumps(engines, indent=1))
        tables += "\n" + sim_to_sim_table(engines)
    print(tables)
    print(json.dumps(gaits, indent=2))


if __name__ == "__main__":
    main()

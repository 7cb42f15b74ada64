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
from mushroom_loco.plotting.__main__ import report
from mushroom_loco.plotting.gait import gait_report
from mushroom_loco.plotting.gait_pattern import contact_statistics, reference_contacts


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


def touchdowns_per_second(contacts: np.ndarray, dt: float) -> float:
    """Mean over feet of lift-off → touch-down transitions per second."""
    if len(contacts) < 2:
        return float("nan")
    downs = np.sum(contacts[1:] & ~contacts[:-1], axis=0)
    return float(downs.mean() / (len(contacts) * dt))


def gait_summary(contacts: np.ndarray, feet: tuple[str, ...], dt: float) -> dict:
    stats = contact_statistics(contacts, feet)
    return {
        "steps": int(len(contacts)),
        "pairing": stats.pairing,
        "duty": {leg: round(d, 2) for leg, d in stats.duty.items()},
        "in_phase": ["-".join(pair) for pair in stats.in_phase],
        "touchdowns_per_s": round(touchdowns_per_second(contacts, dt), 2),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=Path, help="results folder (runs below it)")
    parser.add_argument("--out", type=Path, required=True, help="where the report goes")
    parser.add_argument("--threshold", type=float, default=0.3, help="vel RMS threshold for the steps table")
    parser.add_argument("--n_steps", type=int, default=300, help="deployment rollout length")
    parser.add_argument("--video", action="store_true", help="also render a video per best agent")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    _, tables = report(args.folder, args.out, "apex", args.threshold)
    gaits = {}
    for best in sorted(args.folder.rglob("agent_best.pt")):
        run_dir = best.parent
        config = json.loads((run_dir / "config.json").read_text())
        env_name = config["env_name"]
        label = f"{env_name}/{config['method']}/{run_dir.name}"
        agent = BatchedPPO.load(best)
        env = LocoEnv.make(env_name)
        dt, feet = env.info.dt, env.robot.feet
        gaits[label] = gait_summary(deployment_contacts(agent, env_name, args.n_steps, seed=1), feet, dt)
        if env.reference is not None and f"reference/{env_name}" not in gaits:
            gaits[f"reference/{env_name}"] = gait_summary(reference_contacts(env.reference.clip), feet, dt)
        if args.video:
            video_env = LocoEnv.make(env_name, seed=1, pushes=False)
            gait_report(agent, video_env, args.out / label.replace("/", "_"))
    (args.out / "gaits.json").write_text(json.dumps(gaits, indent=2))
    print(tables)
    print(json.dumps(gaits, indent=2))


if __name__ == "__main__":
    main()

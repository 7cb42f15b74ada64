"""Deterministic episodes of a trained A1 agent under the thesis fall check, from dataset start
states: episode length, median trunk height, mean forward speed, touchdowns per foot per second.

    python docs/results/a1_fallcheck/evaluate_agent.py RUN_DIR [--episodes 10]
"""

import argparse
import json
from pathlib import Path

import numpy as np

from mushroom_loco.algorithms import GAILfO
from mushroom_loco.datasets import load_dataset
from mushroom_loco.environments import LocoEnv


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--episodes", type=int, default=10)
    args = parser.parse_args()
    agent = GAILfO.load(args.run_dir / "agent_best.msh")
    agent.deterministic = True
    dataset = load_dataset(args.run_dir / "expert.npz")
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=123, dataset=dataset)
    lengths, heights, speeds, touchdowns = [], [], [], []
    for _ in range(args.episodes):
        obs = env.reset()
        contact = env.foot_contacts()
        z, vx, downs = [], [], np.zeros(4)
        for _ in range(env.info.horizon):
            obs, _, absorbing, _ = env.step(np.asarray(agent.draw_action(obs)).reshape(-1))
            now = env.foot_contacts()
            downs += now & ~contact
            contact = now
            z.append(env.base_height)
            vx.append(env.data.qvel[0])
            if absorbing:
                break
        lengths.append(len(z))
        heights.append(float(np.median(z)))
        speeds.append(float(np.mean(vx)))
        touchdowns.append(float(downs.mean() / (len(z) * env.info.dt)))
    print(json.dumps({
        "episode_length": lengths,
        "median_trunk_height_m": np.round(heights, 3).tolist(),
        "mean_forward_speed_mps": np.round(speeds, 3).tolist(),
        "touchdowns_per_foot_per_s": np.round(touchdowns, 2).tolist(),
    }, indent=1))


if __name__ == "__main__":
    main()

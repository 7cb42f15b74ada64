"""A first look at APEX-PPO on the Go2 trot on this machine (issue 13 is not done: no evaluation,
checkpoints or launcher yet). Trains for a wall-clock budget and writes one CSV row per iteration.

    python docs/results/apex_probe/probe.py --prior exponential --minutes 12 --out apex.csv
    python docs/results/apex_probe/probe.py --prior none --minutes 12 --out imitation_only.csv
"""

import argparse
import csv
import time

import numpy as np
import torch

from mushroom_loco.algorithms import BatchedPPO, OnPolicyRunner, PPOConfig
from mushroom_loco.algorithms.action_prior import ActionPriorSchedule
from mushroom_loco.environments.core.batched import BatchedLocoEnv


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--prior", default="exponential", help="exponential | cosine | discrete | none")
    parser.add_argument("--minutes", type=float, default=12.0)
    parser.add_argument("--iterations", type=int, default=400, help="the schedule's length")
    parser.add_argument("--n-envs", type=int, default=32)
    parser.add_argument("--steps", type=int, default=64, help="steps per world and iteration")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    torch.set_num_threads(1)
    env = BatchedLocoEnv("UnitreeGo2.trot", args.n_envs, seed=args.seed, n_threads=args.threads)
    agent = BatchedPPO(
        env.info,
        PPOConfig(reward_group_weights=(0.5, 0.5)),
        critic_obs_dim=env.observations["critic"].dim,
        seed=args.seed,
    )
    schedule = (
        None if args.prior == "none" else ActionPriorSchedule(args.prior, total_iterations=args.iterations)
    )
    runner = OnPolicyRunner(
        env, agent, args.steps, reward_groups=("task", "imitation"), prior_schedule=schedule
    )
    start, rows = time.perf_counter(), []
    while time.perf_counter() - start < 60 * args.minutes and runner.iteration < args.iterations:
        (log,) = runner.learn(1)
        log["wall_s"] = time.perf_counter() - start
        log["samples_per_ended_episode"] = runner.n_steps * runner.n_worlds / max(log["n_episodes"], 1)
        rows.append({k: float(v) if np.isscalar(v) else v for k, v in log.items()})
    with open(args.out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


if __name__ == "__main__":
    main()

"""APEX training throughput against rollout-only throughput of the same worlds, in one run:
env steps per wall second of (a) the env alone (zero actions), (b) the rollout of
``OnPolicyRunner`` without updates (policy inference, storage, resets), (c) the whole training
loop (``OnPolicyRunner.learn``: rollouts and PPO updates of APEX's Table 3 size, two critics, the
decaying prior), on ``UnitreeGo2.trot`` with N = 32 and 64 worlds. Reported as rates and as the
ratios (b)/(a) and (c)/(a), the overhead the training loop adds to physics.

    python benchmarks/train_throughput.py [--iterations 6] [--steps_per_env 64] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np
import torch

from mushroom_loco.algorithms.action_prior import ActionPriorSchedule
from mushroom_loco.algorithms.on_policy_runner import OnPolicyRunner
from mushroom_loco.algorithms.ppo import BatchedPPO, PPOConfig
from mushroom_loco.environments.core.batched import BatchedLocoEnv

ENV = "UnitreeGo2.trot"


def make_runner(n_envs: int, steps_per_env: int, threads: int) -> OnPolicyRunner:
    env = BatchedLocoEnv(ENV, n_envs, seed=0, n_threads=threads)
    agent = BatchedPPO(
        env.info,
        PPOConfig(reward_group_weights=(0.5, 0.5)),
        critic_obs_dim=env.observations["critic"].dim,
        seed=0,
    )
    schedule = ActionPriorSchedule(total_iterations=1000)
    return OnPolicyRunner(env, agent, steps_per_env, ("task", "imitation"), schedule)


def env_only_rate(runner: OnPolicyRunner, n_steps: int) -> float:
    return env_steps_per_s(runner.env, n_steps)


def env_steps_per_s(env, n_steps: int) -> float:
    """Steps/s of all worlds under zero actions, resetting the worlds whose episode ended."""
    actions = np.zeros((env.n_worlds, env.info.action_space.shape[0]))
    env.reset()
    start = time.perf_counter()
    for _ in range(n_steps):
        _, _, absorbing, info = env.step(actions)
        done = absorbing | info["timeout"]
        if done.any():
            env.reset(done)
    return n_steps * env.n_worlds / (time.perf_counter() - start)


def rollout_rate(runner: OnPolicyRunner, n_iterations: int) -> float:
    """The runner's rollouts with the update replaced by clearing the storage."""
    agent = runner.agent
    update = agent.update
    agent.update = lambda: (agent.storage.clear(), {})[1]
    try:
        start = time.perf_counter()
        runner.learn(n_iterations)
        elapsed = time.perf_counter() - start
    finally:
        agent.update = update
    return n_iterations * runner.n_steps * runner.n_worlds / elapsed


def training_rate(runner: OnPolicyRunner, n_iterations: int) -> tuple[float, float]:
    start = time.perf_counter()
    logs = runner.learn(n_iterations)
    elapsed = time.perf_counter() - start
    update_share = sum(log["learn_time"] for log in logs) / elapsed
    return n_iterations * runner.n_steps * runner.n_worlds / elapsed, update_share


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=6, help="PPO iterations per measurement")
    parser.add_argument("--steps_per_env", type=int, default=64, help="rollout length T per iteration")
    parser.add_argument("--threads", type=int, default=1, help="physics threads")
    parser.add_argument("--sizes", default="32,64", help="world counts N, comma-separated")
    parser.add_argument("--json", default="", help="write the results here too")
    args = parser.parse_args()
    torch.set_num_threads(1)
    results = {"machine": platform.processor() or platform.machine(), "env": ENV, "threads": args.threads}
    for n_envs in (int(n) for n in args.sizes.split(",")):
        runner = make_runner(n_envs, args.steps_per_env, args.threads)
        env_rate = env_only_rate(runner, args.iterations * args.steps_per_env)
        rollout = rollout_rate(runner, args.iterations)
        train, update_share = training_rate(runner, args.iterations)
        results[f"N{n_envs}"] = {
            "env_only_steps_per_s": env_rate,
            "rollout_steps_per_s": rollout,
            "training_steps_per_s": train,
            "rollout_over_env": rollout / env_rate,
            "training_over_env": train / env_rate,
            "update_share_of_training_time": update_share,
        }
        print(
            f"N={n_envs:3d}: env only {env_rate:7.0f} steps/s | rollout {rollout:7.0f} "
            f"({rollout / env_rate:.2f}) | training {train:7.0f} ({train / env_rate:.2f}; "
            f"updates {100 * update_share:.0f} % of the time)"
        )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)


if __name__ == "__main__":
    main()

"""Env-only steps/s and whole-training samples/s of the physics backends, side by side in one run:
Go2 trot (APEX's 24 steps per rollout) and G1 walk (MAP's 32), at the world counts asked for.

    python benchmarks/gpu_throughput.py                          # N = 512 ... 8192, mujoco and warp
    python benchmarks/gpu_throughput.py --sizes 16 --iterations 1   # a CPU smoke run

The warp backend runs on CUDA when there is a GPU, else on Warp's CPU device. This first slice of
it mirrors every world to the host each control step (``environments.core.warp_physics``), so the
figures measure that path. Both backends run the same tasks: the Go2 with APEX's PD law + prior at
every substep, domain randomization and pushes; the G1 with its actuator PD law.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import torch
from train_throughput import env_steps_per_s  # benchmarks/ is the script's folder

from mushroom_loco.algorithms.on_policy_runner import OnPolicyRunner
from mushroom_loco.algorithms.ppo import BatchedPPO, PPOConfig
from mushroom_loco.environments import BatchedLocoEnv

TASKS = {
    "go2_trot": ("UnitreeGo2.trot", 24, {}, ("task", "imitation")),  # APEX's task: PD law, DR, pushes
    "g1_walk": ("UnitreeG1.walk", 32, {}, None),
}


def env_rate(env: BatchedLocoEnv, n_steps: int) -> float:
    env.reset()
    env.step(np.zeros((env.n_worlds, env.info.action_space.shape[0])))  # warm-up: kernel loads
    return env_steps_per_s(env, n_steps)


def training_rate(env: BatchedLocoEnv, n_steps: int, groups, n_iterations: int) -> float:
    weights = (0.5, 0.5) if groups else (1.0,)
    agent = BatchedPPO(
        env.info, PPOConfig(reward_group_weights=weights), critic_obs_dim=env.observations["critic"].dim
    )
    runner = OnPolicyRunner(env, agent, n_steps, reward_groups=groups)
    runner.learn(1)  # warm-up: first-call costs (kernel loads) are not throughput
    start = time.perf_counter()
    runner.learn(n_iterations)
    return n_iterations * n_steps * env.n_worlds / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="512,1024,4096,8192", help="world counts N, comma-separated")
    parser.add_argument("--backends", default="mujoco,warp")
    parser.add_argument("--tasks", default="go2_trot,g1_walk")
    parser.add_argument("--iterations", type=int, default=3, help="PPO iterations per training measure")
    parser.add_argument("--threads", type=int, default=2, help="physics threads of the mujoco backend")
    parser.add_argument("--json", default="")
    args = parser.parse_args()
    rows = []
    for task in args.tasks.split(","):
        name, n_steps, options, groups = TASKS[task]
        for n in (int(s) for s in args.sizes.split(",")):
            for backend in args.backends.split(","):
                env = BatchedLocoEnv(name, n, seed=0, n_threads=args.threads, backend=backend, **options)
                row = {"task": task, "N": n, "backend": backend, "device": env.core.device or "cpu"}
                if backend == "warp":
                    row["device"] = env.core._warp.device_name
                row["env_steps_per_s"] = env_rate(env, n_steps)
                row["training_samples_per_s"] = training_rate(env, n_steps, groups, args.iterations)
                env.close()
                rows.append(row)
                print(json.dumps(row))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"torch_device": str(torch.get_default_device()), "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()

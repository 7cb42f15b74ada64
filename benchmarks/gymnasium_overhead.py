"""Cost of the Gymnasium adapters per step against the native envs: ``LocoEnv`` vs ``LocoGymEnv``
(bare, and as ``gymnasium.make`` returns it with its order-enforcing and passive-checker wrappers),
and ``BatchedLocoEnv`` vs ``LocoVectorEnv`` (NEXT_STEP autoreset) at N worlds. The variants run in
alternation, round after round, so that load on the machine hits them alike; medians over rounds
of the process's CPU time (``time.process_time``: on a shared machine wall time also counts the
waits for a core; with --threads > 1 it sums the threads).

    python benchmarks/gymnasium_overhead.py [--steps 2000] [--rounds 5] [--n_envs 16] [--threads 1]
        [--json out.json]

A standing robot (PD position targets at the default pose): no falls, time-outs at the horizon.
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from collections.abc import Callable

import gymnasium
import numpy as np

from mushroom_loco.adapters import LocoGymEnv, LocoVectorEnv, env_id
from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv

ENV = "UnitreeA1.straight.position"


def stand(env: LocoEnv) -> np.ndarray:
    return env.control.action_for_pose(env.robot.default_pose)


def single_loops(env_name: str) -> dict[str, Callable[[int], float]]:
    """name -> run(n_steps) -> CPU seconds, for the native env and the adapters."""
    native = LocoEnv.make(env_name, seed=0)
    bare = LocoGymEnv(env_name, seed=0)
    made = gymnasium.make(env_id(env_name), seed=0)
    action = stand(native)

    def run_native(n: int) -> float:
        native.reset()
        t0 = time.process_time()
        for _ in range(n):
            _, _, absorbing, info = native.step(action)
            if absorbing or info["timeout"]:
                native.reset()
        return time.process_time() - t0

    def gym_loop(env: gymnasium.Env) -> Callable[[int], float]:
        def run(n: int) -> float:
            env.reset()
            t0 = time.process_time()
            for _ in range(n):
                _, _, terminated, truncated, _ = env.step(action)
                if terminated or truncated:
                    env.reset()
            return time.process_time() - t0

        return run

    return {"LocoEnv": run_native, "LocoGymEnv": gym_loop(bare), "gymnasium.make": gym_loop(made)}


def vector_loops(env_name: str, n_envs: int, n_threads: int) -> dict[str, Callable[[int], float]]:
    batched = BatchedLocoEnv(env_name, n_envs, seed=0, n_threads=n_threads)
    vector = LocoVectorEnv(env_name, n_envs, seed=0, n_threads=n_threads)
    actions = np.tile(stand(batched), (n_envs, 1))

    def run_batched(n: int) -> float:
        batched.reset()
        t0 = time.process_time()
        for _ in range(n):
            _, _, absorbing, info = batched.step(actions)
            done = absorbing | info["timeout"]
            if done.any():  # the caller resets, as VectorCore does
                batched.reset(done)
        return time.process_time() - t0

    def run_vector(n: int) -> float:
        vector.reset()
        t0 = time.process_time()
        for _ in range(n):
            vector.step(actions)  # resets itself (NEXT_STEP)
        return time.process_time() - t0

    return {f"BatchedLocoEnv[{n_envs}]": run_batched, f"LocoVectorEnv[{n_envs}]": run_vector}


def measure(loops: dict[str, Callable[[int], float]], n_steps: int, rounds: int) -> dict[str, float]:
    """Median CPU microseconds per step (per batch step for vector loops), variants alternating."""
    times: dict[str, list[float]] = {name: [] for name in loops}
    for run in loops.values():
        run(min(200, n_steps))  # warm-up: caches and first allocations
    for _ in range(rounds):
        for name, run in loops.items():
            times[name].append(1e6 * run(n_steps) / n_steps)
    return {name: float(np.median(values)) for name, values in times.items()}


def bench(
    env_name: str = ENV, n_steps: int = 2000, rounds: int = 5, n_envs: int = 16, n_threads: int = 1
) -> dict:
    single = measure(single_loops(env_name), n_steps, rounds)
    vector = measure(vector_loops(env_name, n_envs, n_threads), n_steps, rounds)
    batched, adapted = vector.values()
    return {
        "env": env_name,
        "n_steps": n_steps,
        "rounds": rounds,
        "n_envs": n_envs,
        "n_threads": n_threads,
        "us_per_step": {**single, **vector},
        "ratio_LocoGymEnv": single["LocoGymEnv"] / single["LocoEnv"],
        "ratio_gymnasium_make": single["gymnasium.make"] / single["LocoEnv"],
        "ratio_LocoVectorEnv": adapted / batched,
        "machine": platform.processor() or platform.machine(),
    }


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--env", default=ENV)
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--n_envs", type=int, default=16)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    row = bench(args.env, args.steps, args.rounds, args.n_envs, args.threads)
    for name, us in row["us_per_step"].items():
        print(f"{name:>22}: {us:9.1f} us/step")
    print(
        f"ratios: LocoGymEnv {row['ratio_LocoGymEnv']:.3f}, "
        f"gymnasium.make {row['ratio_gymnasium_make']:.3f}, "
        f"LocoVectorEnv {row['ratio_LocoVectorEnv']:.3f} (adapter / native)"
    )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(row, f, indent=2)


if __name__ == "__main__":
    main()

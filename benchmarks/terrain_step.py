"""What terrain costs per control step: the Go2 trot on flat ground against the same task on the
mixed terrain grid (height field collisions, heights under the base, the critic's height scan, the
curriculum hook), N worlds, same actions, interleaved repeats; the ratio is the figure to read.

    python benchmarks/terrain_step.py [--worlds 32] [--steps 200] [--repeats 3] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from mushroom_loco.environments import BatchedLocoEnv

OPTIONS = dict(pushes=False, randomization=None, reference_state_init=False)


def time_steps(env: BatchedLocoEnv, actions: np.ndarray) -> float:
    env.reset()
    start = time.perf_counter()
    for action in actions:
        env.step(action)
    return time.perf_counter() - start


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=32)
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    envs = {
        "flat": BatchedLocoEnv("UnitreeGo2.trot", args.worlds, seed=0, n_threads=1, **OPTIONS),
        "mixed terrain": BatchedLocoEnv(
            "UnitreeGo2.trot", args.worlds, seed=0, n_threads=1, terrain="mixed", **OPTIONS
        ),
    }
    actions = np.random.default_rng(0).uniform(-0.3, 0.3, (args.steps, args.worlds, 12))
    times = {name: [] for name in envs}
    for _ in range(args.repeats):  # interleaved so the machine's drift hits both alike
        for name, env in envs.items():
            times[name].append(time_steps(env, actions))
    rates = {name: args.worlds * args.steps / float(np.median(t)) for name, t in times.items()}
    result = {
        "worlds": args.worlds,
        "world_steps_per_s": {k: round(v) for k, v in rates.items()},
        "terrain_over_flat": round(rates["mixed terrain"] / rates["flat"], 3),
    }
    print(json.dumps(result, indent=1))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)
    return result


if __name__ == "__main__":
    main()

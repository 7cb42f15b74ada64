"""What terrain costs per control step: the Go2 trot on flat ground against the same task on the
mixed terrain grid (height field collisions, heights under the base, the critic's height scan, the
curriculum hook; tiles fixed), and on it under the authors' reading (``terrain_reading="authors"``:
the stumble term reads the feet's contact forces every step), N worlds, same actions, interleaved
repeats; the ratios are the figures to read.

    python benchmarks/terrain_step.py [--worlds 32] [--steps 200] [--repeats 3] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from mushroom_loco.environments import BatchedLocoEnv

OPTIONS = dict(pushes=False, randomization=None, reference_state_init=False)
# the tiles fixed (every world on row 0 of its column), so that both terrain envs step the same ground:
# the authors' curriculum would start worlds on rows 0-5
FIXED_TILES = dict(terrain="mixed", terrain_curriculum=False)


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
            "UnitreeGo2.trot", args.worlds, seed=0, n_threads=1, **FIXED_TILES, **OPTIONS
        ),
        "mixed terrain, authors' reading": BatchedLocoEnv(
            "UnitreeGo2.trot",
            args.worlds,
            seed=0,
            n_threads=1,
            terrain_reading="authors",
            **FIXED_TILES,
            **OPTIONS,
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
        "authors_reading_over_terrain": round(
            rates["mixed terrain, authors' reading"] / rates["mixed terrain"], 3
        ),
    }
    print(json.dumps(result, indent=1))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)
    return result


if __name__ == "__main__":
    main()

"""Zoo A1 policies at walking speeds they never saw (the thesis's demonstrations are at 85 % of the
speed ellipse, 0.51 m/s forward): each of the policy's task directions asked at each held-out speed,
from the walking starts and from rest, deterministic, as the zoo cards measure (``policy.evaluate``).

R is the thesis's Σ exp(−‖v* − v‖²) against the held-out command; a policy that ignores the speed
in its goal and walks at its demonstrations' pace scores high at 0.6 m/s and less at 0.3 m/s, so the
walked speed is printed beside it.

    python docs/results/thesis_off_policy/heldout.py a1_8dir_any_yaw_dac [a1_straight_dac] \\
        --speeds 0.3,0.6 --n-worlds 8 --out docs/results/thesis_off_policy/heldout_8dir.json
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

KEPT = ("R", "R_min", "fall_rate", "forward_speed", "touchdowns_per_s")


def heldout(name: str, speeds: list[float], n_worlds: int, seed: int) -> dict[str, dict]:
    from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal
    from mushroom_loco.environments.tasks.unitree_a1 import A1_TASKS
    from mushroom_loco.zoo import load_policy

    policy = load_policy(name)
    directions = A1_TASKS.get(policy.entry.env_name.split(".")[1]).directions
    out = {}
    for speed in speeds:
        goal = DirectionSpeedGoal(directions, speeds=(speed,) * len(directions))
        for start in ("walking", "rest"):
            metrics = policy.evaluate(n_worlds=n_worlds, n_steps=1000, seed=seed, start=start, goal=goal)
            key = f"{name} {speed} {start}"
            out[key] = {k: round(float(metrics[k]), 3) for k in KEPT if k in metrics}
            print(key, out[key], flush=True)
    out[f"{name} directions"] = [round(math.degrees(d)) % 360 for d in directions]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="+", help="zoo names of A1 policies")
    parser.add_argument("--speeds", default="0.3,0.6")
    parser.add_argument("--n-worlds", type=int, default=8)
    parser.add_argument("--seed", type=int, default=3, help="a seed the cards' numbers (seed 0) did not use")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    speeds = [float(s) for s in args.speeds.split(",")]
    results = {}
    for name in args.names:
        results.update(heldout(name, speeds, args.n_worlds, args.seed))
    args.out.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()

"""A zoo card's numbers from every start a user may ask for: the card's walking starts, rest (the
standing default pose), and, for the A1's direction tasks, each compass direction asked from both —
so that a card says what its policy cannot do instead of showing only the starts it was trained on.

    python -m mushroom_loco.zoo.cards a1_8dir [a1_straight go2_trot] [--n-worlds 8] [--write]

``--write`` stores the numbers in the card (``metrics_by_start``) with the failing requests as
``limitations``; without it they are printed.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

from mushroom_loco.utils.command_line import positive_int
from mushroom_loco.utils.files import atomic_path

# a request the policy fails: an A1 episode return below this (of 1000; the thesis's "walks" is 980),
# or any fall, or a Go2 velocity RMS above this (m/s)
MIN_RETURN = 950.0
MAX_VEL_RMS = 0.3
KEPT = ("R", "R_min", "episode_length", "fall_rate", "forward_speed", "touchdowns_per_s", "vel_rms")


def start_conditions(policy) -> dict[str, dict]:
    """Condition name -> keyword arguments of ``policy.evaluate``: both starts, and for a task of
    several directions each direction asked alone from both starts."""
    conditions = {start: {"start": start} for start in ("walking", "rest")}
    if policy.entry.env_name.startswith("UnitreeA1"):
        from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal
        from mushroom_loco.environments.tasks.unitree_a1 import A1_TASKS

        directions = A1_TASKS.get(policy.entry.env_name.split(".")[1]).directions
        if len(directions) > 1:
            for theta in directions:
                degrees = round(math.degrees(theta)) % 360
                for start in ("walking", "rest"):
                    conditions[f"{start}, asked {degrees} deg"] = {
                        "start": start,
                        "goal": DirectionSpeedGoal((theta,)),
                    }
    return conditions


def fails(metrics: dict) -> bool:
    if metrics["fall_rate"] > 0:
        return True
    if "vel_rms" in metrics:
        return metrics["vel_rms"] > MAX_VEL_RMS
    return metrics["R"] < MIN_RETURN


def measure(name: str, n_worlds: int = 8, n_steps: int = 1000, seed: int = 0) -> dict:
    """``metrics_by_start`` and ``limitations`` of the zoo policy ``name``."""
    from mushroom_loco.zoo import load_policy

    policy = load_policy(name)
    start = time.perf_counter()
    by_start, limitations = {}, []
    for condition, options in start_conditions(policy).items():
        metrics = policy.evaluate(n_worlds=n_worlds, n_steps=n_steps, seed=seed, **options)
        kept = {k: round(float(metrics[k]), 4) for k in KEPT if k in metrics}
        by_start[condition] = kept
        if fails(kept):
            summary = (
                f"R {kept['R']:.0f}, falls {kept['fall_rate']:.0%}, speed {kept['forward_speed']:.2f} m/s"
            )
            if "vel_rms" in kept:
                summary += f", vel RMS {kept['vel_rms']:.3f}"
            limitations.append(f"from {condition}: {summary}")
    command = (
        f"python -m mushroom_loco.zoo.cards {name} --n-worlds {n_worlds} --write "
        f"({time.perf_counter() - start:.0f} s here, seed {seed})"
    )
    return {"metrics_by_start": by_start, "limitations": limitations, "metrics_by_start_command": command}


def write(name: str, measured: dict) -> None:
    from mushroom_loco.zoo import POLICY_DIR

    path = POLICY_DIR / f"{name}.json"
    card = json.loads(path.read_text())
    card.update(measured)
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(card, indent=1))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("names", nargs="+", help="zoo policies")
    parser.add_argument("--n-worlds", type=positive_int, default=8)
    parser.add_argument("--n-steps", type=positive_int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--write", action="store_true", help="store the numbers in the cards")
    args = parser.parse_args(argv)
    for name in args.names:
        measured = measure(name, args.n_worlds, args.n_steps, args.seed)
        print(json.dumps({name: measured}, indent=1))
        if args.write:
            write(name, measured)
    return 0


if __name__ == "__main__":
    sys.exit(main())

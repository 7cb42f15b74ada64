"""Speed of the G1 walking-reference generator: seconds of computation per second of generated
motion, for clips of the shipped library (each generated, at 30 Hz output / 120 Hz internal, with
its multibody-ZMP corrections; the checks are not timed).

    python benchmarks/biped_generator.py [--names walk_0.5 turn_in_place_left] [--repeats 3] [--json out.json]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import platform
import time

import numpy as np

from mushroom_loco.expert_generation.biped import generate
from mushroom_loco.expert_generation.biped.library import CLIP_PLANS


def bench(name: str, repeats: int = 3, n_steps: int | None = None, rate: float = 30.0) -> dict:
    """Median wall-clock time of generating clip ``name`` (optionally with fewer steps)."""
    plan = CLIP_PLANS[name]
    if n_steps is not None:
        plan = dataclasses.replace(plan, n_steps=n_steps)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = generate(plan, rate=rate)
        times.append(time.perf_counter() - t0)
    seconds = float(np.median(times))
    return {
        "clip": name,
        "motion_s": plan.duration,
        "rows": len(result.dataset),
        "internal_rate": result.dataset.metadata["generator"]["internal_rate"],
        "zmp_corrections": result.dataset.metadata["generator"]["zmp_corrections"],
        "generation_s": seconds,
        "s_per_motion_s": seconds / plan.duration,
    }


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--names", nargs="*", default=list(CLIP_PLANS))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", type=str, default=None)
    args = parser.parse_args()
    rows = [bench(name, args.repeats) for name in args.names]
    for row in rows:
        print(
            f"{row['clip']:>22}: {row['generation_s']:.2f} s for {row['motion_s']:.1f} s of motion "
            f"({row['s_per_motion_s']:.3f} s/s, {row['zmp_corrections']} ZMP corrections)"
        )
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"machine": platform.processor() or platform.machine(), "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()

"""The thesis's configuration (VAILfO-TRPO, 1000 steps per fit, UnitreeA1.straight.torque) on one
world through mushroom-rl's ``Core`` against the same configuration on N batched worlds through our
``VectorCore``, in one run: wall seconds per 100 k environment steps of training (rollouts, the
discriminator's and TRPO's fits; no evaluation), and each as a ratio of the one-world ``Core``.
Same samples per fit, same TRPO and discriminator settings: only the worlds that fill a fit change.

    python benchmarks/thesis_batched.py [--steps 5000] [--worlds 1,8,40] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import tempfile
import time
from pathlib import Path

import torch

from mushroom_loco.experiments.imitation import ALGORITHMS, HYPER_PARAMETERS, build_trainer

ENV = "UnitreeA1.straight.torque"


def seconds_per_100k(run_dir: Path, n_envs: int, batched: bool, steps: int, dataset: str) -> float:
    hyper, _ = HYPER_PARAMETERS.split({})
    algo = ALGORITHMS.get("VAILfO")
    trainer = build_trainer(
        run_dir,
        ENV,
        algo,
        HYPER_PARAMETERS.config("policy_", hyper),
        HYPER_PARAMETERS.config("disc_", hyper),
        (dataset, "mujoco", 2000, 1),
        (steps, 1000, 1),
        n_envs,
        batched,
        False,
        seed=0,
    )
    start = time.perf_counter()
    trainer.train_epoch()
    return (time.perf_counter() - start) * 100_000 / steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5000, help="training steps timed per configuration")
    parser.add_argument(
        "--worlds",
        default="1,8,40",
        help="comma-separated batched world counts (divisors of the 1000 steps per fit)",
    )
    parser.add_argument("--json", type=Path, help="also write the results here")
    args = parser.parse_args()
    torch.set_num_threads(1)
    with tempfile.TemporaryDirectory() as folder:
        root = Path(folder)
        # the demonstrations once (the first trainer generates expert.npz), then shared
        (root / "expert").mkdir()
        seconds_per_100k(root / "expert", 1, False, 1000, "")
        dataset = str(root / "expert" / "expert.npz")
        configurations = [("Core, 1 world", 1, False)] + [
            (f"VectorCore, {n} worlds", n, True) for n in map(int, args.worlds.split(","))
        ]
        rows = []
        for label, n_envs, batched in configurations:
            run_dir = root / label.replace(" ", "_").replace(",", "")
            run_dir.mkdir()
            rows.append(
                {
                    "configuration": label,
                    "seconds_per_100k": seconds_per_100k(run_dir, n_envs, batched, args.steps, dataset),
                }
            )
    baseline = rows[0]["seconds_per_100k"]
    for row in rows:
        row["time_ratio"] = row["seconds_per_100k"] / baseline
        print(
            f"{row['configuration']:22s} {row['seconds_per_100k']:7.1f} s / 100 k steps"
            f"   ×{row['time_ratio']:.2f}"
        )
    if args.json:
        result = {"machine": platform.processor() or platform.machine(), "steps": args.steps, "rows": rows}
        args.json.write_text(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()

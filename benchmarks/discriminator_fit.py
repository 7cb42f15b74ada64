"""Discriminator update time per 1000 agent samples of each adversarial preset, at the sizes it
trains at here, and relative to GAIL's measured in the same run:

  GAIL / VAIL      (s, a) of the A1: 37 + 12 features, expert rows
  GAILfO / VAILfO  (s, s') of the A1: 74 features, expert rows
  AMP / AMP_BCE    two frames of the Go2's 43 AMP features (86), positives drawn from the trot
                   clip by the motion library through the env's own terms (that cost included)
  ADD              the Go2's 49 reference − agent differences, the zero positive

One update on a rollout's 4096 agent samples (64 worlds × 64 steps), each preset's own steps per
update (its ``n_epochs`` / ``max_steps`` / batch), one torch thread; the median of ``--repeats``.

    python benchmarks/discriminator_fit.py [--repeats 3] [--samples 4096] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np
import torch

from mushroom_loco.algorithms.adversarial import (
    AdversarialComponent,
    ExpertSamples,
    MotionLibrarySamples,
    ZeroSamples,
    preset,
)

A1_OBS, A1_ACT, GO2_AMP, GO2_DIFF = 37, 12, 43, 49


def positives_for(name: str, rng: np.random.Generator):
    """(input size, positive source) of a preset at its study's sizes."""
    if name in ("GAIL", "VAIL"):
        return A1_OBS + A1_ACT, ExpertSamples(rng.normal(size=(50_000, A1_OBS + A1_ACT)))
    if name in ("GAILfO", "VAILfO"):
        return 2 * A1_OBS, ExpertSamples(rng.normal(size=(50_000, 2 * A1_OBS)))
    if name == "ADD":
        return GO2_DIFF, ZeroSamples(GO2_DIFF)
    from mushroom_loco.algorithms.adversarial.batched import StateFeatures
    from mushroom_loco.datasets import MotionLibrary
    from mushroom_loco.environments.core.batched import BatchedLocoEnv

    env = BatchedLocoEnv("UnitreeGo2.trot", 1, seed=0, discriminator_features=True)
    library = MotionLibrary([env.core.hooks[0].clip], loop=False)
    return 2 * GO2_AMP, MotionLibrarySamples(library, StateFeatures(env.core, "disc"), n_frames=2)


def bench(
    repeats: int = 3, n_samples: int = 4096, names: tuple[str, ...] | None = None, **overrides
) -> list[dict]:
    torch.set_num_threads(1)
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    names = names or ("GAIL", "GAILfO", "VAIL", "VAILfO", "AMP", "AMP_BCE", "ADD")
    rows = []
    for name in names:
        size, positives = positives_for(name, rng)
        component = AdversarialComponent(
            size, preset(name, **overrides), positives, variational=name.startswith("VAIL")
        )
        agent = rng.normal(size=(n_samples, size)).astype(np.float32)
        times, steps = [], 0
        for _ in range(repeats):
            start = time.perf_counter()
            steps = component.train(agent, rng)["disc_steps"]
            times.append(time.perf_counter() - start)
        rows.append(
            {
                "preset": name,
                "inputs": size,
                "steps_per_update": steps,
                "s_per_1000_samples": float(np.median(times)) * 1000 / n_samples,
            }
        )
    base = next(
        (r["s_per_1000_samples"] for r in rows if r["preset"] == "GAIL"), rows[0]["s_per_1000_samples"]
    )
    for row in rows:
        row["ratio_to_GAIL"] = row["s_per_1000_samples"] / base
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--samples", type=int, default=4096)
    parser.add_argument("--json", type=str, default=None)
    args = parser.parse_args()
    rows = bench(args.repeats, args.samples)
    print(f"{'preset':<9}{'inputs':>7}{'steps':>7}{'s / 1000 samples':>18}{'× GAIL':>8}")
    for r in rows:
        print(
            f"{r['preset']:<9}{r['inputs']:>7}{r['steps_per_update']:>7}"
            f"{r['s_per_1000_samples']:>18.4f}{r['ratio_to_GAIL']:>8.2f}"
        )
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"machine": platform.platform(), "torch_threads": 1, "results": rows}, f, indent=2)


if __name__ == "__main__":
    main()

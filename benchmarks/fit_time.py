"""Fit time per 1000 samples of each imitation agent on ``UnitreeA1`` sized data (37 obs,
12 actions) with the thesis's networks ([512, 256] actor, critic and discriminator).

The dataset is a 1000-step rollout of the untrained policy in ``UnitreeA1.straight.torque``;
the demonstrations are 5000 random pairs of the same shape (speed does not depend on content).
Every fit trains the discriminator (fit_every=1) so the number is the worst case per fit.

    python benchmarks/fit_time.py [--repeats 3] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np
import torch
from mushroom_rl.core import Core

from mushroom_loco.algorithms import (
    GAIL,
    VAIL,
    Demonstrations,
    DiscriminatorConfig,
    GAILfO,
    PolicyOptimizerConfig,
    VAILfO,
)
from mushroom_loco.environments import LocoEnv


def bench(repeats: int, n_samples: int = 1000) -> list[dict]:
    torch.manual_seed(0)
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    rng = np.random.default_rng(0)
    obs_dim, act_dim = env.info.observation_space.shape[0], env.info.action_space.shape[0]
    demos = Demonstrations(
        rng.normal(size=(5000, obs_dim)),
        rng.normal(size=(5000, obs_dim)),
        rng.uniform(-1, 1, size=(5000, act_dim)),
    )
    rows = []
    for kind in ("trpo", "ppo"):
        for algo in (GAIL, GAILfO, VAIL, VAILfO):
            agent = algo(
                env.info, demos, PolicyOptimizerConfig(kind=kind), DiscriminatorConfig(fit_every=1), seed=0
            )
            dataset = Core(agent, env).evaluate(n_steps=n_samples, quiet=True)
            times = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                agent.fit(dataset)
                times.append(time.perf_counter() - t0)
            rows.append(
                {
                    "algorithm": algo.__name__,
                    "policy_optimizer": kind,
                    "fit_s_per_1000_samples": float(np.median(times)) * 1000 / n_samples,
                }
            )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", type=str, default=None)
    args = parser.parse_args()
    rows = bench(args.repeats)
    print(f"{'algorithm':<10}{'optimizer':>10}{'fit s / 1000 samples':>22}")
    for r in rows:
        print(f"{r['algorithm']:<10}{r['policy_optimizer']:>10}{r['fit_s_per_1000_samples']:>22.3f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(
                {"machine": platform.platform(), "torch_threads": torch.get_num_threads(), "results": rows},
                f,
                indent=2,
            )


if __name__ == "__main__":
    main()

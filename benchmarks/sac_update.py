"""SAC's and DAC's gradient steps per second on ``UnitreeA1``-sized transitions (37 observations + the
absorbing indicator, 12 actions), the learner of the thesis's off-policy imitation runs, where the
updates are ~80 % of a run's wall time (one every 4 env steps, 150 k in a 600 k-step run).

The replay holds 20 k random transitions, DAC's expert pairs are 5000 random rows (speed does not
depend on content); DAC's update adds the discriminator's reward of each minibatch. Each agent's
median over ``--repeats`` of ``--updates`` steps, one torch thread; SAC with no reward model is the
baseline measured in the same run (the ratio prices the reward's recomputation).

    python benchmarks/sac_update.py [--updates 300] [--repeats 3] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np
import torch
from mushroom_rl.core import MDPInfo
from mushroom_rl.utils.spaces import Box

from mushroom_loco.algorithms.dac import DAC, DACfO
from mushroom_loco.algorithms.demonstrations import Demonstrations
from mushroom_loco.algorithms.sac import SAC

OBS_DIM, ACT_DIM, REPLAY = 37, 12, 20_000


def _filled(agent: SAC, rng: np.random.Generator) -> SAC:
    states = rng.normal(size=(REPLAY, OBS_DIM))
    absorbing = rng.random(REPLAY) < 0.002
    agent.store(states, rng.uniform(-1, 1, (REPLAY, ACT_DIM)), np.zeros(REPLAY), states + 0.01, absorbing)
    return agent


def bench(n_updates: int, repeats: int) -> list[dict]:
    torch.set_num_threads(1)
    rng = np.random.default_rng(0)
    info = MDPInfo(
        Box(-np.ones(OBS_DIM), np.ones(OBS_DIM)), Box(-np.ones(ACT_DIM), np.ones(ACT_DIM)), 0.99, 1000
    )
    demos = Demonstrations(
        rng.normal(size=(5000, OBS_DIM)),
        rng.normal(size=(5000, OBS_DIM)),
        rng.uniform(-1, 1, (5000, ACT_DIM)),
    )
    agents = {
        "SAC (no reward model)": SAC(info, absorbing_state=True),
        "DAC (s, a)": DAC(info, demos),
        "DACfO (s, s')": DACfO(info, demos),
    }
    results = []
    for name, agent in agents.items():
        _filled(agent, rng)
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            for _ in range(n_updates):
                agent.update()
            times.append(time.perf_counter() - start)
        results.append({"agent": name, "updates_per_s": n_updates / float(np.median(times))})
    base = results[0]["updates_per_s"]
    for row in results:
        row["ratio_to_sac"] = row["updates_per_s"] / base
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--updates", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    results = bench(args.updates, args.repeats)
    for row in results:
        print(
            f"{row['agent']:24s} {row['updates_per_s']:8.1f} updates/s  ({row['ratio_to_sac']:.2f} of SAC's)"
        )
    if args.json:
        meta = {"machine": platform.processor() or platform.machine(), "torch": torch.__version__}
        with open(args.json, "w") as f:
            json.dump({"meta": meta, "results": results}, f, indent=2)


if __name__ == "__main__":
    main()

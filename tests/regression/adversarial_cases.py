"""The GAIL-family behaviour the adversarial redesign (issue 14) keeps: for each of GAIL, GAILfO,
VAIL and VAILfO, three fits on the point mass from one seed, recording the discriminator's
outputs on fixed probe transitions and the rewards it hands the policy after every fit, plus a
checkpoint in the format of the time. ``python tests/regression/adversarial_cases.py`` rewrites
``tests/data/adversarial_regression.npz`` and ``tests/data/legacy_checkpoints/``; run it only
for an intended change of behaviour, and say so in the commit.

Recorded before the redesign; replayed with ``mushroom_loco.algorithms.adversarial.LEGACY``, the
options that reproduce the behaviour of before it (the redesign's defaults fix two findings of
issue 14 and so differ on purpose).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from mushroom_rl.core import Core

DATA = Path(__file__).resolve().parents[1] / "data"
RECORD = DATA / "adversarial_regression.npz"
CHECKPOINTS = DATA / "legacy_checkpoints"
ALGORITHMS = ("GAIL", "GAILfO", "VAIL", "VAILfO")
N_FITS = 3


def point_mass_data(seed: int, n_episodes: int) -> list:
    """Transitions of a noisy PD expert on the point mass (mushroom-rl dataset)."""
    from mushroom_rl.core import Agent
    from point_mass import PointMass

    env = PointMass(seed=seed)
    rng = np.random.default_rng(seed)

    class Noisy(Agent):
        def __init__(self):
            super().__init__(env.info, None)

        def draw_action(self, state):
            return PointMass.expert_action(state) + rng.normal(0.0, 0.3, 2)

        def episode_start(self):
            pass

    return Core(Noisy(), env).evaluate(n_episodes=n_episodes, quiet=True)


def run_case(name: str, **disc_options) -> dict[str, np.ndarray]:
    """Fit ``name`` three times on fixed data; outputs after each fit."""
    from mushroom_rl.utils.dataset import parse_dataset
    from point_mass import PointMass

    from mushroom_loco import algorithms
    from mushroom_loco.algorithms import Demonstrations, DiscriminatorConfig, PolicyOptimizerConfig

    torch.manual_seed(7)
    env = PointMass(seed=0)
    expert = Demonstrations.from_mushroom_dataset(point_mass_data(1, 4))
    agent = getattr(algorithms, name)(
        env.info,
        expert,
        PolicyOptimizerConfig(kind="ppo", actor_hidden=(8,), critic_hidden=(8,), ppo_epochs=1),
        DiscriminatorConfig(hidden=(16, 16), lr=1e-3, batch_size=64, fit_every=1, z_size=4, **disc_options),
        seed=3,
    )
    probe_s, probe_a, _, probe_s2, _, _ = parse_dataset(point_mass_data(2, 1))
    out: dict[str, list] = {"D": [], "reward": [], "disc_loss": []}
    for fit in range(N_FITS):
        agent.fit(point_mass_data(10 + fit, 2))
        out["D"].append(agent.discriminator_output(probe_s, probe_a, probe_s2))
        out["reward"].append(agent.reward_model.reward(agent.features(probe_s, probe_a, probe_s2)))
        out["disc_loss"].append(agent.fit_log[-1]["disc_loss"])
    result = {key: np.asarray(value) for key, value in out.items()}
    result["agent"] = agent
    return result


def main() -> None:
    arrays = {}
    CHECKPOINTS.mkdir(parents=True, exist_ok=True)
    for name in ALGORITHMS:
        case = run_case(name)
        case.pop("agent").save(CHECKPOINTS / f"{name}.msh")
        arrays.update({f"{name}/{key}": value for key, value in case.items()})
    np.savez(RECORD, **arrays)
    print(f"wrote {RECORD} and {CHECKPOINTS}")


if __name__ == "__main__":
    main()

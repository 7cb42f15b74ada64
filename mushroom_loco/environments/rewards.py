"""Environment rewards as small named terms with weights; every term's value goes to ``info``.

The thesis's MDP has no reward (an MDP\\R: the discriminator supplies it), so the default is
no term at all. Terms exist for RL baselines and for mixing a task reward into imitation.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class StepContext:
    """What a reward term may look at after one control step."""

    qpos: np.ndarray
    qvel: np.ndarray
    action: np.ndarray
    goal: np.ndarray
    base_velocity_xy: np.ndarray
    target_velocity_xy: np.ndarray
    absorbing: bool


def velocity_tracking(ctx: StepContext) -> float:
    """exp(−‖v* − v‖²): the thesis's per-step evaluation metric (seed 002, eq. 5.1)."""
    err = ctx.target_velocity_xy - ctx.base_velocity_xy
    return float(np.exp(-(err @ err)))


def alive(ctx: StepContext) -> float:
    return 0.0 if ctx.absorbing else 1.0


def action_magnitude(ctx: StepContext) -> float:
    """‖a‖² of the normalized action; give it a negative weight to penalize effort."""
    return float(ctx.action @ ctx.action)


REWARD_TERMS: dict[str, Callable[[StepContext], float]] = {
    "velocity_tracking": velocity_tracking,
    "alive": alive,
    "action_magnitude": action_magnitude,
}


class Reward:
    """Weighted sum of named terms, e.g. ``Reward({"velocity_tracking": 1.0, "alive": 0.1})``."""

    def __init__(self, weights: dict[str, float] | None = None) -> None:
        weights = dict(weights or {})
        unknown = sorted(set(weights) - set(REWARD_TERMS))
        if unknown:
            raise ValueError(f"unknown reward terms {unknown}; expected some of {sorted(REWARD_TERMS)}")
        self.weights = weights

    def __call__(self, ctx: StepContext) -> tuple[float, dict[str, float]]:
        values = {name: REWARD_TERMS[name](ctx) for name in self.weights}
        total = sum(self.weights[name] * value for name, value in values.items())
        return float(total), values

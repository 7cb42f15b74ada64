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
    """What a reward term may look at after one control step (arrays carry a leading world axis
    in a batched env)."""

    qpos: np.ndarray
    qvel: np.ndarray
    action: np.ndarray
    goal: np.ndarray
    base_velocity_xy: np.ndarray
    target_velocity_xy: np.ndarray
    absorbing: bool


def velocity_tracking_metric(target_velocity: np.ndarray, velocity: np.ndarray) -> float | np.ndarray:
    """exp(−‖v* − v‖²): the thesis's per-step evaluation metric (seed 002, eq. 5.1), batched."""
    err = np.asarray(target_velocity) - velocity
    value = np.exp(-np.sum(err * err, axis=-1))
    return float(value) if np.ndim(value) == 0 else value


def velocity_tracking(ctx: StepContext) -> float | np.ndarray:
    return velocity_tracking_metric(ctx.target_velocity_xy, ctx.base_velocity_xy)


def alive(ctx: StepContext) -> float | np.ndarray:
    return (
        1.0 - np.asarray(ctx.absorbing, dtype=float) if np.ndim(ctx.absorbing) else float(not ctx.absorbing)
    )


def action_magnitude(ctx: StepContext) -> float | np.ndarray:
    """‖a‖² of the normalized action; give it a negative weight to penalize effort."""
    value = np.sum(np.square(ctx.action), axis=-1)
    return float(value) if np.ndim(value) == 0 else value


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

    def __call__(self, ctx: StepContext) -> tuple[float | np.ndarray, dict]:
        """Total and per-term values, for one step or a batch (arrays over worlds)."""
        values = {name: REWARD_TERMS[name](ctx) for name in self.weights}
        total = sum(self.weights[name] * value for name, value in values.items())
        return total, values

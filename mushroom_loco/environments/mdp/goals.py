"""Goals: what the agent is asked to do, as a vector in the observation.

``DirectionSpeedGoal`` is the thesis's goal space (eq. 4.3): a world-frame walking
direction θ as (cos θ, sin θ) plus a speed. Default speeds sit at 85 % of the speed ellipse
of the expert (0.6 m/s forward, 0.4 m/s sideways): 0.51 m/s forward, 0.34 m/s sideways.
"""

from __future__ import annotations

import numpy as np

from mushroom_loco.environments.mdp.speed_ellipse import THESIS_SPEED_ELLIPSE, THESIS_SPEED_FRACTION

EIGHT_DIRECTIONS = tuple(float(k * np.pi / 4.0) for k in range(8))


def ellipse_speed(
    direction: float,
    max_forward: float = THESIS_SPEED_ELLIPSE.forward,
    max_sideways: float = THESIS_SPEED_ELLIPSE.sideways,
    fraction: float = THESIS_SPEED_FRACTION,
) -> float:
    """Speed along ``direction`` (rad, robot frame at yaw 0) on ``fraction`` of the speed ellipse."""
    c, s = np.cos(direction), np.sin(direction)
    return float(fraction / np.sqrt((c / max_forward) ** 2 + (s / max_sideways) ** 2))


class DirectionSpeedGoal:
    """Walk in world direction θ at speed v; goal vector (cos θ, sin θ, v)."""

    names = ("cos_direction", "sin_direction", "speed")
    dim = 3

    def __init__(
        self,
        directions: tuple[float, ...] = (0.0,),
        speeds: tuple[float, ...] | None = None,
        max_speed: float = THESIS_SPEED_ELLIPSE.forward,
    ) -> None:
        if len(directions) == 0:
            raise ValueError("DirectionSpeedGoal needs at least one direction")
        speeds = tuple(ellipse_speed(d) for d in directions) if speeds is None else tuple(speeds)
        if len(speeds) != len(directions):
            raise ValueError(f"got {len(speeds)} speeds for {len(directions)} directions")
        if any(not 0.0 <= s <= max_speed for s in speeds):
            raise ValueError(f"speeds must lie in [0, {max_speed}] m/s, got {speeds}")
        self._goals = np.array([[np.cos(d), np.sin(d), s] for d, s in zip(directions, speeds)])
        self.low = np.array([-1.0, -1.0, -max_speed])
        self.high = np.array([1.0, 1.0, max_speed])

    @property
    def goals(self) -> np.ndarray:
        """Every goal this task draws from, one row each."""
        return self._goals.copy()

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        return self._goals[rng.integers(len(self._goals))].copy()

    @staticmethod
    def target_velocity(goal: np.ndarray) -> np.ndarray:
        """World-frame xy velocity the goal asks for: v · (cos θ, sin θ)."""
        return goal[..., 2:3] * goal[..., 0:2]

    @staticmethod
    def rotate(goal: np.ndarray, angle: float) -> np.ndarray:
        """The same goal seen after rotating the world by ``angle`` about z."""
        c, s = np.cos(angle), np.sin(angle)
        out = np.array(goal, dtype=float, copy=True)
        out[..., 0] = c * goal[..., 0] - s * goal[..., 1]
        out[..., 1] = s * goal[..., 0] + c * goal[..., 1]
        return out

"""Velocity commands: a goal space of (vx, vy, ωz) in the robot's heading frame, and a hook that
resamples them every few seconds of each world's episode (legged_gym / APEX style)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mushroom_loco.environments.mdp.hooks import Hook

if TYPE_CHECKING:
    from mushroom_loco.environments.core.worlds import LocoWorlds

Range = tuple[float, float]


class VelocityCommand:
    """Commands (vx, vy, ωz): linear velocity in the heading (yaw-aligned) frame and yaw rate.

    Args:
        lin_vel_x, lin_vel_y (Range): m/s, uniform ranges of the commands;
        ang_vel_yaw (Range): rad/s.
    """

    names = ("lin_vel_x", "lin_vel_y", "ang_vel_yaw")
    dim = 3
    frame = "heading"  # the core tracks the heading-frame base velocity against target_velocity

    def __init__(
        self, lin_vel_x: Range = (0.2, 2.0), lin_vel_y: Range = (0.0, 0.0), ang_vel_yaw: Range = (-1.5, 1.5)
    ) -> None:
        ranges = np.array([lin_vel_x, lin_vel_y, ang_vel_yaw], dtype=float)
        if ranges.shape != (3, 2) or not np.all(np.isfinite(ranges)) or np.any(ranges[:, 0] > ranges[:, 1]):
            raise ValueError(f"command ranges must be three (low, high) pairs with low <= high, got {ranges}")
        self.ranges = ranges
        self.low, self.high = ranges[:, 0].copy(), ranges[:, 1].copy()

    @property
    def goals(self) -> np.ndarray:
        """The command a world holds before its first draw (the middle of the ranges)."""
        return self.ranges.mean(axis=1)[None]

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(self.low, self.high)

    @staticmethod
    def target_velocity(goal: np.ndarray) -> np.ndarray:
        """Heading-frame xy velocity the command asks for."""
        return goal[..., 0:2]


class CommandResampler(Hook):
    """Draws a new command from the goal space every ``interval`` seconds of each world."""

    def __init__(self, interval: float = 5.0) -> None:
        self.interval = interval

    def on_interval(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        worlds.set_goal(ids, np.stack([worlds.goal_space.sample(worlds.rngs[i]) for i in ids]))

"""Swing legs: Raibert footholds and a parabolic swing trajectory (MIT Cheetah / motion_imitation
style). Footholds are planned in the world, yaw-aligned: under the hip's position at touch-down
plus half a stance of travel, plus a correction k (v − v*) that steps against velocity errors."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SwingConfig:
    """step_height: apex of the swing above the ground (m); raibert_gain k (s); foot_radius: the
    foot-sphere centre sits this high when touching flat ground (m, the spec's ``legs.foot_radius``)."""

    foot_radius: float
    step_height: float = 0.08
    raibert_gain: float = 0.03


def raibert_foothold(
    hip_world: np.ndarray,
    velocity: np.ndarray,
    velocity_cmd: np.ndarray,
    time_to_touchdown: float,
    stance_duration: float,
    config: SwingConfig,
) -> np.ndarray:
    """Touch-down point (3,) for one leg; velocities are world-frame xy (2,)."""
    xy = (
        hip_world[:2]
        + velocity * time_to_touchdown
        + 0.5 * stance_duration * velocity
        + config.raibert_gain * (velocity - velocity_cmd)
    )
    return np.array([xy[0], xy[1], config.foot_radius])


def swing_point(start: np.ndarray, target: np.ndarray, progress: float, config: SwingConfig) -> np.ndarray:
    """Foot target along the swing: smooth-step in the horizontal plane, a parabola in height
    (4 h s (1 − s) above the straight line between lift-off and touch-down)."""
    s = float(np.clip(progress, 0.0, 1.0))
    blend = s * s * (3.0 - 2.0 * s)
    point = start + (target - start) * blend
    point[2] = start[2] + (target[2] - start[2]) * s + 4.0 * config.step_height * s * (1.0 - s)
    return point

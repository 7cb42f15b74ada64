"""Smooth interpolation between knots: the ZMP reference and the swing feet.

Every segment uses the quintic minimum-jerk profile s(φ) = 10φ³ - 15φ⁴ + 6φ⁵, so position, velocity
and acceleration are continuous at the knots; a swing adds the lift 64·h·φ³(1-φ)³ (peak h at mid
swing, zero velocity and acceleration at lift-off and touch-down).
"""

from __future__ import annotations

import numpy as np

from .footsteps import FootKnots, FootstepPlan


def min_jerk(phi: np.ndarray) -> np.ndarray:
    """Quintic 0 → 1 on φ ∈ [0, 1] with zero velocity and acceleration at both ends."""
    phi = np.clip(phi, 0.0, 1.0)
    return phi**3 * (10.0 - 15.0 * phi + 6.0 * phi**2)


def _segments(times: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Segment index and phase φ ∈ [0, 1] of each time t on the knot times."""
    seg = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
    phi = (t - times[seg]) / (times[seg + 1] - times[seg])
    return seg, np.clip(phi, 0.0, 1.0)


def interpolate_knots(times: np.ndarray, values: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Values (T, D) at times t, min-jerk between consecutive knots (held outside the knots)."""
    seg, phi = _segments(times, np.asarray(t, dtype=np.float64))
    s = min_jerk(phi)[:, None]
    return values[seg] + s * (values[seg + 1] - values[seg])


def foot_trajectory(knots: FootKnots, t: np.ndarray, step_height: float) -> tuple[np.ndarray, np.ndarray]:
    """Sole-centre positions (T, 3) and yaws (T,) of one foot."""
    xy_yaw = interpolate_knots(knots.times, knots.poses, t)
    seg, phi = _segments(knots.times, np.asarray(t, dtype=np.float64))
    lift = np.where(knots.swing[seg], 64.0 * step_height * phi**3 * (1.0 - phi) ** 3, 0.0)
    return np.column_stack([xy_yaw[:, :2], lift]), xy_yaw[:, 2]


def feet_trajectories(steps: FootstepPlan, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Both feet: positions (T, 2, 3) and yaws (T, 2), left then right."""
    out = [foot_trajectory(k, t, steps.plan.step_height) for k in steps.feet]
    return np.stack([p for p, _ in out], axis=1), np.stack([y for _, y in out], axis=1)

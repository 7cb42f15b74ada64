"""How well a trajectory follows its command: velocity RMS error and drift from the straight line."""

from __future__ import annotations

import numpy as np

from mushroom_loco.kinematics.layout import StateLayout, as_index
from mushroom_loco.robots.spec import FREE_NQ


def tracking_metrics(
    qpos: np.ndarray, qvel: np.ndarray, direction: float, speed: float, rate: float, skip_seconds: float = 1.0
) -> dict[str, float]:
    """RMS of (v_xy − v*) after the first ``skip_seconds`` (gait start-up), the largest distance of
    the base from the line through its start along ``direction``, and the distance walked."""
    start = int(round(skip_seconds * rate))
    if start >= len(qpos) - 1:
        raise ValueError(f"trajectory of {len(qpos)} samples at {rate} Hz is shorter than {skip_seconds} s")
    layout = StateLayout.floating_base(qpos.shape[1] - FREE_NQ)
    xy, v_xy = as_index(layout.base_pos[:2]), as_index(layout.base_lin_vel[:2])
    unit = np.array([np.cos(direction), np.sin(direction)])
    err = qvel[start:, v_xy] - speed * unit
    offset = qpos[:, xy] - qpos[0, xy]
    lateral = offset[:, 0] * unit[1] - offset[:, 1] * unit[0]
    return {
        "velocity_rms": float(np.sqrt(np.mean(np.sum(err**2, axis=1)))),
        "drift": float(np.abs(lateral).max()),
        "distance": float(offset[-1] @ unit),
    }

"""How well a trajectory follows its command: velocity RMS error and drift from the straight line."""

from __future__ import annotations

import numpy as np


def tracking_metrics(
    qpos: np.ndarray, qvel: np.ndarray, direction: float, speed: float, rate: float, skip_seconds: float = 1.0
) -> dict[str, float]:
    """RMS of (v_xy − v*) after the first ``skip_seconds`` (gait start-up), the largest distance of
    the base from the line through its start along ``direction``, and the distance walked."""
    start = int(round(skip_seconds * rate))
    if start >= len(qpos) - 1:
        raise ValueError(f"trajectory of {len(qpos)} samples at {rate} Hz is shorter than {skip_seconds} s")
    unit = np.array([np.cos(direction), np.sin(direction)])
    err = qvel[start:, :2] - speed * unit
    offset = qpos[:, :2] - qpos[0, :2]
    lateral = offset[:, 0] * unit[1] - offset[:, 1] * unit[0]
    return {
        "velocity_rms": float(np.sqrt(np.mean(np.sum(err**2, axis=1)))),
        "drift": float(np.abs(lateral).max()),
        "distance": float(offset[-1] @ unit),
    }

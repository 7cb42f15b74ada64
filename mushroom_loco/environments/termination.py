"""Absorbing-state checks: when an episode ends because the robot has fallen."""

from __future__ import annotations

import numpy as np

from mushroom_loco.environments.state import StateLayout, as_index, quat_to_rpy, roll_pitch


class FallCheck:
    """Fallen when |roll| or |pitch| exceed their limits or the base drops too far below its
    height at reset. Thesis defaults (seed 002, 4.3): 16°, 11°, 0.24 m, set from the expert
    data's extremes plus a margin."""

    def __init__(
        self,
        layout: StateLayout,
        max_roll: float = 0.2793,
        max_pitch: float = 0.192,
        max_height_drop: float = 0.24,
    ) -> None:
        self._quat = as_index(layout.base_quat)
        self._z = int(layout.base_pos[2])
        self.max_roll = max_roll
        self.max_pitch = max_pitch
        self.max_height_drop = max_height_drop

    def __call__(self, qpos: np.ndarray, start_height: float | np.ndarray) -> bool | np.ndarray:
        """Fallen? For one state (qpos (nq,), a bool) or a batch (qpos (N, nq), a bool array)."""
        if qpos.ndim == 1:  # the single-env hot path: scalar maths
            roll, pitch = roll_pitch(qpos[self._quat])
            return bool(
                abs(roll) > self.max_roll
                or abs(pitch) > self.max_pitch
                or not qpos[self._z] >= start_height - self.max_height_drop  # NaN height falls too
            )
        rpy = quat_to_rpy(qpos[:, self._quat])
        return (
            (np.abs(rpy[:, 0]) > self.max_roll)
            | (np.abs(rpy[:, 1]) > self.max_pitch)
            | ~(qpos[:, self._z] >= np.asarray(start_height) - self.max_height_drop)
        )

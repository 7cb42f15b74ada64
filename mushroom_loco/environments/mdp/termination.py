"""Absorbing-state checks: when an episode ends because the robot has fallen."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mushroom_loco.kinematics.layout import StateLayout, as_index
from mushroom_loco.rotations import quat_to_rpy


@dataclass(frozen=True)
class FallLimits:
    """Where a fall begins: the base tilts past a limit or sinks below an absolute height."""

    max_roll: float  # rad, |roll| above this is a fall
    max_pitch: float  # rad, |pitch| above this is a fall
    min_base_height: float  # m, world z of the base origin below this is a fall

    def __post_init__(self) -> None:
        values = (self.max_roll, self.max_pitch, self.min_base_height)
        if not all(np.isfinite(values)) or self.max_roll <= 0 or self.max_pitch <= 0:
            raise ValueError(
                f"FallLimits needs positive finite max_roll and max_pitch (rad) and a finite "
                f"min_base_height (m), got {self}"
            )


class FallCheck:
    """Fallen when |roll| or |pitch| exceed their limits or the base origin is below
    ``min_base_height`` (world z). A NaN state counts as fallen."""

    def __init__(self, layout: StateLayout, limits: FallLimits) -> None:
        self._quat = as_index(layout.base_quat)
        self._z = int(layout.base_pos[2])
        self.limits = limits

    def __call__(self, qpos: np.ndarray) -> bool | np.ndarray:
        """Fallen? For one state (qpos (nq,), a bool) or a batch (qpos (N, nq), a bool array)."""
        batch = np.atleast_2d(qpos)
        fallen = self.check(batch[:, self._z], quat_to_rpy(batch[:, self._quat]))
        return bool(fallen[0]) if qpos.ndim == 1 else fallen

    def check(self, base_height: np.ndarray, rpy: np.ndarray) -> np.ndarray:
        """Fallen? From (N,) base heights and (N, 3) roll, pitch, yaw (e.g. a ``StateView``'s);
        written as "not upright" so that NaN anywhere falls."""
        limits = self.limits
        if len(base_height) == 1:  # one world: scalar maths is several times cheaper
            roll, pitch, _ = rpy[0].tolist()
            upright = (
                abs(roll) <= limits.max_roll
                and abs(pitch) <= limits.max_pitch
                and float(base_height[0]) >= limits.min_base_height
            )
            return np.array([not upright])
        upright = (
            (np.abs(rpy[:, 0]) <= limits.max_roll)
            & (np.abs(rpy[:, 1]) <= limits.max_pitch)
            & (base_height >= limits.min_base_height)
        )
        return ~upright

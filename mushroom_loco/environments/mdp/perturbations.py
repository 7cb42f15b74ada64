"""Perturbations as hooks: velocity pushes of the base at a fixed interval of each world."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mushroom_loco.environments.mdp.hooks import Hook

if TYPE_CHECKING:
    from mushroom_loco.environments.core.worlds import LocoWorlds


class VelocityPush(Hook):
    """Every ``interval`` s adds uniform(±max_xy) to the base's world xy velocity and uniform(±max_yaw)
    to its yaw rate (APEX Table 5: 5 s, 2.0 m/s, 1.5 rad/s). ``last_push[i]`` is world i's last
    (Δvx, Δvy, Δωz)."""

    def __init__(self, interval: float = 5.0, max_xy: float = 2.0, max_yaw: float = 1.5) -> None:
        if not (interval > 0 and max_xy >= 0 and max_yaw >= 0):
            raise ValueError(
                f"VelocityPush needs interval > 0 and maxima >= 0, got {interval}, {max_xy}, {max_yaw}"
            )
        self.interval, self.max_xy, self.max_yaw = interval, max_xy, max_yaw

    def bind(self, worlds: LocoWorlds) -> None:
        self.last_push = np.zeros((worlds.n_worlds, 3))
        self._lin = worlds.layout.base_lin_vel[:2]
        self._yaw = worlds.layout.base_ang_vel[2]

    def on_interval(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        limits = np.array([self.max_xy, self.max_xy, self.max_yaw])
        for i in ids:
            push = worlds.rngs[i].uniform(-limits, limits)
            qvel = worlds.datas[i].qvel
            qvel[self._lin] += push[:2]
            qvel[self._yaw] += push[2]
            self.last_push[i] = push
        worlds.refresh(ids)

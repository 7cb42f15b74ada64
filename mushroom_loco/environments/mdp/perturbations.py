"""Perturbations as hooks: velocity pushes of the base at a fixed interval of each world
(``VelocityPush``, training), or once at a fixed time of each episode (``Push``, a push-recovery test)."""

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


class Push(Hook):
    """One push per episode: ``time`` s after each world's reset, adds ``velocity`` (Δvx, Δvy in the
    world frame, m/s) and ``yaw_rate`` (Δωz, rad/s) to the base — the same disturbance for every
    world and episode, for push-recovery tests (``hooks=(Push(1.0, (0.0, 1.5)),)``)."""

    def __init__(
        self, time: float, velocity: tuple[float, float] = (0.0, 0.0), yaw_rate: float = 0.0
    ) -> None:
        push = np.array([*np.asarray(velocity, dtype=float).reshape(-1), float(yaw_rate)])
        if not (np.isfinite(time) and time > 0) or push.shape != (3,) or not np.all(np.isfinite(push)):
            raise ValueError(
                f"Push needs a time > 0 s, a finite (vx, vy) velocity and yaw rate, got {time}, {velocity}, "
                f"{yaw_rate}"
            )
        self.time, self.push = float(time), push

    def bind(self, worlds: LocoWorlds) -> None:
        self.step = max(int(round(self.time / worlds.dt)), 1)  # after this many control steps
        self._lin = worlds.layout.base_lin_vel[:2]
        self._yaw = worlds.layout.base_ang_vel[2]

    def after_step(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        due = ids[worlds.episode_step[ids] == self.step]
        for i in due:
            qvel = worlds.datas[i].qvel
            qvel[self._lin] += self.push[:2]
            qvel[self._yaw] += self.push[2]
        if len(due):
            worlds.refresh(due)

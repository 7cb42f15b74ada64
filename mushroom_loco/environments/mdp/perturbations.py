"""Perturbations as hooks: velocity pushes of the base at a fixed interval of each world
(``VelocityPush``, training), or once at a fixed time of each episode (``Push``, a push-recovery test)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mushroom_loco.environments.mdp.hooks import Hook

if TYPE_CHECKING:
    from mushroom_loco.environments.core.worlds import LocoWorlds


PUSH_MODES = ("add", "set")


class VelocityPush(Hook):
    """Every ``interval`` s adds uniform(±max_xy) to the base's world xy velocity and uniform(±max_yaw)
    to its yaw rate (APEX Table 5: 5 s, 2.0 m/s, 1.5 rad/s). ``mode="set"`` sets them to the draw
    instead (legged_gym's ``_push_robots``), and ``all_axes`` draws all three angular velocities
    (roll, pitch, yaw rates; the free joint's, base frame) from ±max_yaw, as the authors' Go2 code
    (``APEX_CODE_PUSH``). ``last_push[i]`` is world i's last draw (vx, vy, then the angular ones)."""

    def __init__(
        self,
        interval: float = 5.0,
        max_xy: float = 2.0,
        max_yaw: float = 1.5,
        mode: str = "add",
        all_axes: bool = False,
    ) -> None:
        if not (interval > 0 and max_xy >= 0 and max_yaw >= 0):
            raise ValueError(
                f"VelocityPush needs interval > 0 and maxima >= 0, got {interval}, {max_xy}, {max_yaw}"
            )
        if mode not in PUSH_MODES:
            raise ValueError(f"VelocityPush mode: expected one of {PUSH_MODES}, got {mode!r}")
        self.interval, self.max_xy, self.max_yaw = interval, max_xy, max_yaw
        self.mode, self.all_axes = mode, bool(all_axes)

    def bind(self, worlds: LocoWorlds) -> None:
        self.last_push = np.zeros((worlds.n_worlds, 5 if self.all_axes else 3))
        angular = worlds.layout.base_ang_vel if self.all_axes else worlds.layout.base_ang_vel[2:3]
        self._axes = np.r_[worlds.layout.base_lin_vel[:2], angular]

    def on_interval(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        limits = np.r_[self.max_xy, self.max_xy, np.full(len(self._axes) - 2, self.max_yaw)]
        for i in ids:
            push = worlds.rngs[i].uniform(-limits, limits)
            qvel = worlds.datas[i].qvel
            if self.mode == "add":
                qvel[self._axes] += push
            else:
                qvel[self._axes] = push
            self.last_push[i] = push
        worlds.refresh(ids)


APEX_CODE_PUSH = dict(interval=4.0, max_xy=0.6, max_yaw=0.8, mode="set", all_axes=True)
"""``VelocityPush(**APEX_CODE_PUSH)`` (a hook per env: it keeps per-world state), the authors'
go2_config.py pushes (HEAD): every 4 s the base's xy velocity set to U(±0.6) m/s and
its three angular velocities to U(±0.8) rad/s — Table 5's 5 s / ±2 m/s / ±1.5 rad/s added are
harsher (a ±2 m/s lateral kick against a set of at most 0.6). The code pushes all worlds on one
clock; here each world's own (as ``VelocityPush``)."""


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

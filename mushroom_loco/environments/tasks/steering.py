"""Steering (MAP, §3.4 eq. 7-8; MimicKit's ``task_steering`` env is the model): a target
direction and speed per world that change at random times within an episode, and its rewards.

``SteeringCommand`` draws, per world from ``worlds.rngs[i]``, a world-frame direction θ and a speed
v at each reset and again after a uniform ``change_interval`` of that world's episode time, and
writes them as ``DirectionSpeedGoal``'s goal (cos θ, sin θ, v) with ``worlds.set_goal`` (so the
``goal`` observation term and the core's ``target_velocity`` follow).

Reward terms (registered in ``REWARD_TERMS`` when this module is imported):

  steering_velocity  r_vel  = exp(−k ‖v_xy − v_tar d_tar‖²), v_xy the base's world xy velocity,
                     k ``scale`` (1 in MAP's eq.; MimicKit's ``reward_steering_vel_scale`` is 2.0);
                     ``zero_backwards`` as MimicKit: 0 while v_xy · d_tar < 0
  steering_facing    r_face = exp(−‖d_heading − d_tar‖²), d_heading the base's unit heading in
                     the xy plane (MAP's eq.); ``form="dot"`` is MimicKit's max(0, d_heading · d_tar)

r_task = w_tar r_vel + w_face r_face (eq. 7) are the weights of a reward group, e.g.
``Reward(groups={"task": {"steering_velocity": 0.7, "steering_facing": 0.3}})``: 0.7 / 0.3 are
MimicKit's steering weights (``reward_steering_tar_w`` / ``reward_steering_face_w`` of its heading
task, with ``tar_change_time`` 3.3-6.7 s); MAP gives no numbers. Both terms read the goal and the
state from the ``StateView`` only, so they work on N live worlds and on dataset rows alike.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mushroom_loco.environments.mdp.hooks import Hook
from mushroom_loco.environments.mdp.rewards import REWARD_TERMS, RewardContext, RewardTerm
from mushroom_loco.kinematics.view import StateView
from mushroom_loco.rotations import quat_to_rpy

if TYPE_CHECKING:
    from mushroom_loco.environments.core.worlds import LocoWorlds

Range = tuple[float, float]

# MimicKit's steering task weights (w_tar, w_face), vel scale and change times (s).
MIMICKIT_WEIGHTS = {"steering_velocity": 0.7, "steering_facing": 0.3}
MIMICKIT_VEL_SCALE = 2.0
MIMICKIT_CHANGE_INTERVAL = (3.3, 6.7)


def _pair(value: Range, option: str) -> tuple[float, float]:
    pair = tuple(float(v) for v in np.asarray(value, dtype=float).ravel())
    if len(pair) != 2 or not np.all(np.isfinite(pair)) or pair[0] > pair[1]:
        raise ValueError(
            f"SteeringCommand {option} must be a finite (low, high) with low <= high, got {value}"
        )
    return pair


class SteeringCommand(Hook):
    """Target direction and speed per world, redrawn at random times within each episode.

    Args:
        change_interval (Range, (3.3, 6.7)): s, the time to the next change is U(low, high)
            (MimicKit's ``tar_change_time_min/max``); low > 0;
        speed_range (Range, (0.0, 1.0)): m/s, v ~ U(low, high); the goal space's ``max_speed``
            must cover high (the observation bounds come from it);
        direction_range (Range, (−π, π)): rad, θ ~ U(low, high);
        relative_to (str, "world"): "world" draws θ in the world frame; "heading" adds the base's
            current heading, so e.g. direction_range (−π/4, π/4) is a turn of at most 45°.

    ``next_change[i]`` is world i's episode time (s) of its next change, ``changes[i]`` how many
    changes its episode has had (the reset draw not counted). Changes happen in ``after_step``, so
    the reward of the step at which a command changes already scores the new command.
    """

    def __init__(
        self,
        change_interval: Range = MIMICKIT_CHANGE_INTERVAL,
        speed_range: Range = (0.0, 1.0),
        direction_range: Range = (-np.pi, np.pi),
        relative_to: str = "world",
    ) -> None:
        self.change_interval = _pair(change_interval, "change_interval")
        if not self.change_interval[0] > 0:
            raise ValueError(f"SteeringCommand change_interval must be > 0 s, got {change_interval}")
        self.speed_range = _pair(speed_range, "speed_range")
        if self.speed_range[0] < 0:
            raise ValueError(f"SteeringCommand speed_range must be >= 0 m/s, got {speed_range}")
        self.direction_range = _pair(direction_range, "direction_range")
        if self.direction_range[1] - self.direction_range[0] > 2.0 * np.pi + 1e-9:
            raise ValueError(f"SteeringCommand direction_range spans more than 2π, got {direction_range}")
        if relative_to not in ("world", "heading"):
            raise ValueError(f"SteeringCommand relative_to must be 'world' or 'heading', got {relative_to!r}")
        self.relative_to = relative_to
        self.next_change = np.zeros(0)
        self.changes = np.zeros(0, dtype=int)

    def bind(self, worlds: LocoWorlds) -> None:
        space = worlds.goal_space
        if tuple(getattr(space, "names", ()))[:3] != ("cos_direction", "sin_direction", "speed"):
            raise ValueError(
                f"SteeringCommand needs a DirectionSpeedGoal goal space, got {type(space).__name__}"
            )
        high = getattr(space, "high", None)
        if high is not None and self.speed_range[1] > float(high[2]) + 1e-12:
            raise ValueError(
                f"SteeringCommand speed_range {self.speed_range} exceeds the goal space's max speed "
                f"{float(high[2])} m/s: build DirectionSpeedGoal(max_speed=...) to cover it"
            )
        self._quat = np.asarray(worlds.layout.base_quat)
        self.next_change = np.zeros(worlds.n_worlds)
        self.changes = np.zeros(worlds.n_worlds, dtype=int)

    def on_reset(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        self.changes[ids] = 0
        self._redraw(worlds, np.asarray(ids), now=np.zeros(len(ids)))

    def after_step(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        now = worlds.episode_step[ids] * worlds.dt
        due = now >= self.next_change[ids] - 1e-9
        if due.any():
            due_ids = np.asarray(ids)[due]
            self.changes[due_ids] += 1
            self._redraw(worlds, due_ids, now[due])

    def _redraw(self, worlds: LocoWorlds, ids: np.ndarray, now: np.ndarray) -> None:
        if len(ids) == 0:
            return
        goals = np.empty((len(ids), 3))
        for k, i in enumerate(ids):
            rng = worlds.rngs[i]
            theta = rng.uniform(*self.direction_range)
            if self.relative_to == "heading":
                theta += float(quat_to_rpy(worlds.qpos[i, self._quat])[2])
            speed = rng.uniform(*self.speed_range)
            self.next_change[i] = now[k] + rng.uniform(*self.change_interval)
            goals[k] = (np.cos(theta), np.sin(theta), speed)
        worlds.set_goal(ids, goals)


# rewards ---------------------------------------------------------------------------------
def target_direction(view: StateView) -> np.ndarray:
    """(N, 2) unit target directions d_tar of the goals (cos θ, sin θ, v)."""
    goal = view.require("goal", view.goal)
    d = np.asarray(goal[:, :2], dtype=float)
    norm = np.linalg.norm(d, axis=-1, keepdims=True)
    return d / np.where(norm > 0.0, norm, 1.0)


def heading_direction(view: StateView) -> np.ndarray:
    """(N, 2) unit heading d_heading: the base's x axis projected onto the xy plane."""
    yaw = view.rpy[:, 2]
    return np.stack([np.cos(yaw), np.sin(yaw)], axis=-1)


class SteeringVelocity(RewardTerm):
    """r_vel = exp(−scale ‖v_xy − v_tar d_tar‖²) with the base's world xy velocity (MAP eq. 7)."""

    def __init__(self, scale: float = 1.0, zero_backwards: bool = False) -> None:
        if not (np.isfinite(scale) and scale > 0):
            raise ValueError(f"steering_velocity scale must be > 0, got {scale}")
        self.scale, self.zero_backwards = float(scale), bool(zero_backwards)

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        view = ctx.view
        d_tar = target_direction(view)
        velocity = view.qvel[:, view.idx.lin_vel][:, :2]
        err = velocity - view.goal[:, 2:3] * d_tar
        value = np.exp(-self.scale * np.sum(err * err, axis=-1))
        if self.zero_backwards:
            value = np.where(np.sum(velocity * d_tar, axis=-1) < 0.0, 0.0, value)
        return value


class SteeringFacing(RewardTerm):
    """r_face = exp(−‖d_heading − d_tar‖²) (MAP eq. 7), or MimicKit's max(0, d_heading · d_tar)."""

    def __init__(self, form: str = "exp") -> None:
        if form not in ("exp", "dot"):
            raise ValueError(f"steering_facing form must be 'exp' or 'dot', got {form!r}")
        self.form = form

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        heading, d_tar = heading_direction(ctx.view), target_direction(ctx.view)
        if self.form == "dot":
            return np.maximum(np.sum(heading * d_tar, axis=-1), 0.0)
        err = heading - d_tar
        return np.exp(-np.sum(err * err, axis=-1))


REWARD_TERMS.register("steering_velocity", SteeringVelocity)
REWARD_TERMS.register("steering_facing", SteeringFacing)

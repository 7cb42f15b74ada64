"""Walk specification and footstep plan: where and when each foot stands, as knot sequences.

A walk follows a "path" point c(t) with heading θ(t): it moves at the commanded velocity (heading
frame) and turn rate for (n_steps - 1) step durations, and stands still before and after. Foot k
lands at the path pose of the middle of the single support during which it carries the body,
offset by ±width/2 sideways, so each step advances the feet by step_length and the heading by
turn_rate · step_duration; the last step lands beside the other foot (end in double support).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

ARM_MODES = ("box", "swing")
SIDES = ("left", "right")
MIN_FOOT_GAP = 0.1  # m between foot centres (sideways, heading frame): soles are 0.072 m wide


@dataclass(frozen=True)
class WalkPlan:
    """One walk, start and end standing in double support.

    Speed is step_length / step_duration along ``direction`` (rad, heading frame: 0 forward,
    +π/2 to the left); the walk covers (n_steps - 1) · step_length and turns by
    turn_rate · (n_steps - 1) · step_duration.
    """

    step_length: float = 0.25
    step_width: float = 0.23
    step_duration: float = 0.5
    double_support_fraction: float = 0.2
    n_steps: int = 20
    direction: float = 0.0
    turn_rate: float = 0.0
    step_height: float = 0.06
    pelvis_height: float = 0.75
    arms: str = "box"
    stand_duration: float = 1.0

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if name == "arms":
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"{name}: expected a finite number, got {value!r}")
        positive = ("step_width", "step_duration", "pelvis_height", "stand_duration")
        for name in positive:
            if not getattr(self, name) > 0:
                raise ValueError(f"{name}: must be > 0, got {getattr(self, name)!r}")
        for name in ("step_length", "step_height"):
            if getattr(self, name) < 0:
                raise ValueError(f"{name}: must be >= 0, got {getattr(self, name)!r}")
        if not 0 < self.double_support_fraction < 1:
            raise ValueError(
                f"double_support_fraction: must be in (0, 1), got {self.double_support_fraction!r}"
            )
        if int(self.n_steps) != self.n_steps or self.n_steps < 2:
            raise ValueError(f"n_steps: must be an integer >= 2, got {self.n_steps!r}")
        shift = max(self.double_support_fraction, 0.5) * self.step_duration
        if self.stand_duration <= shift:
            raise ValueError(
                f"stand_duration: must exceed the first weight shift of {shift:.3g} s, "
                f"got {self.stand_duration!r}"
            )
        if self.arms not in ARM_MODES:
            raise ValueError(f"arms: expected one of {ARM_MODES}, got {self.arms!r}")
        lateral = abs(self.step_length * math.sin(self.direction))
        if self.step_width - lateral < MIN_FOOT_GAP:
            raise ValueError(
                f"step_width: {self.step_width} m minus the sideways step {lateral:.3f} m leaves the "
                f"feet closer than {MIN_FOOT_GAP} m"
            )

    @property
    def speed(self) -> float:
        return self.step_length / self.step_duration

    @property
    def velocity(self) -> np.ndarray:
        """Commanded (vx, vy) in the heading frame while walking."""
        return self.speed * np.array([math.cos(self.direction), math.sin(self.direction)])

    @property
    def single_support(self) -> float:
        return (1.0 - self.double_support_fraction) * self.step_duration

    @property
    def walk_start(self) -> float:
        """Time the path starts moving (s)."""
        return self.stand_duration + 0.5 * self.single_support

    @property
    def walk_duration(self) -> float:
        return (self.n_steps - 1) * self.step_duration

    @property
    def duration(self) -> float:
        return 2.0 * self.stand_duration + self.n_steps * self.step_duration

    def first_swing(self) -> int:
        """0 (left) or 1 (right): step first with the foot on the side the body moves or turns to."""
        lateral = self.velocity[1]
        toward = lateral if abs(lateral) > 1e-9 else self.turn_rate
        return 1 if toward < -1e-12 else 0


def path_pose(plan: WalkPlan, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Path position (..., 2) and heading (...) at times t (closed form of the unicycle)."""
    tau = np.clip(np.asarray(t, dtype=np.float64) - plan.walk_start, 0.0, plan.walk_duration)
    w = plan.turn_rate
    yaw = w * tau
    # ∫0^τ R(w s) ds = [[S, -C], [C, S]] with S = sin(wτ)/w, C = (1 - cos(wτ))/w (finite at w = 0).
    s = tau * np.sinc(w * tau / np.pi)
    c = 0.5 * w * tau**2 * np.sinc(w * tau / (2.0 * np.pi)) ** 2
    vx, vy = plan.velocity
    pos = np.stack([s * vx - c * vy, c * vx + s * vy], axis=-1)
    return pos, yaw


def commanded_velocity(plan: WalkPlan, t: np.ndarray) -> np.ndarray:
    """(vx, vy, wz) in the heading frame: the command while the path moves, 0 while standing."""
    t = np.asarray(t, dtype=np.float64)
    moving = (t >= plan.walk_start) & (t < plan.walk_start + plan.walk_duration)
    command = np.array([*plan.velocity, plan.turn_rate])
    return np.where(moving[:, None], command, 0.0)


@dataclass(frozen=True)
class FootKnots:
    """Poses (x, y, yaw) of one foot at knot times; segment i (knots i → i+1) is a swing if swing[i]."""

    times: np.ndarray  # (K,)
    poses: np.ndarray  # (K, 3)
    swing: np.ndarray  # (K - 1,) bool


@dataclass(frozen=True)
class FootstepPlan:
    """Both feet's knot sequences and the footholds in landing order."""

    plan: WalkPlan
    feet: tuple[FootKnots, FootKnots]
    footholds: np.ndarray  # (n_steps, 3): x, y, yaw of each landing
    swing_side: np.ndarray  # (n_steps,) 0 left / 1 right
    initial: np.ndarray  # (2, 3) standing poses of left and right


def _offset(pos: np.ndarray, yaw: np.ndarray, lateral: np.ndarray | float) -> np.ndarray:
    """Points ``lateral`` metres to the left of path poses (pos, yaw)."""
    lateral = np.asarray(lateral, dtype=np.float64)[..., None]
    return pos + lateral * np.stack([-np.sin(yaw), np.cos(yaw)], axis=-1)


def plan_footsteps(plan: WalkPlan) -> FootstepPlan:
    """Footholds and swing timing of ``plan`` (see the module docstring for the placement rule)."""
    half = 0.5 * plan.step_width * np.array([1.0, -1.0])  # left foot on +y of the heading frame
    p0, y0 = path_pose(plan, np.zeros(2))
    initial = np.column_stack([_offset(p0, y0, half), y0])
    k = np.arange(plan.n_steps)
    side = (plan.first_swing() + k) % 2
    lift = plan.stand_duration + k * plan.step_duration
    land = lift + plan.single_support
    carry_mid = lift + plan.step_duration + 0.5 * plan.single_support
    pos, yaw = path_pose(plan, carry_mid)
    footholds = np.column_stack([_offset(pos, yaw, half[side]), yaw])
    feet = []
    for s in (0, 1):
        mine = np.flatnonzero(side == s)
        times = [0.0]
        poses = [initial[s]]
        swing = []
        for i in mine:
            times += [lift[i], land[i]]
            poses += [poses[-1], footholds[i]]
            swing += [False, True]
        times.append(plan.duration)
        poses.append(poses[-1])
        swing.append(False)
        feet.append(FootKnots(np.array(times), np.array(poses), np.array(swing, dtype=bool)))
    return FootstepPlan(plan, (feet[0], feet[1]), footholds, side, initial)


def stance_flags(steps: FootstepPlan, t: np.ndarray) -> np.ndarray:
    """(T, 2) bool: True while a foot is on the ground (not in a swing segment)."""
    out = np.ones((len(t), 2), dtype=bool)
    for s, knots in enumerate(steps.feet):
        seg = np.clip(np.searchsorted(knots.times, t, side="right") - 1, 0, len(knots.swing) - 1)
        inside = (t > knots.times[seg]) & (t < knots.times[seg + 1])
        out[:, s] = ~(knots.swing[seg] & inside)
    return out


def zmp_knots(steps: FootstepPlan) -> tuple[np.ndarray, np.ndarray]:
    """Knot times and ZMP positions (K, 2): at the stance foot in single support, moved between the
    feet in double support, at the middle of the feet while standing."""
    plan = steps.plan
    feet_now = steps.initial[:, :2].copy()
    ds = plan.double_support_fraction * plan.step_duration
    shift = max(ds, 0.5 * plan.step_duration)  # first weight shift: slower than a regular one
    times = [0.0, plan.stand_duration - shift]
    points = [feet_now.mean(axis=0)] * 2
    for i, s in enumerate(steps.swing_side):
        lift = plan.stand_duration + i * plan.step_duration
        stance = feet_now[1 - s].copy()
        times += [lift, lift + plan.single_support]
        points += [stance, stance]
        feet_now[s] = steps.footholds[i, :2]
    end = plan.stand_duration + plan.n_steps * plan.step_duration
    settle = min(end - plan.double_support_fraction * plan.step_duration + shift, plan.duration)
    times += [settle, plan.duration]
    points += [feet_now.mean(axis=0)] * 2
    return np.array(times), np.array(points)

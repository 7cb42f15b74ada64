"""Gaits as stance duration, duty factor and per-leg phase offsets, and the scheduler that turns
time and measured contacts into each leg's state (stance or swing) and phase.

Legs in spec order (FR, FL, RR, RL). A leg's phase φ ∈ [0, 1) advances by dt / T with the cycle
T = stance_duration / duty_factor; the leg is in stance for φ < duty_factor. Contact handling:
a swing foot that touches down in the second half of its swing switches to stance early; a stance
foot that has not touched down yet stays in a late swing (lowering) until it does, up to a margin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mushroom_loco.registry import Registry, UnknownNameError


class UnknownGaitError(UnknownNameError):
    """An unknown gait name; the message lists the valid ones."""


@dataclass(frozen=True)
class Gait:
    """stance_duration (s), duty_factor, phase_offsets per leg (FR, FL, RR, RL); foothold_width:
    footholds land at this fraction of the thigh joints' lateral offset (1: under the hips)."""

    stance_duration: float
    duty_factor: float
    phase_offsets: tuple[float, float, float, float]
    foothold_width: float = 1.0

    def __post_init__(self) -> None:
        if self.stance_duration <= 0 or not 0 < self.duty_factor < 1:
            raise ValueError(f"need stance_duration > 0 and 0 < duty_factor < 1, got {self}")
        if not 0 <= self.foothold_width <= 1:
            raise ValueError(f"foothold_width must be in [0, 1], got {self.foothold_width}")

    @property
    def period(self) -> float:
        return self.stance_duration / self.duty_factor

    @property
    def swing_duration(self) -> float:
        return self.period - self.stance_duration


GAITS: Registry[Gait] = Registry("gait", error=UnknownGaitError)
# The thesis expert's trot: stance 0.3 s, duty 0.6, phases FR 0.9, FL 0, RR 0, RL 0.9 in
# motion_imitation's convention (full-cycle phase, initial states swing/stance/stance/swing,
# each cycle starting with the initial state). In our stance-first convention FR and RL start at
# 83 % of stance, i.e. φ = 0.5: the diagonal pairs are half a cycle apart.
GAITS.register("trot", Gait(0.3, 0.6, (0.5, 0.0, 0.0, 0.5)))
# Pace: a lateral pair stands alone, so the CoM is ~0.14 m beside its support line and holding
# the roll would need |f_y| / f_z ≈ 0.14 / 0.3 > μ. With the trot's timing and hip-wide footholds
# both the A1 and the Go2 roll over within the first swing (measured); with 0.15 s stances and
# footholds at 30 % of the hip width (support line near the CoM) both pace at 0.5 m/s.
GAITS.register("pace", Gait(0.15, 0.6, (0.0, 0.5, 0.0, 0.5), foothold_width=0.3))
GAITS.register("pronk", Gait(0.25, 0.6, (0.0, 0.0, 0.0, 0.0)))
GAITS.register("bound", Gait(0.25, 0.6, (0.0, 0.0, 0.5, 0.5)))
GAITS.register("walk", Gait(0.45, 0.75, (0.0, 0.5, 0.75, 0.25)))


def get_gait(name: str) -> Gait:
    return GAITS.get(name)


class GaitScheduler:
    """Tracks each leg's phase and contact state over time."""

    def __init__(self, gait: Gait, late_touchdown_margin: float = 0.15) -> None:
        self.gait = gait
        self.late_margin = late_touchdown_margin
        self.phase = np.array(gait.phase_offsets, dtype=float) % 1.0
        self.in_stance = self.phase < gait.duty_factor

    def reset(self) -> None:
        self.phase = np.array(self.gait.phase_offsets, dtype=float) % 1.0
        self.in_stance = self.phase < self.gait.duty_factor

    def desired_stance(self, phase: np.ndarray | None = None) -> np.ndarray:
        phase = self.phase if phase is None else phase
        return phase < self.gait.duty_factor

    def swing_progress(self) -> np.ndarray:
        """Fraction of the swing done per leg (0 at lift-off, 1 at planned touch-down)."""
        duty = self.gait.duty_factor
        return np.clip((self.phase - duty) / (1.0 - duty), 0.0, 1.0)

    def update(self, dt: float, contacts: np.ndarray) -> np.ndarray:
        """Advance by ``dt`` and return per-leg stance flags after contact handling."""
        self.phase = (self.phase + dt / self.gait.period) % 1.0
        desired = self.desired_stance()
        progress = self.swing_progress()
        early = ~desired & contacts & (progress > 0.5)
        # just entered planned stance but the foot is still in the air: late touch-down
        stance_time = self.phase * self.gait.period
        late = desired & ~contacts & (stance_time < self.late_margin * self.gait.stance_duration)
        self.in_stance = (desired & ~late) | early
        return self.in_stance

    def contact_schedule(self, horizon: int, dt: float) -> np.ndarray:
        """Planned stance flags (horizon, 4) for the MPC, starting at the next step."""
        steps = np.arange(1, horizon + 1)[:, None] * dt / self.gait.period
        schedule = self.desired_stance((self.phase[None, :] + steps) % 1.0)
        schedule[0] = self.in_stance
        return schedule

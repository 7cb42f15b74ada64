"""Several reference gaits in one policy by partitioning the phase (APEX, section 2.3).

``MultiGaitReference`` holds K clips (one per gait); gait k owns the phase interval [k/K, (k+1)/K).
Each world carries its gait and its place in that gait's clip, and loops within that clip only, so a
world never runs from one gait into the next. The published phase is φ = (k + local/len_k) / K: the
policy can tell the gaits apart by the interval and, within it, where in the clip the reference is.

At deployment APEX selects a gait by holding φ constant: ``hold_phase(φ)`` puts every world in the
gait whose interval holds φ and makes every world observe φ itself; the reference keeps advancing
inside that gait, so the action prior and the imitation terms still follow a meaningful target.

Transitions: the clips hold none. With ``switch_interval`` every world draws another gait every
that many seconds of its episode and goes on at the same relative position in the new clip; the
robot's state is left alone, so the policy has to learn how to get from one gait into the other.

The clips are concatenated: ``frame`` is a row of the concatenation, so everything that reads
``joint_pos[frame]`` etc. of a ``ReferenceMotion`` (imitation terms, the tracking evaluator) works
unchanged. A clip of several trajectories is treated as one loop, as ``ReferenceMotion`` does.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from mushroom_loco.datasets import concatenate
from mushroom_loco.environments.motion.reference import ReferenceMotion

if TYPE_CHECKING:
    from mushroom_loco.datasets import TrajectoryDataset
    from mushroom_loco.environments.core.worlds import LocoWorlds

OBSERVED_PHASES = ("progress", "midpoint")


class MultiGaitReference(ReferenceMotion):
    """K reference clips, gait k on the phase interval [k/K, (k+1)/K).

    Args:
        gaits (Sequence[tuple[str, TrajectoryDataset]]): (gait name, clip) pairs, in interval order;
            all clips of one robot, one rate and the same fields;
        rsi (bool, True): at reset, start at a random frame of the world's gait, in the clip's
            state (xy zeroed); False: at the gait's first frame, the robot in the env's own start
            state. The gait itself is drawn uniformly either way (without RSI as well: otherwise
            only one gait would ever be practised);
        commands_from_clip (bool, True): the goal of each step is the command of the world's clip;
        switch_interval (float, None): seconds of a world's episode between gait switches (to
            another gait, uniformly; same relative position in the new clip); None: the gait is
            drawn at reset only;
        observed_phase (str, "progress"): "progress": φ = (k + local/len_k)/K as APEX's paper
            describes; "midpoint": the interval's midpoint (k + 0.5)/K, constant per gait, so that
            training sees the very values that ``hold_phase`` holds at deployment (the authors'
            released code observes a per-skill constant in its multi-skill mode);
        reward_frame (str, "next"): as ``ReferenceMotion``'s.

    Per world (after ``bind``): ``gait`` (index), ``local`` (frame in the gait's clip), ``frame``
    (row of the concatenation). Randomness comes only from the worlds' generators.
    """

    def __init__(
        self,
        gaits: Sequence[tuple[str, TrajectoryDataset]],
        rsi: bool = True,
        commands_from_clip: bool = True,
        switch_interval: float | None = None,
        observed_phase: str = "progress",
        reward_frame: str = "next",
    ) -> None:
        gaits = list(gaits)
        _check_gaits(gaits)
        if switch_interval is not None and not (math.isfinite(switch_interval) and switch_interval > 0):
            raise ValueError(
                f"switch_interval must be a positive number of seconds or None, got {switch_interval}"
            )
        if observed_phase not in OBSERVED_PHASES:
            raise ValueError(f"observed_phase must be one of {OBSERVED_PHASES}, got {observed_phase!r}")
        self.names = tuple(name for name, _ in gaits)
        self.clips = tuple(clip for _, clip in gaits)
        self.n_gaits = len(gaits)
        self.lengths = np.array([len(clip) for clip in self.clips], dtype=int)
        self.starts = np.concatenate([[0], np.cumsum(self.lengths)[:-1]]).astype(int)
        self.interval = switch_interval  # the core calls on_interval at this period (None: never)
        self.switch_interval = switch_interval
        self.observed_phase = observed_phase
        self.held: float | None = None
        super().__init__(
            concatenate(self.clips), rsi=rsi, commands_from_clip=commands_from_clip, reward_frame=reward_frame
        )

    # phase <-> gait ----------------------------------------------------------------------------
    def gait_of(self, phase: float) -> int:
        """Index of the gait whose interval holds ``phase`` ∈ [0, 1)."""
        return min(int(math.floor(_check_phase(phase) * self.n_gaits)), self.n_gaits - 1)

    def midpoint(self, gait: int | str) -> float:
        """The middle of a gait's interval, (k + 0.5)/K: the φ to hold to execute it."""
        return (self._index(gait) + 0.5) / self.n_gaits

    def hold_phase(self, value: float | None) -> None:
        """Hold every world's observed φ at ``value`` and put every world in that interval's gait
        (at the same relative position in its clip); None releases it, and φ runs on from where
        each world stands. The worlds see it in the observation of their next step or reset (a
        hook publishes only then); the reference keeps advancing within the held gait."""
        if value is None:
            self.held = None
            return
        gait = self.gait_of(value)
        self.held = float(value)
        if hasattr(self, "gait"):  # bound: switch the worlds now
            self._switch(np.flatnonzero(self.gait != gait), np.full(len(self.gait), gait))

    # hook --------------------------------------------------------------------------------------
    def bind(self, worlds: LocoWorlds) -> None:
        super().bind(worlds)
        self.gait = np.zeros(worlds.n_worlds, dtype=int)
        self.local = np.zeros(worlds.n_worlds, dtype=int)
        if self.held is not None:
            self.gait[:] = self.gait_of(self.held)
        self.frame[:] = self.starts[self.gait]

    def on_reset(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        given = getattr(worlds, "given_start", None)
        placed = []
        for i in ids:
            rng = worlds.rngs[i]
            gait = self.gait_of(self.held) if self.held is not None else int(rng.integers(self.n_gaits))
            self.gait[i] = gait
            self.local[i] = rng.integers(self.lengths[gait]) if self.rsi else 0
            self.frame[i] = self.starts[gait] + self.local[i]
            self._mark_reset(i)
            if self.rsi and not (given is not None and given[i]):  # a state given to reset is used as it is
                self._put_in_clip_state(worlds, i)
                placed.append(i)
        if placed:
            worlds.refresh(np.asarray(placed))
        self._publish(worlds, ids)

    def after_step(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        self._previous_frame[ids] = self.frame[ids]
        self.local[ids] = (self.local[ids] + 1) % self.lengths[self.gait[ids]]
        self.frame[ids] = self.starts[self.gait[ids]] + self.local[ids]
        self._publish(worlds, ids)

    def on_interval(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        if self.held is not None or self.n_gaits < 2:
            return
        # another gait, uniformly: the current one shifted by 1 .. K-1
        shifts = np.array([worlds.rngs[i].integers(1, self.n_gaits) for i in ids], dtype=int)
        targets = self.gait.copy()
        targets[ids] = (self.gait[ids] + shifts) % self.n_gaits
        self._switch(ids, targets)
        self._publish(worlds, ids)

    # internals ---------------------------------------------------------------------------------
    def _switch(self, ids: np.ndarray, targets: np.ndarray) -> None:
        """Move worlds ``ids`` to gaits ``targets[ids]`` at the same relative position of the clip."""
        old, new = self.gait[ids], targets[ids]
        self.local[ids] = self.local[ids] * self.lengths[new] // self.lengths[old]
        self.gait[ids] = new
        self.frame[ids] = self.starts[new] + self.local[ids]

    def _publish(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        gaits = self.gait[ids]
        if self.held is not None:
            worlds.phase[ids] = self.held
        elif self.observed_phase == "midpoint":
            worlds.phase[ids] = (gaits + 0.5) / self.n_gaits
        else:
            worlds.phase[ids] = (gaits + self.local[ids] / self.lengths[gaits]) / self.n_gaits
        frames = self.frame[ids]
        if self._control is not None:
            self._control.prior_targets[ids] = self.joint_pos[frames]
        if self.commands_from_clip:
            worlds.set_goal(ids, self.clip.goals[frames])

    def _index(self, gait: int | str) -> int:
        if isinstance(gait, str):
            if gait not in self.names:
                raise ValueError(f"unknown gait {gait!r}; the gaits are {list(self.names)}")
            return self.names.index(gait)
        if not 0 <= int(gait) < self.n_gaits:
            raise ValueError(f"gait index {gait} out of range for {self.n_gaits} gaits")
        return int(gait)


def _check_phase(phase: float) -> float:
    phase = float(phase)
    if not (math.isfinite(phase) and 0.0 <= phase < 1.0):
        raise ValueError(f"a phase must lie in [0, 1), got {phase}")
    return phase


def _check_gaits(gaits: list) -> None:
    """Clear errors for what would otherwise fail deep inside (or, worse, silently misalign)."""
    if not gaits:
        raise ValueError("MultiGaitReference needs at least one (gait name, clip) pair, got none")
    for item in gaits:
        if not (isinstance(item, tuple | list) and len(item) == 2 and isinstance(item[0], str) and item[0]):
            raise ValueError(f"expected (gait name, clip) pairs with a non-empty name, got {item!r}")
        if len(item[1]) == 0:
            raise ValueError(f"the clip of gait {item[0]!r} is empty")
    names = [name for name, _ in gaits]
    if len(set(names)) != len(names):
        raise ValueError(f"gait names must be distinct, got {names}")
    first_name, first = gaits[0]
    for name, clip in gaits[1:]:
        if clip.robot != first.robot:
            raise ValueError(
                f"gait {name!r}'s clip is for robot {clip.robot!r}, gait {first_name!r}'s for {first.robot!r}"
            )
        if not math.isclose(clip.frequency, first.frequency, rel_tol=1e-9):
            raise ValueError(
                f"gait {name!r}'s clip runs at {clip.frequency} Hz, gait {first_name!r}'s at "
                f"{first.frequency} Hz; resample them to one rate (mushroom_loco.datasets.resample)"
            )

"""Hooks: how study pieces (commands, pushes, force curricula, randomization) plug into the core.

A hook is called by ``LocoWorlds`` at fixed points, always with the indices of the worlds
concerned, so each world keeps its own timing:

- ``on_reset(worlds, ids)``: after the worlds ``ids`` were put at their start state;
- ``on_interval(worlds, ids)``: every ``interval`` seconds of each world's episode (command
  resampling, pushes, force redraws), counted from that world's reset;
- ``after_step(worlds, ids)``: after every control step of the stepped worlds (before the
  fall check, rewards and the observation are computed).

Hooks may write into the worlds' ``MjData`` (``worlds.datas``) and per-world state
(``worlds.goal``, ``worlds.phase``); after editing qpos/qvel call ``worlds.refresh(ids)``.
They read the training progress from ``worlds.progress`` for curricula and schedules. A hook
whose state observation terms, rewards or terminations read publishes it in ``bind`` under a
name in ``worlds.hook_state`` (live views hand it out: ``StateView.published(name)``) and
declares the term sizes that depend on it in ``observation_sizes`` (e.g. the tracked reference,
tracking.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from mushroom_loco.environments.core.worlds import LocoWorlds


@dataclass
class TrainingProgress:
    """Where training stands, set by the agent or the training loop; saved with checkpoints."""

    global_step: int = 0  # environment steps collected over all worlds
    iteration: int = 0  # policy updates (fits) made
    action_prior_weight: float = 0.0  # w of an action-prior control law (APEX decays it; 0: deployment)

    def update(
        self,
        global_step: int | None = None,
        iteration: int | None = None,
        action_prior_weight: float | None = None,
    ) -> None:
        """Set the given fields (None leaves a field as it is)."""
        if global_step is not None:
            self.global_step = int(global_step)
        if iteration is not None:
            self.iteration = int(iteration)
        if action_prior_weight is not None:
            self.action_prior_weight = float(action_prior_weight)

    def state_dict(self) -> dict[str, float]:
        return {
            "global_step": int(self.global_step),
            "iteration": int(self.iteration),
            "action_prior_weight": float(self.action_prior_weight),
        }

    def load_state_dict(self, state: dict[str, float]) -> None:
        self.global_step = int(state["global_step"])
        self.iteration = int(state["iteration"])
        self.action_prior_weight = float(state.get("action_prior_weight", 0.0))


class Hook:
    """Base class; override what you need. ``interval`` (s) enables ``on_interval``."""

    interval: float | None = None

    def observation_sizes(self) -> dict[str, int]:
        """``ObsSizes`` fields that terms reading this hook's state depend on (called before ``bind``)."""
        return {}

    def bind(self, worlds: LocoWorlds) -> None:
        """Called once when the core is built (allocate per-world state here)."""

    def on_reset(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        pass

    def on_interval(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        pass

    def after_step(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        pass


class PhaseClock(Hook):
    """Advances each world's phase by dt / period per step and restarts it at reset (e.g. a gait
    or reference-clip phase the ``phase`` observation term reads)."""

    def __init__(self, period: float, start: float = 0.0) -> None:
        if not period > 0.0:
            raise ValueError(f"PhaseClock needs a period > 0 s, got {period}")
        self.period, self.start = period, start

    def on_reset(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        worlds.phase[ids] = self.start

    def after_step(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        worlds.phase[ids] = (worlds.phase[ids] + worlds.dt / self.period) % 1.0

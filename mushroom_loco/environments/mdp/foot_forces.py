"""The thesis's foot-force observation (the thesis's code, not its text): 12 features appended to
the 37-D policy observation, so its policy sees 49.

What the thesis's A1 env (robfiras/mushroom-rl's ``UnitreeA1``) computes, and this module
reproduces: per foot (order FL, FR, RL, RR) the force of the *first* floor contact of that foot's
geom, from ``mj_contactForce`` in the contact frame (normal, tangent 1, tangent 2; zero without
contact), averaged over the last ``window`` = 10 control steps (0.1 s at 100 Hz) and divided by
1000. The one change: the window restarts with each episode (the thesis's never empties, so an
episode's first 0.1 s carries the previous one's feet). The discriminator never sees these
features (the thesis's expert states are 37-D), and dataset rows cannot compute them.

``ContactForceWindow`` is the hook that keeps the windows; the term ``foot_forces_window`` reads it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np

from mushroom_loco.environments.mdp.hooks import Hook
from mushroom_loco.environments.mdp.observation import observation_term
from mushroom_loco.kinematics.view import StateView

if TYPE_CHECKING:
    from mushroom_loco.environments.core.worlds import LocoWorlds

FOOT_FORCE_STATE = "foot_force_window"
THESIS_FOOT_ORDER = ("FL", "FR", "RL", "RR")  # the thesis code's order of the 12 features
THESIS_FORCE_SCALE = 1e-3  # "mean_grf / 1000."


class ContactForceWindow(Hook):
    """Per-world running mean of the feet's contact-frame floor forces over the last ``window``
    control steps, published for the ``foot_forces_window`` term.

    Args:
        window (int, 10): control steps averaged (the thesis: its ``n_substeps`` = 10);
        scale (float, 1e-3): factor on the forces (the thesis divides by 1000);
        floor_geom (str, "floor"): the geom the feet's contacts are taken with.
    """

    def __init__(
        self, window: int = 10, scale: float = THESIS_FORCE_SCALE, floor_geom: str = "floor"
    ) -> None:
        if window < 1:
            raise ValueError(f"ContactForceWindow needs window >= 1, got {window}")
        if not np.isfinite(scale) or scale <= 0:
            raise ValueError(f"ContactForceWindow needs a finite scale > 0, got {scale}")
        self.window, self.scale, self.floor_geom = int(window), float(scale), floor_geom

    def bind(self, worlds: LocoWorlds) -> None:
        model = worlds.model
        by_prefix = {geom.split("_")[0]: geom for geom in worlds.robot.foot_geoms}
        missing = [foot for foot in THESIS_FOOT_ORDER if foot not in by_prefix]
        if missing:
            raise ValueError(f"the robot has no foot geoms for {missing}; it has {worlds.robot.foot_geoms}")
        self._feet = np.array([model.geom(by_prefix[foot]).id for foot in THESIS_FOOT_ORDER])
        self._floor = model.geom(self.floor_geom).id
        n = worlds.n_worlds
        self.history = np.zeros((n, self.window, 3 * len(self._feet)))
        self.count = np.zeros(n, dtype=int)  # rows filled since the episode began (≤ window)
        self._next = np.zeros(n, dtype=int)
        worlds.hook_state[FOOT_FORCE_STATE] = self

    def on_reset(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        self.history[ids] = 0.0
        self.count[ids] = 0
        self._next[ids] = 0
        self._push(worlds, ids)

    def after_step(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        self._push(worlds, ids)

    def mean(self) -> np.ndarray:
        """(N, 12) the windows' means (scaled)."""
        return self.history.sum(axis=1) / np.maximum(self.count, 1)[:, None]

    def _push(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        for i in np.asarray(ids).ravel():
            self.history[i, self._next[i]] = self.scale * self.first_contact_forces(
                worlds.model, worlds.datas[i]
            )
            self._next[i] = (self._next[i] + 1) % self.window
            self.count[i] = min(self.count[i] + 1, self.window)

    def first_contact_forces(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """(12,) per foot the contact-frame force of its first floor contact (zero without one)."""
        out = np.zeros((len(self._feet), 3))
        found = np.zeros(len(self._feet), dtype=bool)
        wrench = np.zeros(6)
        for c in range(data.ncon):
            contact = data.contact[c]
            pair = (contact.geom1, contact.geom2)
            if self._floor not in pair:
                continue
            other = pair[1] if pair[0] == self._floor else pair[0]
            hits = np.flatnonzero((self._feet == other) & ~found)
            if len(hits):
                mujoco.mj_contactForce(model, data, c, wrench)
                out[hits[0]] = wrench[:3]
                found[hits[0]] = True
        return out.ravel()


@observation_term("foot_forces_window", lambda s: 12)
def foot_forces_window(view: StateView) -> np.ndarray:
    return view.published(FOOT_FORCE_STATE).mean()

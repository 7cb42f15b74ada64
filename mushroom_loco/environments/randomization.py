"""Per-world model parameters (domain randomization) as a hook.

``ModelRandomizer`` gives every world its own ``MjModel`` copy (``LocoWorlds.own_models``) and
draws that world's parameters from its own random generator: at every reset of the world
(``redraw="reset"``) or once, at the world's first reset (``redraw="once"``), after which they
stay put across resets. Each parameter scales or offsets the *nominal* value of the base model,
so repeated draws do not compound.

Parameters (``uniform(low, high)`` each):
  body_mass      scale of the masses (and inertias) of ``bodies`` (default: the base body)
  base_com       offset (m) added to the base body's CoM, per axis
  friction       scale of the sliding friction of every geom
  kp, kd         scale of the PD gains: ``PDControl``'s per-world arrays, or MuJoCo position
                 actuators' gain/bias parameters
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mushroom_loco.environments.control import PDControl, PositionControl
from mushroom_loco.environments.hooks import Hook

if TYPE_CHECKING:
    from mushroom_loco.environments.core import LocoWorlds

Range = tuple[float, float]


@dataclass(frozen=True)
class RandomizationRanges:
    """Uniform ranges of the per-world parameters; None leaves a parameter nominal."""

    body_mass: Range | None = None  # scale
    bodies: tuple[str, ...] | None = None  # bodies whose mass is scaled; None: the base body
    base_com: Range | None = None  # m, offset per axis
    friction: Range | None = None  # scale of sliding friction
    kp: Range | None = None  # scale
    kd: Range | None = None  # scale

    def __post_init__(self) -> None:
        for name in ("body_mass", "base_com", "friction", "kp", "kd"):
            value = getattr(self, name)
            if value is not None and not (
                len(value) == 2 and np.all(np.isfinite(value)) and value[0] <= value[1]
            ):
                raise ValueError(
                    f"randomization range {name} must be (low, high) with low <= high, got {value}"
                )


class ModelRandomizer(Hook):
    """Draws per-world model parameters; the values a world got are in ``self.values[name][i]``.

    Args:
        ranges (RandomizationRanges): what to randomize and how much;
        redraw (str, "reset"): "reset" draws at every reset of a world, "once" only at its first.
    """

    def __init__(self, ranges: RandomizationRanges, redraw: str = "reset") -> None:
        if redraw not in ("reset", "once"):
            raise ValueError(f"redraw must be 'reset' or 'once', got {redraw!r}")
        self.ranges, self.redraw = ranges, redraw

    def bind(self, worlds: LocoWorlds) -> None:
        worlds.own_models()
        model, robot = worlds.model, worlds.robot
        bodies = self.ranges.bodies or (robot.base_body,)
        self._bodies = np.array([model.body(name).id for name in bodies])
        self._base = model.body(robot.base_body).id
        self._nominal = {
            "mass": model.body_mass[self._bodies].copy(),
            "inertia": model.body_inertia[self._bodies].copy(),
            "com": model.body_ipos[self._base].copy(),
            "friction": model.geom_friction[:, 0].copy(),
            "gainprm": model.actuator_gainprm[:, 0].copy(),
            "biasprm": model.actuator_biasprm[:, 1:3].copy(),
        }
        n = worlds.n_worlds
        self.values = {
            "body_mass": np.ones(n),
            "base_com": np.zeros((n, 3)),
            "friction": np.ones(n),
            "kp": np.ones(n),
            "kd": np.ones(n),
        }
        if isinstance(worlds.control, PDControl):
            self._nominal_pd = (worlds.control.kp[0].copy(), worlds.control.kd[0].copy())
        self._drawn = np.zeros(n, dtype=bool)

    def on_reset(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        for i in ids:
            if self.redraw == "once" and self._drawn[i]:
                continue
            self._draw(worlds, int(i))
            self._drawn[i] = True
        worlds.refresh(ids)  # derived quantities (CoM, inertia) from the new parameters

    def _draw(self, worlds: LocoWorlds, i: int) -> None:
        rng, r, model = worlds.rngs[i], self.ranges, worlds.models[i]
        nominal = self._nominal
        if r.body_mass is not None:
            scale = self.values["body_mass"][i] = rng.uniform(*r.body_mass)
            model.body_mass[self._bodies] = nominal["mass"] * scale
            model.body_inertia[self._bodies] = nominal["inertia"] * scale
        if r.base_com is not None:
            offset = self.values["base_com"][i] = rng.uniform(*r.base_com, size=3)
            model.body_ipos[self._base] = nominal["com"] + offset
        if r.friction is not None:
            scale = self.values["friction"][i] = rng.uniform(*r.friction)
            model.geom_friction[:, 0] = nominal["friction"] * scale
        if r.kp is not None or r.kd is not None:
            kp = self.values["kp"][i] = rng.uniform(*r.kp) if r.kp is not None else 1.0
            kd = self.values["kd"][i] = rng.uniform(*r.kd) if r.kd is not None else 1.0
            self._set_gains(worlds, model, i, kp, kd)

    def _set_gains(self, worlds: LocoWorlds, model, i: int, kp: float, kd: float) -> None:
        control = worlds.control
        if isinstance(control, PDControl):
            control.kp[i] = self._nominal_pd[0] * kp
            control.kd[i] = self._nominal_pd[1] * kd
        elif isinstance(control, PositionControl):  # MuJoCo position actuator: gain kp, bias (−kp, −kv)
            model.actuator_gainprm[:, 0] = self._nominal["gainprm"] * kp
            model.actuator_biasprm[:, 1] = self._nominal["biasprm"][:, 0] * kp
            model.actuator_biasprm[:, 2] = self._nominal["biasprm"][:, 1] * kd
        else:
            raise ValueError(f"gain randomization needs PD or position control, not {control.name!r}")

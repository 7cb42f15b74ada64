"""Per-world model parameters (domain randomization) as a hook.

``ModelRandomizer`` gives every world its own ``MjModel`` copy (``LocoWorlds.own_models``) and
draws that world's parameters from its own random generator: at every reset of the world
(``redraw="reset"``) or once, at the world's first reset (``redraw="once"``), after which they
stay put across resets. Each parameter scales or offsets the *nominal* value of the base model,
so repeated draws do not compound.

Parameters (``uniform(low, high)`` each; APEX Table 5's values in ``APEX_RANDOMIZATION``):
  body_mass        scale of the masses (and inertias) of ``bodies`` (default: the base body)
  added_base_mass  kg added to the base body (its inertia scaled with its mass)
  base_com         offsets (m) added to the base body's CoM, one range per axis
  friction         sliding friction coefficient of every geom (absolute; MuJoCo takes the larger
                   of a pair, so this is the contact's friction)
  kp, kd           scale of the PD gains: ``PDControl``'s per-world arrays, or MuJoCo position
                   actuators' gain/bias parameters
  motor_offset     rad added to each joint's PD target (``PDControl``), drawn per joint
  motor_strength   factor on each joint's torque (``PDControl``), drawn per joint
  link_added_mass  kg added to every body's mass (inertia scaled along), drawn per body
  link_mass        scale of each non-base body's mass and inertia, drawn per body
  base_com_point_mass  read ``base_com`` as the authors' code does: the position (base frame) of a
                   point mass ``added_base_mass``, the base's CoM and inertia following by the
                   parallel-axis theorem — the CoM then moves by m_add / (m_base + m_add) of the
                   offset (≤ 4.5 cm on the Go2), not by all of it (Table 5's ±20 cm read literally)

``APEX_RANDOMIZATION`` is the paper's Table 5; ``APEX_CODE_RANDOMIZATION`` the authors' go2_config.py
(``docs/apex_mdp.md`` §6, §8 #8).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from mushroom_loco.environments.mdp.control import PDControl, PositionControl
from mushroom_loco.environments.mdp.hooks import Hook

if TYPE_CHECKING:
    from mushroom_loco.environments.core.worlds import LocoWorlds

Range = tuple[float, float]
_SCALAR_RANGES = (
    "body_mass",
    "added_base_mass",
    "friction",
    "kp",
    "kd",
    "motor_offset",
    "motor_strength",
    "link_added_mass",
    "link_mass",
)


@dataclass(frozen=True)
class RandomizationRanges:
    """Uniform ranges of the per-world parameters; None leaves a parameter nominal."""

    body_mass: Range | None = None  # scale
    bodies: tuple[str, ...] | None = None  # bodies whose mass is scaled; None: the base body
    added_base_mass: Range | None = None  # kg
    base_com: tuple[Range, Range, Range] | None = None  # m, offset per axis (x, y, z)
    friction: Range | None = None  # sliding friction coefficient
    kp: Range | None = None  # scale
    kd: Range | None = None  # scale
    motor_offset: Range | None = None  # rad, per joint
    motor_strength: Range | None = None  # factor, per joint
    link_added_mass: Range | None = None  # kg, per body (every body)
    link_mass: Range | None = None  # scale, per body (every body but the base)
    base_com_point_mass: bool = False  # base_com: where added_base_mass sits, not the CoM's offset

    def __post_init__(self) -> None:
        if self.base_com_point_mass and (self.base_com is None or self.added_base_mass is None):
            raise ValueError("base_com_point_mass places added_base_mass at base_com: give both ranges")
        if self.body_mass is not None and (self.link_mass is not None or self.link_added_mass is not None):
            raise ValueError("body_mass and link_mass / link_added_mass both scale masses: give one of them")
        ranges = [(name, getattr(self, name)) for name in _SCALAR_RANGES]
        if self.base_com is not None:
            if len(self.base_com) != 3:
                raise ValueError(f"base_com needs one (low, high) range per axis, got {self.base_com}")
            ranges += [(f"base_com[{axis}]", r) for axis, r in enumerate(self.base_com)]
        for name, value in ranges:
            if value is not None and not (
                len(value) == 2 and np.all(np.isfinite(value)) and value[0] <= value[1]
            ):
                raise ValueError(
                    f"randomization range {name} must be (low, high) with low <= high, got {value}"
                )


APEX_RANDOMIZATION = RandomizationRanges(
    added_base_mass=(-1.0, 2.0),
    friction=(0.3, 1.25),
    motor_offset=(-0.03, 0.03),
    motor_strength=(0.8, 1.2),
    base_com=((-0.2, 0.2), (-0.1, 0.1), (-0.1, 0.1)),
)
"""APEX Table 5, redrawn at every reset; its pushes are ``perturbations.VelocityPush``."""

APEX_CODE_RANDOMIZATION = RandomizationRanges(
    added_base_mass=(-1.0, 2.0),
    base_com=((-0.2, 0.2), (-0.1, 0.1), (-0.1, 0.1)),
    base_com_point_mass=True,
    link_added_mass=(-1.0 / 16, 2.0 / 16),
    link_mass=(0.9, 1.1),
    friction=(0.3, 1.25),
    kp=(0.9, 1.1),
    kd=(0.9, 1.1),
    motor_offset=(-0.035, 0.035),
)
"""The authors' go2_config.py ``domain_rand`` (marmotlab/APEX HEAD): the added base mass as a point
mass at the CoM range's position, every body's mass + U(−1/16, 2/16) kg and the links' × U(0.9, 1.1),
Kp and Kd factors 0.9-1.1, motor offsets ±0.035 rad, no motor strength. Differences kept: redrawn at
every reset (the code draws masses and friction once per env), and the links' inertias scale with
their masses (the code changes masses only); its pushes are ``perturbations.APEX_CODE_PUSH``."""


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
        ranges = self.ranges
        if (ranges.motor_offset or ranges.motor_strength) and not isinstance(worlds.control, PDControl):
            raise ValueError(
                f"motor offset/strength randomization needs PD control, not {worlds.control.name!r}"
            )
        if ranges.base_com_point_mass and worlds.backend != "mujoco":
            raise ValueError(
                "base_com_point_mass turns the base's principal axes (body_iquat) per world, which the "
                f"{worlds.backend} backend does not take; use the mujoco backend or base_com as an offset"
            )
        worlds.own_models()
        model, robot = worlds.model, worlds.robot
        self._bodies = np.array([model.body(name).id for name in ranges.bodies or (robot.base_body,)])
        self._base = model.body(robot.base_body).id
        self._base_nominal = (float(model.body_mass[self._base]), model.body_inertia[self._base].copy())
        self._base_iquat = model.body_iquat[self._base].copy()
        self._links = np.array([b for b in range(1, model.nbody) if b != self._base])  # 0 is the world
        self._all_nominal = (model.body_mass.copy(), model.body_inertia.copy())
        self._nominal = {
            "mass": model.body_mass[self._bodies].copy(),
            "inertia": model.body_inertia[self._bodies].copy(),
            "com": model.body_ipos[self._base].copy(),
            "friction": model.geom_friction[:, 0].copy(),
            "gainprm": model.actuator_gainprm[:, 0].copy(),
            "biasprm": model.actuator_biasprm[:, 1:3].copy(),
        }
        n, n_joints = worlds.n_worlds, robot.n_joints
        self.values = {
            "body_mass": np.ones(n),
            "added_base_mass": np.zeros(n),
            "base_com": np.zeros((n, 3)),
            "friction": np.ones(n),
            "kp": np.ones(n),
            "kd": np.ones(n),
            "motor_offset": np.zeros((n, n_joints)),
            "motor_strength": np.ones((n, n_joints)),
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
        rng, r, model, nominal = worlds.rngs[i], self.ranges, worlds.models[i], self._nominal
        n_joints = worlds.robot.n_joints
        if r.body_mass is not None:
            scale = self.values["body_mass"][i] = rng.uniform(*r.body_mass)
            model.body_mass[self._bodies] = nominal["mass"] * scale
            model.body_inertia[self._bodies] = nominal["inertia"] * scale
        if r.added_base_mass is not None:
            added = self.values["added_base_mass"][i] = rng.uniform(*r.added_base_mass)
            scaled = r.body_mass is not None and self._base in self._bodies
            mass = self._base_nominal[0] * (self.values["body_mass"][i] if scaled else 1.0) + added
            model.body_mass[self._base] = mass
            model.body_inertia[self._base] = self._base_nominal[1] * mass / self._base_nominal[0]
        if r.base_com is not None:
            offset = self.values["base_com"][i] = [rng.uniform(*axis) for axis in r.base_com]
            if r.base_com_point_mass:
                self._add_point_mass(model, self.values["added_base_mass"][i], np.asarray(offset))
            else:
                model.body_ipos[self._base] = nominal["com"] + offset
        if r.link_added_mass is not None or r.link_mass is not None:
            self._draw_links(model, rng)
        if r.friction is not None:
            model.geom_friction[:, 0] = self.values["friction"][i] = rng.uniform(*r.friction)
        if r.kp is not None or r.kd is not None:
            kp = self.values["kp"][i] = rng.uniform(*r.kp) if r.kp is not None else 1.0
            kd = self.values["kd"][i] = rng.uniform(*r.kd) if r.kd is not None else 1.0
            self._set_gains(worlds, model, i, kp, kd)
        if r.motor_offset is not None:
            offsets = self.values["motor_offset"][i] = rng.uniform(*r.motor_offset, size=n_joints)
            worlds.control.motor_offsets[i] = offsets
        if r.motor_strength is not None:
            strengths = self.values["motor_strength"][i] = rng.uniform(*r.motor_strength, size=n_joints)
            worlds.control.motor_strengths[i] = strengths

    def _add_point_mass(self, model, added: float, position: np.ndarray) -> None:
        """The base as its nominal body plus a point mass ``added`` at ``position`` (base frame): the
        combined CoM, and the inertia about it by the parallel-axis theorem, in principal axes."""
        mass, diagonal = self._base_nominal
        com = self._nominal["com"]
        rotation = np.zeros(9)
        mujoco.mju_quat2Mat(rotation, self._base_iquat)
        rotation = rotation.reshape(3, 3)
        total = mass + added
        new_com = (mass * com + added * position) / total

        def shifted(inertia: np.ndarray, m: float, offset: np.ndarray) -> np.ndarray:
            return inertia + m * (offset @ offset * np.eye(3) - np.outer(offset, offset))

        inertia = shifted(rotation @ np.diag(diagonal) @ rotation.T, mass, com - new_com)
        inertia = inertia + shifted(np.zeros((3, 3)), added, position - new_com)
        principal, axes = np.linalg.eigh(inertia)
        if np.linalg.det(axes) < 0:  # a rotation, not a reflection
            axes[:, 0] *= -1
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, axes.reshape(-1))
        model.body_mass[self._base] = total
        model.body_ipos[self._base] = new_com
        model.body_inertia[self._base] = np.maximum(principal, 1e-6)
        model.body_iquat[self._base] = quat

    def _draw_links(self, model, rng: np.random.Generator) -> None:
        """Every body's mass + U(link_added_mass) kg, each link's × U(link_mass); inertias follow."""
        r, (masses, inertias) = self.ranges, self._all_nominal
        base_drawn = r.added_base_mass is not None  # then this reset's base mass is already set
        for body in np.append(self._links, self._base):
            base = body == self._base
            mass = model.body_mass[body] if base and base_drawn else masses[body]
            inertia = model.body_inertia[body] if base and base_drawn else inertias[body]
            new = mass * (rng.uniform(*r.link_mass) if r.link_mass is not None and not base else 1.0)
            if r.link_added_mass is not None:
                new = max(new + rng.uniform(*r.link_added_mass), 1e-3)
            model.body_mass[body] = new
            model.body_inertia[body] = inertia * (new / mass if mass > 0 else 1.0)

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

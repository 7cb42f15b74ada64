"""Contact and solver settings applied to a robot's MjSpec before compiling.

``fast`` keeps the MJCF as written (pyramidal cone, condim 3, implicitfast): the cheap contact
the package's timings are measured with. ``thesis`` is what the thesis's A1 model (the
LocoMuJoCo 0.4 ``unitree_a1_torque.xml`` its code loads) simulates with: an elliptic friction
cone with impratio 100, MuJoCo's Euler integrator, and soft condim-6 foot contacts
(solimp 0.015 1 0.031, priority 1). Its robot self-collisions are not reproduced.
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco

from mushroom_loco.registry import Registry
from mushroom_loco.robots import RobotSpec

SpecEdit = Callable[[mujoco.MjSpec, RobotSpec], None]


def keep_mjcf_contacts(spec: mujoco.MjSpec, robot: RobotSpec) -> None:
    """The MJCF's own contact settings."""


def thesis_contacts(spec: mujoco.MjSpec, robot: RobotSpec) -> None:
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 100.0
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    for name in robot.foot_geoms:
        geom = spec.geom(name)
        geom.condim = 6
        geom.solimp[:3] = (0.015, 1.0, 0.031)
        geom.priority = 1


CONTACT_MODELS: Registry[SpecEdit] = Registry("contact model")
CONTACT_MODELS.register("fast", keep_mjcf_contacts)
CONTACT_MODELS.register("thesis", thesis_contacts)

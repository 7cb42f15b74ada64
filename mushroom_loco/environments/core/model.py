"""Compile a robot's MJCF into an ``MjModel`` with the actuators of one control mode."""

from __future__ import annotations

import mujoco

from mushroom_loco.environments.core.contact_models import CONTACT_MODELS
from mushroom_loco.environments.mdp.control import ControlMode
from mushroom_loco.robots import RobotSpec


def build_model(
    robot: RobotSpec,
    control: ControlMode,
    timestep: float | None = None,
    contact_model: str = "fast",
    terrain=None,
) -> mujoco.MjModel:
    """The robot's model with ``control``'s actuators, ``timestep`` if given, the contact
    settings of ``contact_model`` (see ``contact_models.py``) and ``terrain`` (a ``Terrain``'s
    height field in place of the floor plane) if given."""
    spec = mujoco.MjSpec.from_file(str(robot.mjcf_path))
    if terrain is not None:
        from mushroom_loco.environments.mdp.terrain import add_to_spec

        add_to_spec(terrain, spec)
    if timestep is not None:
        spec.option.timestep = timestep
    CONTACT_MODELS.get(contact_model)(spec, robot)
    control.configure(spec, robot)
    model = spec.compile()
    control.check_order(model, robot)
    return model

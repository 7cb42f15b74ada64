"""Compile a robot's MJCF into an ``MjModel`` with the actuators of one control mode."""

from __future__ import annotations

import mujoco
import numpy as np

from mushroom_loco.environments.core.contact_models import CONTACT_MODELS
from mushroom_loco.environments.mdp.control import ControlMode
from mushroom_loco.robots import RobotSpec


def build_model(
    robot: RobotSpec,
    control: ControlMode,
    timestep: float | None = None,
    contact_model: str = "fast",
    terrain=None,
    friction: float | None = None,
) -> mujoco.MjModel:
    """The robot's model with ``control``'s actuators, ``timestep`` if given, the contact
    settings of ``contact_model`` (see ``contact_models.py``), ``terrain`` (a ``Terrain``'s
    height field in place of the floor plane) and ``friction`` (the sliding friction of every geom:
    MuJoCo takes the larger of a pair, so this is every contact's) if given."""
    if friction is not None and not (
        isinstance(friction, (int, float))
        and not isinstance(friction, bool)
        and np.isfinite(friction)
        and friction > 0
    ):
        raise ValueError(f"friction must be a sliding friction coefficient > 0, got {friction!r}")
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
    if friction is not None:
        model.geom_friction[:, 0] = friction
    return model

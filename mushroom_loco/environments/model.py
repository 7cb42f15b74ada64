"""Compile a robot's MJCF into an ``MjModel`` with the actuators of one control mode."""

from __future__ import annotations

import mujoco

from mushroom_loco.environments.control import ControlMode
from mushroom_loco.robots import RobotSpec


def build_model(robot: RobotSpec, control: ControlMode, timestep: float | None = None) -> mujoco.MjModel:
    """The robot's model with ``control``'s actuators (and ``timestep`` if given)."""
    spec = mujoco.MjSpec.from_file(str(robot.mjcf_path))
    if timestep is not None:
        spec.option.timestep = timestep
    control.configure(spec, robot)
    model = spec.compile()
    control.check_order(model, robot)
    return model

"""Backend names → classes (PyBullet is imported only when asked for)."""

from __future__ import annotations

from collections.abc import Callable

from mushroom_loco.expert_generation.state import SimulatorBackend
from mushroom_loco.registry import Registry, UnknownNameError
from mushroom_loco.robots import RobotSpec


class UnknownBackendError(UnknownNameError):
    """An unknown backend name, or a robot the backend has no model of."""


def _mujoco(robot: RobotSpec, physics_dt: float) -> SimulatorBackend:
    from mushroom_loco.expert_generation.backends.mujoco_backend import MuJoCoBackend

    return MuJoCoBackend(robot, timestep=physics_dt)


def _pybullet(robot: RobotSpec, physics_dt: float) -> SimulatorBackend:
    if robot.name != "a1":
        raise UnknownBackendError(f"the PyBullet backend has pybullet_data's A1 only, not {robot.name!r}")
    from mushroom_loco.expert_generation.backends.pybullet_backend import PyBulletA1Backend

    return PyBulletA1Backend(timestep=physics_dt)


# name -> builder(robot, physics_dt)
BACKENDS: Registry[Callable[[RobotSpec, float], SimulatorBackend]] = Registry(
    "backend", error=UnknownBackendError
)
BACKENDS.register("mujoco", _mujoco)
BACKENDS.register("pybullet", _pybullet)


def make_backend(name: str, robot: RobotSpec, physics_dt: float = 0.001) -> SimulatorBackend:
    """The simulator ``name`` (``BACKENDS``) running ``robot`` at ``physics_dt`` seconds per step."""
    return BACKENDS.get(name)(robot, physics_dt)

"""Backend names → classes (PyBullet is imported only when asked for)."""

from __future__ import annotations

from mushroom_loco.expert_generation.state import SimulatorBackend
from mushroom_loco.registry import UnknownNameError
from mushroom_loco.robots import RobotSpec

BACKENDS = ("mujoco", "pybullet")


class UnknownBackendError(UnknownNameError):
    """An unknown backend name, or a robot the backend has no model of."""


def make_backend(name: str, robot: RobotSpec, physics_dt: float = 0.001) -> SimulatorBackend:
    if name == "mujoco":
        from mushroom_loco.expert_generation.backends.mujoco_backend import MuJoCoBackend

        return MuJoCoBackend(robot, timestep=physics_dt)
    if name == "pybullet":
        if robot.name != "a1":
            raise UnknownBackendError(f"the PyBullet backend has pybullet_data's A1 only, not {robot.name!r}")
        from mushroom_loco.expert_generation.backends.pybullet_backend import PyBulletA1Backend

        return PyBulletA1Backend(timestep=physics_dt)
    raise UnknownBackendError(f"unknown backend {name!r}; expected one of: {', '.join(BACKENDS)}")

"""Robot registry: ``get_robot(name)`` returns the frozen spec every other module reads."""

from mushroom_loco.registry import Registry
from mushroom_loco.robots.a1 import A1
from mushroom_loco.robots.g1 import G1
from mushroom_loco.robots.go2 import GO2
from mushroom_loco.robots.spec import RobotSpec, UnknownRobotError

ROBOTS: Registry[RobotSpec] = Registry("robot", error=UnknownRobotError)
for _spec in (A1, GO2, G1):
    ROBOTS.register(_spec.name, _spec)


def available_robots() -> tuple[str, ...]:
    return ROBOTS.names()


def get_robot(name: str) -> RobotSpec:
    """Spec of the robot called ``name`` (case-insensitive: "a1", "A1")."""
    return ROBOTS.get(str(name).lower())


__all__ = ["ROBOTS", "RobotSpec", "UnknownRobotError", "available_robots", "get_robot"]

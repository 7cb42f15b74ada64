"""Names of environments: ``"<EnvClass>.<task>.<control>"``, e.g. ``"UnitreeA1.straight.torque"``."""

from __future__ import annotations

from mushroom_loco.registry import Registry, UnknownNameError


class UnknownEnvironmentError(UnknownNameError):
    """An unknown environment class, task or control mode; the message lists the valid ones."""


ENVIRONMENTS: Registry = Registry("environment", error=UnknownEnvironmentError)


def parse_env_name(name: str) -> tuple[str, list[str]]:
    if not isinstance(name, str) or not name:
        raise UnknownEnvironmentError(
            f"an environment name is a string like 'UnitreeA1.straight.torque', got {name!r}"
        )
    env_cls, *options = name.split(".")
    return env_cls, options


def register_environment(cls: type) -> type:
    """Class decorator: registers with our registry and with mushroom-rl's ``Environment.make``."""
    ENVIRONMENTS.register(cls.__name__, cls)
    cls.register()
    return cls

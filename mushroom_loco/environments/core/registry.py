"""Names of environments: ``"<EnvClass>.<task>.<control>"``, e.g. ``"UnitreeA1.straight.torque"``,
and the ``WorldPieces`` a name and options stand for (what both faces build their worlds from)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from mushroom_loco.registry import Registry, UnknownNameError

if TYPE_CHECKING:
    from mushroom_loco.environments.core.worlds import WorldPieces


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


def pieces_of(env_name: str, **options) -> WorldPieces:
    """The pieces of the registered env ``env_name`` with ``options`` (the task's own, then any
    ``WorldPieces`` field: horizon, hooks, observation_groups, ...)."""
    env_cls, parts = parse_env_name(env_name)
    task = ENVIRONMENTS.get(env_cls)
    return task.pieces(**task.name_options(*parts), **options)


def register_environment(cls: type) -> type:
    """Class decorator: registers with our registry and with mushroom-rl's ``Environment.make``."""
    ENVIRONMENTS.register(cls.__name__, cls)
    cls.register()
    return cls


def one_part_name(env_class: str, tasks: Registry, task: str, extra: tuple[str, ...]) -> dict:
    """``{"task": task}`` for a name ``<env_class>.<task>``; extra parts are an
    ``UnknownEnvironmentError`` listing the tasks."""
    if extra:
        raise UnknownEnvironmentError(
            f"expected a name '{env_class}.<task>' (tasks: {', '.join(tasks.names())}), "
            f"got extra parts {extra}"
        )
    return {"task": task}

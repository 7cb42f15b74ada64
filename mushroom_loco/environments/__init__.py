"""Environments: the robots' tasks as ``WorldPieces``, run by ``LocoWorlds`` behind two faces —
``LocoEnv`` (mushroom-rl's single env) and ``BatchedLocoEnv`` (N worlds).

Folders, lowest first: ``mdp/`` (terms and the hook protocol), ``motion/`` (reference clips and
tracking), ``core/`` (the worlds, the faces, model building, registry), ``tasks/`` (A1, Go2, G1).
"""

from mushroom_loco.environments.core import ActionError, BatchedLocoEnv, LocoEnv, LocoWorlds, WorldPieces
from mushroom_loco.environments.core.registry import ENVIRONMENTS, UnknownEnvironmentError, pieces_of
from mushroom_loco.environments.mdp.control import (
    CONTROL_MODES,
    ControlMode,
    PositionControl,
    TorqueControl,
    make_control,
)
from mushroom_loco.environments.mdp.goals import EIGHT_DIRECTIONS, DirectionSpeedGoal, ellipse_speed
from mushroom_loco.environments.mdp.initial_state import DatasetStates, DefaultPose, InitialState
from mushroom_loco.environments.mdp.observation import DEFAULT_PARTS, Observation
from mushroom_loco.environments.mdp.rewards import Reward
from mushroom_loco.environments.mdp.termination import FallCheck, FallLimits
from mushroom_loco.environments.tasks.unitree_a1 import A1_TASKS, THESIS_FALL_LIMITS, UnitreeA1
from mushroom_loco.environments.tasks.unitree_g1 import G1_TASKS, UnitreeG1
from mushroom_loco.environments.tasks.unitree_go2 import GO2_TASKS, UnitreeGo2


def environment_names() -> list[str]:
    """Every valid ``LocoEnv.make`` name. A class may list its own names with a classmethod
    ``registered_names()``; otherwise the A1 (and subclasses) give ``<class>.<task>.<control>``
    over ``A1_TASKS`` × ``CONTROL_MODES``, and any other class its bare name (``generate``'s defaults)."""
    names = []
    for class_name in ENVIRONMENTS.names():
        env_cls = ENVIRONMENTS.get(class_name)
        if callable(getattr(env_cls, "registered_names", None)):
            names += list(env_cls.registered_names())
        elif issubclass(env_cls, UnitreeA1):
            names += [
                f"{class_name}.{task}.{control}" for task in A1_TASKS for control in sorted(CONTROL_MODES)
            ]
        else:
            names.append(class_name)
    return names


__all__ = [
    "A1_TASKS",
    "G1_TASKS",
    "ActionError",
    "BatchedLocoEnv",
    "BatchedLocoEnv",
    "ControlMode",
    "DEFAULT_PARTS",
    "DatasetStates",
    "DefaultPose",
    "DirectionSpeedGoal",
    "EIGHT_DIRECTIONS",
    "ENVIRONMENTS",
    "FallCheck",
    "GO2_TASKS",
    "FallLimits",
    "InitialState",
    "LocoEnv",
    "LocoWorlds",
    "LocoWorlds",
    "Observation",
    "PositionControl",
    "Reward",
    "THESIS_FALL_LIMITS",
    "TorqueControl",
    "UnitreeA1",
    "UnitreeG1",
    "UnitreeGo2",
    "UnknownEnvironmentError",
    "WorldPieces",
    "WorldPieces",
    "ellipse_speed",
    "environment_names",
    "make_control",
    "pieces_of",
    "pieces_of",
]

"""Environments: ``LocoEnv`` and the robots' tasks, built from named pieces."""

from mushroom_loco.environments.base import ActionError, LocoEnv
from mushroom_loco.environments.control import ControlMode, PositionControl, TorqueControl, make_control
from mushroom_loco.environments.goals import EIGHT_DIRECTIONS, DirectionSpeedGoal, ellipse_speed
from mushroom_loco.environments.initial_state import DatasetStates, DefaultPose, InitialState
from mushroom_loco.environments.observation import DEFAULT_PARTS, Observation
from mushroom_loco.environments.registry import ENVIRONMENTS, UnknownEnvironmentError
from mushroom_loco.environments.rewards import Reward
from mushroom_loco.environments.termination import FallCheck, FallLimits
from mushroom_loco.environments.unitree_a1 import A1_TASKS, THESIS_FALL_LIMITS, UnitreeA1
from mushroom_loco.environments.unitree_go2 import GO2_TASKS, UnitreeGo2

__all__ = [
    "A1_TASKS",
    "ActionError",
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
    "Observation",
    "PositionControl",
    "Reward",
    "THESIS_FALL_LIMITS",
    "TorqueControl",
    "UnitreeA1",
    "UnitreeGo2",
    "UnknownEnvironmentError",
    "ellipse_speed",
    "make_control",
]

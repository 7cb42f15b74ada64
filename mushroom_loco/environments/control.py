"""Control modes: how a normalized action in [-1, 1] becomes actuator commands.

Each mode writes its actuators into the MjSpec from the robot spec before compiling, so the
same MJCF serves every mode. Actions are clipped to [-1, 1] as in the thesis (seed 002, 4.1):
a Gaussian policy's samples leave the box, the robot's motors cannot.
"""

from __future__ import annotations

import mujoco
import numpy as np

from mushroom_loco.robots import RobotSpec


class ControlMode:
    """Base class: ``configure`` sets the actuators up, ``ctrl`` maps actions to ``data.ctrl``."""

    name = "base"

    def configure(self, spec: mujoco.MjSpec, robot: RobotSpec) -> None:
        by_joint = {act.target: act for act in spec.actuators}
        missing = [j for j in robot.joint_names if j not in by_joint]
        if missing or len(by_joint) != robot.n_joints:
            raise ValueError(
                f"MJCF of {robot.name!r} must have one actuator per joint in {robot.joint_names}; "
                f"missing {missing}"
            )
        for i, joint in enumerate(robot.joint_names):
            self._set_actuator(by_joint[joint], robot, i)

    def check_order(self, model: mujoco.MjModel, robot: RobotSpec) -> None:
        """Actuator i must drive joint i of the spec, since actions are in spec order."""
        for i, joint in enumerate(robot.joint_names):
            if model.actuator_trnid[i, 0] != model.joint(joint).id:
                raise ValueError(f"actuator {i} of {robot.name!r} does not drive {joint!r}")

    def _set_actuator(self, actuator: mujoco.MjsActuator, robot: RobotSpec, i: int) -> None:
        raise NotImplementedError

    def ctrl(self, action: np.ndarray) -> np.ndarray:
        raise NotImplementedError


class TorqueControl(ControlMode):
    """Motor torques: action a ∈ [-1, 1] → a · torque_limit (thesis: ±34 N·m on the A1)."""

    name = "torque"

    def __init__(self, robot: RobotSpec) -> None:
        self._scale = np.asarray(robot.torque_limits, dtype=float)

    def _set_actuator(self, actuator: mujoco.MjsActuator, robot: RobotSpec, i: int) -> None:
        actuator.set_to_motor()
        limit = robot.torque_limits[i]
        actuator.ctrlrange = [-limit, limit]
        actuator.ctrllimited = True

    def ctrl(self, action: np.ndarray) -> np.ndarray:
        return np.clip(action, -1.0, 1.0) * self._scale


class PositionControl(ControlMode):
    """PD position targets: action a ∈ [-1, 1] → joint range, kp/kd and force limit from the spec."""

    name = "position"

    def __init__(self, robot: RobotSpec) -> None:
        self._low = robot.joint_low
        self._half_range = 0.5 * (robot.joint_high - robot.joint_low)

    def _set_actuator(self, actuator: mujoco.MjsActuator, robot: RobotSpec, i: int) -> None:
        actuator.set_to_position(kp=robot.kp[i], kv=robot.kd[i])
        actuator.ctrlrange = list(robot.joint_ranges[i])
        actuator.ctrllimited = True
        limit = robot.position_force_limits[i]
        actuator.forcerange = [-limit, limit]
        actuator.forcelimited = True

    def ctrl(self, action: np.ndarray) -> np.ndarray:
        return self._low + (np.clip(action, -1.0, 1.0) + 1.0) * self._half_range

    def action_for_pose(self, joint_pos: np.ndarray) -> np.ndarray:
        """The action whose target is ``joint_pos`` (the inverse of ``ctrl``)."""
        return (np.asarray(joint_pos) - self._low) / self._half_range - 1.0


CONTROL_MODES: dict[str, type[ControlMode]] = {"torque": TorqueControl, "position": PositionControl}


def make_control(name: str, robot: RobotSpec) -> ControlMode:
    if name not in CONTROL_MODES:
        raise ValueError(f"unknown control mode {name!r}; expected one of {sorted(CONTROL_MODES)}")
    return CONTROL_MODES[name](robot)

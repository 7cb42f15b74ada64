"""Control modes: how a normalized action in [-1, 1] becomes actuator commands.

Each mode writes its actuators into the MjSpec from the robot spec before compiling, so the
same MJCF serves every mode. Actions are clipped to [-1, 1] as in the thesis (seed 002, 4.1):
a Gaussian policy's samples leave the box, the robot's motors cannot.

Two paths: ``ctrl(action)`` sets ``data.ctrl`` once per control step and MuJoCo's actuators do
the rest (torque motors, PD position actuators: the fast path); a mode with ``per_substep``
computes torques in Python before every physics substep from the state of that substep
(``substep_torques``), for control laws MuJoCo's actuators cannot express.
"""

from __future__ import annotations

import mujoco
import numpy as np

from mushroom_loco.registry import Registry
from mushroom_loco.robots import RobotSpec


class ControlMode:
    """Base class: ``configure`` sets the actuators up, ``ctrl`` maps actions to ``data.ctrl``."""

    name = "base"
    per_substep = False  # True: the core calls begin_step once and substep_torques every substep

    def bind(self, n_worlds: int) -> None:
        """Allocate per-world state (e.g. gains a randomizer can change)."""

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
        return action.clip(-1.0, 1.0) * self._scale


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
        return self._low + (action.clip(-1.0, 1.0) + 1.0) * self._half_range

    def action_for_pose(self, joint_pos: np.ndarray) -> np.ndarray:
        """The action whose target is ``joint_pos`` (the inverse of ``ctrl``)."""
        return (np.asarray(joint_pos) - self._low) / self._half_range - 1.0


class PDControl(ControlMode):
    """PD position control computed at every physics substep, with an additive action prior:

        τ = clip(m·(kp·(q0 + s·a − q + δ) − kd·q̇ + w·kp·(q_ref − q)), ±τ_max)

    (APEX, seed 000, eq. 2: the prior torque w·Kp(q_ref − q) pulls towards a reference pose
    with a weight w the training schedule decays; w = 0 is the deployment controller; the core
    sets w from ``TrainingProgress.action_prior_weight`` before each step). ``kp``, ``kd``, the
    motor offsets δ and strengths m are per-world (N, n_joints) arrays that randomization sets
    (as the APEX authors' code: offsets inside the P term, strength on the total).

    Args:
        robot (RobotSpec): gains, torque limits, default pose q0;
        action_scale (float, 0.25): s, rad per unit action;
        default_pose (tuple, None): q0 if not the spec's standing pose.
    """

    name = "pd"
    per_substep = True

    def __init__(self, robot: RobotSpec, action_scale: float = 0.25, default_pose=None) -> None:
        self._robot = robot
        self.action_scale = action_scale
        pose = robot.default_pose if default_pose is None else default_pose
        self.default_pose = np.asarray(pose, dtype=float)
        self.torque_limits = np.asarray(robot.torque_limits, dtype=float)
        self.prior_weight = 0.0
        self.bind(1)

    def bind(self, n_worlds: int) -> None:
        self.kp = np.tile(np.asarray(self._robot.kp, dtype=float), (n_worlds, 1))
        self.kd = np.tile(np.asarray(self._robot.kd, dtype=float), (n_worlds, 1))
        self.targets = np.tile(self.default_pose, (n_worlds, 1))
        self.prior_targets = np.tile(self.default_pose, (n_worlds, 1))
        self.motor_offsets = np.zeros_like(self.kp)
        self.motor_strengths = np.ones_like(self.kp)
        self._a, self._b, self._c = np.zeros_like(self.kp), np.zeros_like(self.kp), np.zeros_like(self.kp)

    def _set_actuator(self, actuator: mujoco.MjsActuator, robot: RobotSpec, i: int) -> None:
        TorqueControl._set_actuator(self, actuator, robot, i)

    def ctrl(self, action: np.ndarray) -> np.ndarray:
        raise TypeError("PDControl computes torques per substep; the core calls substep_torques")

    def begin_step(self, action: np.ndarray, ids: np.ndarray) -> None:
        """Targets q0 + s·clip(a) of worlds ``ids`` for the coming control step, and the law folded
        into τ = A − B·q − C·q̇ (A = m·kp·(target + δ + w·q_ref), B = m·kp·(1 + w), C = m·kd) so that
        each substep costs three products."""
        self.targets[ids] = self.default_pose + self.action_scale * np.clip(action, -1.0, 1.0)
        kp, strength, w = self.kp[ids], self.motor_strengths[ids], self.prior_weight
        self._a[ids] = (
            strength * kp * (self.targets[ids] + self.motor_offsets[ids] + w * self.prior_targets[ids])
        )
        self._b[ids] = strength * kp * (1.0 + w)
        self._c[ids] = strength * self.kd[ids]

    def substep_torques(
        self, ids: np.ndarray, joint_pos: np.ndarray, joint_vel: np.ndarray, time: np.ndarray
    ) -> np.ndarray:
        """Torques (len(ids), n_joints) from the joint state of this substep (and its sim time)."""
        tau = self._a[ids] - self._b[ids] * joint_pos - self._c[ids] * joint_vel
        return np.clip(tau, -self.torque_limits, self.torque_limits)


CONTROL_MODES: Registry[type[ControlMode]] = Registry("control mode")
CONTROL_MODES.register("torque", TorqueControl)
CONTROL_MODES.register("position", PositionControl)
CONTROL_MODES.register("pd", PDControl)


def make_control(name: str, robot: RobotSpec) -> ControlMode:
    return CONTROL_MODES.get(name)(robot)

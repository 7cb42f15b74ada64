"""Control modes: how a normalized action in [-1, 1] becomes actuator commands.

Each mode writes its actuators into the MjSpec from the robot spec before compiling, so the
same MJCF serves every mode. Actions are clipped to [-1, 1] as in the thesis (4.1):
a Gaussian policy's samples leave the box, the robot's motors cannot.

Two paths: ``ctrl(action)`` sets ``data.ctrl`` once per control step and MuJoCo's actuators do
the rest (torque motors, PD position actuators: the fast path); a mode with ``per_substep``
computes torques in Python before every physics substep from the state of that substep
(``substep_torques``), for control laws MuJoCo's actuators cannot express.
"""

from __future__ import annotations

from collections.abc import Callable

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

    def update_models(self, models: list[mujoco.MjModel], ids) -> None:
        """Write per-world actuator parameters into the worlds' models before physics (default: none)."""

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

        τ = clip(m·(kp·(q0 + s·a − q + δ) − kd·q̇ + w·(kp·(q_ref − q) − d·kd·q̇)), ±τ_max)

    (APEX, eq. 2: the prior torque w·Kp(q_ref − q) pulls towards a reference pose
    with a weight w the training schedule decays; ``prior_damping`` d = 1 damps the prior with its
    own −kd·q̇ term, as the authors' A1 and G1 code does, d = 0 leaves it undamped, as their Go2
    code, ``Go2._compute_torques``, does (docs/apex_mdp.md); w = 0 is the deployment controller; the core
    sets w from ``TrainingProgress.action_prior_weight`` before each step). ``kp``, ``kd``, the
    motor offsets δ and strengths m are per-world (N, n_joints) arrays that randomization sets
    (as the APEX authors' code: offsets inside the P term, strength on the total).

    The law is affine in (q, q̇) within a control step, τ = A − B·q − C·q̇. ``law="python"``
    (default) computes it in Python before every substep from that substep's state, explicitly, as
    the APEX authors' simulator does. ``law="actuator"`` lets MuJoCo apply it: A goes into ``ctrl``
    of general affine actuators (gain 1, bias (0, −B, −C), force range ±τ_max), B and C into each
    world's model when they change — the same trajectories to 1e-15 with the Euler integrator, but
    under ``implicitfast`` MuJoCo integrates the −C·q̇ term implicitly (more stable, not the same
    numbers: ~1e-2 rad after one Go2 step); several times faster.

    Args:
        robot (RobotSpec): gains, torque limits, default pose q0;
        action_scale (float, 0.25): s, rad per unit action;
        default_pose (tuple, None): q0 if not the spec's standing pose;
        law (str, "python"): "python" or "actuator", see above;
        action_clip (float, 1.0): actions are clipped to ±action_clip before scaling (1: the
            thesis's box; legged_gym, on which APEX runs, clips at 100, i.e. not at all in practice:
            its reference gaits need targets up to ~1.2 rad, ~5 units of 0.25 rad, from q0);
        prior_damping (bool, True): the prior's own −kd·q̇ term (d above).
    """

    name = "pd"

    def __init__(
        self,
        robot: RobotSpec,
        action_scale: float = 0.25,
        default_pose=None,
        law: str = "python",
        action_clip: float = 1.0,
        prior_damping: bool = True,
    ) -> None:
        if law not in ("actuator", "python"):
            raise ValueError(f"PDControl law must be 'actuator' or 'python', got {law!r}")
        if not action_clip > 0:
            raise ValueError(f"PDControl action_clip must be > 0, got {action_clip}")
        self.law = law
        self.action_clip = float(action_clip)
        self.prior_damping = bool(prior_damping)
        self.per_substep = law == "python"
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
        self._written = np.full((n_worlds, 2, self.kp.shape[1]), np.nan)  # (B, C) in each world's model

    def _set_actuator(self, actuator: mujoco.MjsActuator, robot: RobotSpec, i: int) -> None:
        if self.law == "python":
            TorqueControl._set_actuator(self, actuator, robot, i)
            return
        actuator.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        actuator.gainprm[0] = 1.0
        actuator.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        actuator.biasprm[:3] = [0.0, -robot.kp[i], -robot.kd[i]]
        actuator.ctrllimited = False
        limit = robot.torque_limits[i]
        actuator.forcerange = [-limit, limit]
        actuator.forcelimited = True

    def ctrl(self, action: np.ndarray) -> np.ndarray:
        """A of every world (the actuator path's ``data.ctrl``)."""
        self.begin_step(action, slice(None))
        return self._a

    def update_models(self, models: list[mujoco.MjModel], ids) -> None:
        """B and C into the models of worlds ``ids`` where they changed (the prior weight, randomized
        gains or strengths). Worlds differ in B, C only through a ``ModelRandomizer``, which gives
        each world its own model; with one shared model all rows are equal and one write does."""
        rows = np.arange(len(models))[ids] if models[0] is not models[-1] else [0]
        for i in rows:
            if np.array_equal(self._written[i, 0], self._b[i]) and np.array_equal(
                self._written[i, 1], self._c[i]
            ):
                continue
            models[i].actuator_biasprm[:, 1] = -self._b[i]
            models[i].actuator_biasprm[:, 2] = -self._c[i]
            self._written[i] = self._b[i], self._c[i]

    def begin_step(self, action: np.ndarray, ids: np.ndarray) -> None:
        """Targets q0 + s·clip(a) of worlds ``ids`` for the coming control step, and the law folded
        into τ = A − B·q − C·q̇ (A = m·kp·(target + δ + w·q_ref), B = m·kp·(1 + w), C = m·kd·(1 + d·w))
        so that each substep costs three products."""
        clip = self.action_clip
        self.targets[ids] = self.default_pose + self.action_scale * np.clip(action, -clip, clip)
        kp, strength, w = self.kp[ids], self.motor_strengths[ids], self.prior_weight
        self._a[ids] = (
            strength * kp * (self.targets[ids] + self.motor_offsets[ids] + w * self.prior_targets[ids])
        )
        self._b[ids] = strength * kp * (1.0 + w)
        damped = w if getattr(self, "prior_damping", True) else 0.0  # snapshots of before the option
        self._c[ids] = strength * self.kd[ids] * (1.0 + damped)

    def substep_torques(
        self, ids: np.ndarray, joint_pos: np.ndarray, joint_vel: np.ndarray, time: np.ndarray
    ) -> np.ndarray:
        """Torques (len(ids), n_joints) from the joint state of this substep (and its sim time)."""
        tau = self._a[ids] - self._b[ids] * joint_pos - self._c[ids] * joint_vel
        return np.clip(tau, -self.torque_limits, self.torque_limits)

    def linear_law(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(A, B, C, torque limits) of the law τ = clip(A − B·q − C·q̇) of every world for the coming
        control step, for engines that run the substeps themselves (the warp backend)."""
        return self._a, self._b, self._c, np.broadcast_to(self.torque_limits, self._a.shape[1:])


CONTROL_MODES: Registry[Callable[[RobotSpec], ControlMode]] = Registry("control mode")
CONTROL_MODES.register("torque", TorqueControl)
CONTROL_MODES.register("position", PositionControl)
CONTROL_MODES.register("pd", PDControl)
CONTROL_MODES.register("pd_actuator", lambda robot: PDControl(robot, law="actuator"))


def make_control(name: str, robot: RobotSpec) -> ControlMode:
    return CONTROL_MODES.get(name)(robot)

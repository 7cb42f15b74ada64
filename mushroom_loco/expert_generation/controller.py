"""The expert's locomotion controller, independent of the simulator: a gait scheduler, Raibert
swing legs tracked with analytic IK and joint PD, and stance legs whose ground forces come from
a convex MPC (or the single-step force QP of the thesis's expert), mapped to torques by τ = −Jᵀ f.

It reads a ``RobotState`` and a body-frame command (vx, vy, ω_z) and returns joint torques.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mushroom_loco.expert_generation.body_model import rigid_body_model
from mushroom_loco.expert_generation.convex_mpc import REFERENCE_STATE_WEIGHTS
from mushroom_loco.expert_generation.gaits import Gait, GaitScheduler
from mushroom_loco.expert_generation.leg_kinematics import inverse_kinematics
from mushroom_loco.expert_generation.robot_settings import get_expert_settings
from mushroom_loco.expert_generation.stance_forces import STANCE_SOLVERS, make_stance_solver
from mushroom_loco.expert_generation.state import RobotState
from mushroom_loco.expert_generation.swing import SwingConfig, raibert_foothold, swing_point
from mushroom_loco.robots import RobotSpec
from mushroom_loco.rotations import quat_to_matrix, quat_to_rpy, rotation_matrix_z


@dataclass(frozen=True)
class ControllerConfig:
    """swing: foothold and swing-trajectory settings; stance_solver: "mpc" (horizon convex MPC)
    or "qp" (single-step force QP, the thesis's expert); mpc_dt, horizon: MPC step and length
    (0.025 s × 10); body_height: base height the stance legs hold (None: the spec's standing
    height); swing_kp, swing_kd: joint PD of swing legs (N·m/rad, N·m·s/rad); friction: μ of the
    friction pyramid; mpc_state_weights: the MPC's state weights (``ConvexMPCConfig``).
    ``ControllerConfig.for_robot`` reads them from the spec and ``robot_settings``."""

    swing: SwingConfig
    stance_solver: str = "mpc"
    mpc_dt: float = 0.025
    horizon: int = 10
    body_height: float | None = None
    swing_kp: float = 100.0
    swing_kd: float = 2.0
    friction: float = 0.45
    mpc_state_weights: tuple[float, ...] = REFERENCE_STATE_WEIGHTS

    def __post_init__(self) -> None:
        STANCE_SOLVERS.get(self.stance_solver)  # an unknown name fails here, listing the valid ones

    @classmethod
    def for_robot(cls, robot: RobotSpec, stance_solver: str = "mpc") -> ControllerConfig:
        """The settings of ``robot``: foot radius from its spec, tuning from ``EXPERT_SETTINGS``."""
        if robot.legs is None:
            raise ValueError(f"robot {robot.name!r} has no quadruped leg geometry; the MPC expert needs one")
        settings = get_expert_settings(robot.name)
        return cls(
            swing=SwingConfig(robot.legs.foot_radius, settings.step_height, settings.raibert_gain),
            stance_solver=stance_solver,
            body_height=settings.body_height,
            swing_kp=settings.swing_kp,
            swing_kd=settings.swing_kd,
            friction=settings.friction,
            mpc_state_weights=settings.mpc_state_weights,
        )


class LocomotionController:
    """Gait + swing + stance control for a quadruped described by ``robot`` (needs ``robot.legs``)."""

    def __init__(self, robot: RobotSpec, gait: Gait, config: ControllerConfig | None = None) -> None:
        if robot.legs is None or len(robot.feet) != 4:
            raise ValueError(f"robot {robot.name!r} has no quadruped leg geometry; the MPC expert needs one")
        self.robot = robot
        self.config = ControllerConfig.for_robot(robot) if config is None else config
        self.scheduler = GaitScheduler(gait)
        mass, inertia, self._com_offset = rigid_body_model(robot)
        self.stance = make_stance_solver(self.config.stance_solver, mass, inertia, self.config)
        self.body_height = self.config.body_height or robot.default_base_height
        # footholds go under the thigh joint (abduction offset included), where the stand pose has
        # its feet, pulled towards the body's midline by the gait's foothold width
        self._foothold_origins = np.asarray(robot.legs.hip_offsets) + np.array(
            [[0.0, y, 0.0] for y in robot.legs.abduction_offsets]
        )
        self._foothold_origins[:, 1] *= gait.foothold_width
        self._forces = np.zeros((4, 3))
        self._next_solve = 0.0
        self._liftoff = np.zeros((4, 3))
        self._was_stance = self.scheduler.in_stance.copy()
        self.solve_times: list[float] = []

    def reset(self, state: RobotState) -> None:
        self.scheduler.reset()
        self._next_solve = state.time
        self._liftoff = state.foot_positions.copy()
        self._was_stance = self.scheduler.in_stance.copy()
        self.solve_times.clear()

    def torques(self, state: RobotState, command: np.ndarray, dt: float) -> np.ndarray:
        """Joint torques (spec order) for the body-frame command (vx, vy, ω_z)."""
        rpy = quat_to_rpy(state.base_quat)
        yaw = rpy[2]
        rot_yaw = rotation_matrix_z(yaw)
        v_cmd_world = rot_yaw[:2, :2] @ command[:2]
        in_stance = self.scheduler.update(dt, state.contacts)
        lifted = self._was_stance & ~in_stance
        self._liftoff[lifted] = state.foot_positions[lifted]
        self._was_stance = in_stance.copy()

        rot = quat_to_matrix(state.base_quat)
        com = state.base_position + rot @ self._com_offset
        feet_rel = state.foot_positions - com
        if state.time + 1e-9 >= self._next_solve or self.stance.solves_every_step:
            reference = self._reference(com, rpy, v_cmd_world, command[2])
            schedule = self.scheduler.contact_schedule(self.config.horizon, self.config.mpc_dt)
            self._forces = self.stance.forces(rpy, com, state, feet_rel, reference, schedule, in_stance)
            self.solve_times.append(self.stance.last_solve_time)
            self._next_solve = state.time + self.config.mpc_dt

        torques = np.zeros(self.robot.n_joints)
        gait = self.scheduler.gait
        # a leg due in stance that has not touched down yet keeps reaching down (progress 1)
        progress = np.where(self.scheduler.desired_stance(), 1.0, self.scheduler.swing_progress())
        for leg in range(4):
            joints = slice(3 * leg, 3 * leg + 3)
            if in_stance[leg]:
                torques[joints] = -state.foot_jacobians[leg][:, joints].T @ self._forces[leg]
                continue
            hip_world = state.base_position + rot @ self._foothold_origins[leg]
            remaining = (1.0 - progress[leg]) * gait.swing_duration
            target = raibert_foothold(
                hip_world,
                state.base_lin_vel[:2],
                v_cmd_world,
                remaining,
                gait.stance_duration,
                self.config.swing,
            )
            point = swing_point(self._liftoff[leg], target, progress[leg], self.config.swing)
            if progress[leg] >= 1.0:  # late touch-down: keep reaching for the ground
                point[2] -= 0.02
            q_des = inverse_kinematics(self.robot.legs, leg, rot.T @ (point - state.base_position))
            torques[joints] = (
                self.config.swing_kp * (q_des - state.joint_pos[joints])
                - self.config.swing_kd * state.joint_vel[joints]
            )
        return torques

    def _reference(
        self, com: np.ndarray, rpy: np.ndarray, v_world: np.ndarray, yaw_rate: float
    ) -> np.ndarray:
        """(horizon, 12) desired [rpy, CoM position, ω (world), v (world)] along the command."""
        h, dt = self.config.horizon, self.config.mpc_dt
        t = np.arange(1, h + 1) * dt
        ref = np.zeros((h, 12))
        ref[:, 2] = rpy[2] + yaw_rate * t
        ref[:, 3:5] = com[:2] + np.outer(t, v_world)
        ref[:, 5] = self.body_height + self._com_offset[2]
        ref[:, 8] = yaw_rate
        ref[:, 9:11] = v_world
        return ref

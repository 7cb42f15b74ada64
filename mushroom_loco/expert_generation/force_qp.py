"""The single-step stance force QP (the thesis expert's, motion_imitation style): PD gains give a
desired body acceleration, one QP distributes the matching wrench on the stance feet."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import scipy.sparse as sp
from scipy.spatial.transform import Rotation

from mushroom_loco.expert_generation.stance_qp import (
    N_FORCE,
    N_LEGS,
    BodyState,
    RobotParams,
    SolveStats,
    _check_array,
    _check_contacts,
    _check_state,
    _constraint_bounds,
    _default_osqp_settings,
    _finish,
    _FixedPatternQP,
    _friction_block,
    skew,
)
from mushroom_loco.rotations import rpy_to_matrix


@dataclass
class SingleStepQPConfig:
    """Single-step QP settings.

    Desired accelerations (per axis, world frame):
      a_des     = kp_linear  * (p_des - p)   + kd_linear  * (v_des - v)
      alpha_des = kp_angular * e_R           + kd_angular * (omega_des - omega)
    with e_R the rotation vector of R_des R^T (world frame). Defaults are motion_imitation's
    stance gains: x/y position and yaw angle are not servoed (velocity tracking) -- set their kp
    to servo them. wrench_weights (6,): S on the residual in ACCELERATION units (linear, angular),
    i.e. ||A f - b||^2 weighted by M^-T diag(S) M^-1 with M = blockdiag(m I, I_w); force_weight:
    alpha in alpha ||f||^2.
    """

    kp_linear: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 100.0]))
    kd_linear: np.ndarray = field(default_factory=lambda: np.array([40.0, 30.0, 10.0]))
    kp_angular: np.ndarray = field(default_factory=lambda: np.array([100.0, 100.0, 0.0]))
    kd_angular: np.ndarray = field(default_factory=lambda: np.array([10.0, 10.0, 30.0]))
    wrench_weights: np.ndarray = field(default_factory=lambda: np.array([1.0, 1.0, 1.0, 10.0, 10.0, 1.0]))
    force_weight: float = 1e-5
    on_failure: Literal["raise", "fallback"] = "raise"
    osqp_settings: dict = field(default_factory=_default_osqp_settings)

    def __post_init__(self) -> None:
        for name, size in (
            ("kp_linear", 3),
            ("kd_linear", 3),
            ("kp_angular", 3),
            ("kd_angular", 3),
            ("wrench_weights", 6),
        ):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (size,) or np.any(value < 0) or not np.all(np.isfinite(value)):
                raise ValueError(f"{name} must be {size} non-negative finite numbers")
            setattr(self, name, value)
        if not self.force_weight > 0:
            raise ValueError("force_weight must be positive")
        if self.on_failure not in ("raise", "fallback"):
            raise ValueError(f"on_failure must be 'raise' or 'fallback', got {self.on_failure!r}")


# --------------------------------------------------------------------------------------------
# Single-step force QP
# --------------------------------------------------------------------------------------------


class SingleStepForceQP:
    """One-step stance force distribution (motion_imitation / Unitree "static" stance controller).

    PD gains give a_des and alpha_des (see ``SingleStepQPConfig``); the wanted wrench is
    b = [m (a_des + g z), I_w alpha_des] with I_w = R I_body R^T (full current orientation), and
    A = [[I I I I], [[r_1]x .. [r_4]x]] (6 x 12) maps foot forces to the net wrench about the
    CoM. Solves  min ||A f - b||^2_S + alpha ||f||^2  s.t. the friction pyramid, stance f_z bounds
    and f = 0 on swing legs.
    """

    def __init__(self, params: RobotParams, config: SingleStepQPConfig | None = None) -> None:
        self.params = params
        self.config = config or SingleStepQPConfig()
        a_con = sp.kron(sp.eye(N_LEGS), sp.csc_matrix(_friction_block(params.friction)), format="csc")
        self._qp = _FixedPatternQP(N_FORCE, a_con, self.config.osqp_settings)
        self.stats = SolveStats()
        self.last_forces: np.ndarray | None = None  # (4, 3)
        self.last_wrench: np.ndarray | None = None  # (6,) desired b = [force, torque]

    def desired_accelerations(self, state: BodyState, desired: BodyState) -> tuple[np.ndarray, np.ndarray]:
        """(a_des, alpha_des) from the PD laws in ``SingleStepQPConfig`` (world frame)."""
        state, desired = _check_state("state", state), _check_state("desired", desired)
        c = self.config
        a_des = c.kp_linear * (desired.position - state.position) + c.kd_linear * (
            desired.linear_velocity - state.linear_velocity
        )
        r_err = Rotation.from_euler("xyz", desired.rpy) * Rotation.from_euler("xyz", state.rpy).inv()
        alpha_des = c.kp_angular * r_err.as_rotvec() + c.kd_angular * (
            desired.angular_velocity - state.angular_velocity
        )
        return a_des, alpha_des

    def solve(
        self, state: BodyState, desired: BodyState, foot_positions: np.ndarray, contacts: np.ndarray
    ) -> np.ndarray:
        """Forces (4, 3).

        state / desired: current and desired ``BodyState``; foot_positions (4, 3) CoM-to-foot,
        world; contacts (4,) bool stance flags.
        """
        t0 = time.perf_counter()
        state = _check_state("state", state)
        desired = _check_state("desired", desired)
        feet = _check_array("foot_positions", foot_positions, (N_LEGS, 3))
        contacts = _check_contacts("contacts", contacts, (N_LEGS,))
        p, c = self.params, self.config

        a_des, alpha_des = self.desired_accelerations(state, desired)
        rot = rpy_to_matrix(state.rpy)
        inertia_world = rot @ p.body_inertia @ rot.T
        gravity_up = np.array([0.0, 0.0, p.gravity])
        self.last_wrench = np.concatenate([p.mass * (a_des + gravity_up), inertia_world @ alpha_des])

        # residual in accelerations: M^-1 (A f - b) = A_n f - b_n, M = blockdiag(m I, I_w)
        a_n = np.empty((6, N_FORCE))
        a_n[0:3] = np.tile(np.eye(3) / p.mass, (1, N_LEGS))
        a_n[3:6] = np.linalg.solve(inertia_world, np.concatenate(skew(feet), axis=1))
        b_n = np.concatenate([a_des + gravity_up, alpha_des])
        sa = a_n * c.wrench_weights[:, None]
        hess = 2.0 * (a_n.T @ sa + c.force_weight * np.eye(N_FORCE))  # 1/2 f^T P f + q^T f
        grad = -2.0 * sa.T @ b_n
        lo, hi = _constraint_bounds(contacts[None, :], p.fz_min, p.fz_max)

        x, info, usable = self._qp.solve(hess, grad, lo, hi)
        forces = _finish(x, info, usable, contacts[None, :], p, self.last_forces, c.on_failure, self.stats)[0]
        if not self.stats.fallback:
            self.last_forces = forces
        self.stats.wall_time = time.perf_counter() - t0
        return forces.copy()

    def reset(self) -> None:
        """Forget the warm start and the fallback solution."""
        self._qp.reset()
        self.last_forces = None

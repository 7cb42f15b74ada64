"""The horizon convex MPC (Di Carlo et al. 2018) on a single rigid body: linearized about yaw,
zero-order hold, condensed into one QP over the horizon's forces (conventions in ``stance_qp``)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import scipy.sparse as sp
from scipy.linalg import expm

from mushroom_loco.expert_generation.stance_qp import (
    N_FORCE,
    N_LEGS,
    N_STATE,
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
from mushroom_loco.rotations import rotation_matrix_z

# rpy, position, angular velocity, linear velocity (motion_imitation's reference numbers)
REFERENCE_STATE_WEIGHTS = (5.0, 5.0, 0.2, 0.0, 0.0, 10.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0)


def _default_mpc_weights() -> np.ndarray:
    return np.array(REFERENCE_STATE_WEIGHTS)


@dataclass
class ConvexMPCConfig:
    """MPC settings.

    horizon: steps; dt: step length (s); state_weights (12,): diagonal of L for
    [rpy, position, angular velocity, linear velocity] (the gravity state gets weight 0);
    force_weight: alpha in the force regulariser; regularize_about_gravity: True gives
    alpha ||U - U_g||^2 with U_g = m g / n_stance on each stance leg's f_z (per step), False the
    plain alpha ||U||^2. With the reference weights (no weight on v_z) the plain form lets the
    body fall late in the horizon to save force and overshoots the first step's support
    (measured +21 % of m g standing still); about U_g there is no such incentive.
    on_failure: "raise" or "fallback" (module docstring); osqp_settings: passed to
    ``OSQP.setup`` (verbose is always off).
    """

    horizon: int = 10
    dt: float = 0.025
    state_weights: np.ndarray = field(default_factory=_default_mpc_weights)
    force_weight: float = 1e-5
    regularize_about_gravity: bool = True
    on_failure: Literal["raise", "fallback"] = "raise"
    osqp_settings: dict = field(default_factory=_default_osqp_settings)

    def __post_init__(self) -> None:
        self.state_weights = np.asarray(self.state_weights, dtype=float)
        if self.state_weights.shape != (12,) or np.any(self.state_weights < 0):
            raise ValueError("state_weights must be 12 non-negative numbers")
        if int(self.horizon) != self.horizon or self.horizon < 1:
            raise ValueError(f"horizon must be a positive integer, got {self.horizon}")
        if not self.dt > 0 or not self.force_weight > 0:
            raise ValueError("dt and force_weight must be positive")
        if self.on_failure not in ("raise", "fallback"):
            raise ValueError(f"on_failure must be 'raise' or 'fallback', got {self.on_failure!r}")


def continuous_dynamics(
    yaw: float, foot_positions: np.ndarray, mass: float, body_inertia: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Single-rigid-body dynamics x_dot = A x + B u linearised about ``yaw``.

    x = [rpy, p, omega, v, g] (13,), u = [f_1 .. f_4] (12,). Small roll/pitch give
    rpy_dot ~ R_z(yaw)^T omega; p_dot = v; omega_dot = I_w^-1 sum r_i x f_i with
    I_w = R_z I_body R_z^T; v_dot = sum f_i / m - g z (g is state 12, held constant).
    """
    rz = rotation_matrix_z(yaw)
    inertia_world_inv = np.linalg.inv(rz @ body_inertia @ rz.T)
    a = np.zeros((N_STATE, N_STATE))
    a[0:3, 6:9] = rz.T
    a[3:6, 9:12] = np.eye(3)
    a[11, 12] = -1.0
    b = np.zeros((N_STATE, N_FORCE))
    r_cross = skew(np.asarray(foot_positions, dtype=float))  # (4, 3, 3)
    b[6:9, :] = np.concatenate(inertia_world_inv @ r_cross, axis=1)  # I_w^-1 [r_i]x per leg
    b[9:12, :] = np.tile(np.eye(3) / mass, (1, N_LEGS))
    return a, b


def discretize(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Zero-order hold: exp([[A, B], [0, 0]] dt) = [[A_d, B_d], [0, I]].

    For the single-rigid-body model the block M = [[A, B], [0, 0]] dt is nilpotent (forces ->
    rates -> angles/positions, M^3 = 0), so the exponential series I + M + M^2/2 is exact; it is
    used when M^k vanishes for some k <= 5, otherwise ``scipy.linalg.expm``. Same numbers, but it
    keeps scipy's OpenBLAS out of the control loop: with numpy's and scipy's OpenBLAS thread
    pools both spinning, expm of this 25 x 25 matrix measured ~6 ms instead of ~0.05 ms.
    """
    n, m = b.shape
    block = np.zeros((n + m, n + m))
    block[:n, :n] = a * dt
    block[:n, n:] = b * dt
    e = np.eye(n + m) + block
    term = block
    for k in range(2, 6):
        term = term @ block / k  # M^k / k!
        if not np.any(term):
            break
        e = e + term
    else:
        e = expm(block)
    return e[:n, :n], e[:n, n:]


def condense(ad: np.ndarray, bd: np.ndarray, horizon: int) -> tuple[np.ndarray, np.ndarray]:
    """Eliminate the states: X = A_qp x0 + B_qp U with X = [x_1 .. x_N], U = [u_0 .. u_{N-1}].

    Block k of A_qp is A_d^(k+1); block (k, j) of B_qp is A_d^(k-j) B_d for j <= k, else 0.
    """
    n, m = bd.shape
    powers = [np.eye(n)]
    for _ in range(horizon):
        powers.append(powers[-1] @ ad)
    powers_arr = np.stack(powers)  # (N + 1, n, n)
    a_qp = powers_arr[1:].reshape(horizon * n, n)
    ab = powers_arr[:horizon] @ bd  # (N, n, m): A_d^k B_d
    steps = np.arange(horizon)
    lag = steps[:, None] - steps[None, :]
    blocks = np.where((lag >= 0)[:, :, None, None], ab[np.maximum(lag, 0)], 0.0)  # (N, N, n, m)
    b_qp = blocks.transpose(0, 2, 1, 3).reshape(horizon * n, horizon * m)
    return a_qp, b_qp


# --------------------------------------------------------------------------------------------
# Convex MPC
# --------------------------------------------------------------------------------------------


class ConvexMPC:
    """Condensed single-rigid-body MPC (Di Carlo et al. 2018) returning the first step's foot forces.

    Each call: linearise about the current yaw, discretise (ZOH, dt), condense over the horizon and
    solve  min (X - X_ref)^T L (X - X_ref) + alpha ||U||^2  s.t. friction pyramid, f_z bounds for
    stance legs and f = 0 for swing legs of each step's contact pattern. Foot positions are held at
    their current values over the horizon.
    """

    def __init__(self, params: RobotParams, config: ConvexMPCConfig | None = None) -> None:
        self.params = params
        self.config = config or ConvexMPCConfig()
        n_steps = self.config.horizon
        self.n_vars = n_steps * N_FORCE
        weights = np.concatenate([self.config.state_weights, [0.0]])  # gravity state unweighted
        self._l_diag = np.tile(weights, n_steps)  # (N * 13,)
        block = sp.csc_matrix(_friction_block(params.friction))
        a_con = sp.kron(sp.eye(n_steps * N_LEGS), block, format="csc")
        self._qp = _FixedPatternQP(self.n_vars, a_con, self.config.osqp_settings)
        self.stats = SolveStats()
        self.last_forces: np.ndarray | None = None  # (horizon, 4, 3) of the last usable solve
        self.last_prediction: np.ndarray | None = None  # (horizon, 13) predicted states

    def solve(
        self, state: BodyState, foot_positions: np.ndarray, contacts: np.ndarray, reference: np.ndarray
    ) -> np.ndarray:
        """Forces (4, 3) for the current step.

        state: current ``BodyState``; foot_positions (4, 3) CoM-to-foot, world; contacts (horizon, 4)
        bool schedule (row k: legs in stance during step k); reference (horizon, 12) desired
        [rpy, position, angular velocity (world), linear velocity] at times (k + 1) dt. The
        reference yaw is unwrapped to the current yaw so a +-pi crossing does not spin the robot.
        """
        t0 = time.perf_counter()
        n_steps = self.config.horizon
        state = _check_state("state", state)
        feet = _check_array("foot_positions", foot_positions, (N_LEGS, 3))
        contacts = _check_contacts("contacts", contacts, (n_steps, N_LEGS))
        reference = _check_array("reference", reference, (n_steps, 12)).copy()

        p = self.params
        x0 = np.concatenate([state.as_vector(), [p.gravity]])
        reference[:, 2] = np.unwrap(np.concatenate([[x0[2]], reference[:, 2]]))[1:]
        x_ref = np.concatenate([reference, np.full((n_steps, 1), p.gravity)], axis=1).reshape(-1)

        a_c, b_c = continuous_dynamics(x0[2], feet, p.mass, p.body_inertia)
        ad, bd = discretize(a_c, b_c, self.config.dt)
        a_qp, b_qp = condense(ad, bd, n_steps)

        # cost 1/2 U^T P U + q^T U with P = 2 (B^T L B + alpha I), q = 2 B^T L (A x0 - X_ref) - 2 alpha U_g
        alpha = self.config.force_weight
        lb = b_qp * self._l_diag[:, None]
        hess = 2.0 * (b_qp.T @ lb + alpha * np.eye(self.n_vars))
        grad = 2.0 * lb.T @ (a_qp @ x0 - x_ref)
        if self.config.regularize_about_gravity:
            n_stance = contacts.sum(axis=1, keepdims=True)
            u_g = np.zeros((n_steps, N_LEGS, 3))
            u_g[..., 2] = np.where(contacts, p.mass * p.gravity / np.maximum(n_stance, 1), 0.0)
            grad -= 2.0 * alpha * u_g.reshape(-1)
        lo, hi = _constraint_bounds(contacts, p.fz_min, p.fz_max)

        x, info, usable = self._qp.solve(hess, grad, lo, hi)
        forces = _finish(x, info, usable, contacts, p, self.last_forces, self.config.on_failure, self.stats)
        if not self.stats.fallback:
            self.last_forces = forces
        self.last_prediction = (a_qp @ x0 + b_qp @ forces.reshape(-1)).reshape(n_steps, N_STATE)
        self.stats.wall_time = time.perf_counter() - t0
        return forces[0].copy()

    def reset(self) -> None:
        """Forget the warm start and the fallback solution (e.g. at an episode reset)."""
        self._qp.reset()
        self.last_forces = None
        self.last_prediction = None

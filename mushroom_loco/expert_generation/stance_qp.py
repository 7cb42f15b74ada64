"""Stance-leg ground-reaction-force solvers for the quadruped expert controller.

Two solvers turn a body state, the feet and a contact pattern into the forces the stance feet
push on the ground with (the controller maps them to torques with tau = -J^T f):

* ``ConvexMPC`` -- MIT-style convex MPC on a single rigid body (Di Carlo et al. 2018), condensed
  into one QP over the horizon's forces.
* ``SingleStepForceQP`` -- the one-step "static" stance QP (Unitree / motion_imitation style):
  PD gains give a desired body acceleration, the QP distributes the matching wrench on the feet.

Conventions (shared by both):

* World frame, z up, gravity ``-gravity * z``.
* ``BodyState``: ``rpy`` (3,) roll, pitch, yaw with R = R_z(yaw) R_y(pitch) R_x(roll);
  ``position`` (3,) CoM position in the world; ``angular_velocity`` (3,) in the WORLD frame;
  ``linear_velocity`` (3,) in the world frame.
* ``foot_positions`` (4, 3): vector from the CoM to each foot, world frame, legs FR, FL, RR, RL.
* Returned forces (4, 3): the force each foot exerts ON THE BODY (ground reaction), world frame.
* Normal-force bounds: the reference numbers "f_z in [0.1, 10] mg" are read PER LEG as
  ``f_z in [fz_min_scale, fz_max_scale] * m g / 4`` (one leg's share of the weight), defaults 0.1
  and 10; both scales are configurable. Swing legs are forced to f = 0 (all three components).
* Friction: the linearised pyramid |f_x| <= mu f_z, |f_y| <= mu f_z (mu = 0.45 by default).

Both solvers use OSQP (1.x API), set up once on the first call with a fixed sparsity pattern and
updated in place afterwards (P values, q, bounds); swing legs are expressed through bounds only,
so the pattern never changes. Each solve is warm-started from the previous primal/dual solution.
The returned forces are projected onto the exact constraint set (swing legs exactly 0, f_z
clipped to its bounds, then |f_x|, |f_y| clipped to mu f_z) to remove OSQP's tolerance-level
violations; the size of that correction is reported in ``SolveStats.projection_correction``.

Failure behaviour: if OSQP ends in any status other than "solved" / "solved inaccurate" (or
returns non-finite values), ``on_failure="raise"`` (the default) raises ``StanceQPError``;
``on_failure="fallback"`` instead returns the previous solve's forces (swing legs of the current
contact pattern zeroed and projected), sets ``SolveStats.fallback = True`` and emits a
``RuntimeWarning``. With no previous solution the fallback raises as well.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import osqp
import scipy.sparse as sp
from scipy.linalg import expm
from scipy.spatial.transform import Rotation

N_LEGS = 4
N_STATE = 13  # [rpy, p, omega, v, g]
N_FORCE = 3 * N_LEGS
_ROWS_PER_LEG = 7  # 4 friction-pyramid rows + f_x, f_y, f_z bound rows
_OK_STATUSES = ("solved", "solved inaccurate")


class StanceQPError(RuntimeError):
    """OSQP did not produce a usable solution (status kept in ``status``)."""

    def __init__(self, message: str, status: str = "") -> None:
        super().__init__(message)
        self.status = status


# --------------------------------------------------------------------------------------------
# Inputs, configuration and statistics
# --------------------------------------------------------------------------------------------


@dataclass
class BodyState:
    """Rigid-body state of the trunk (see module docstring for frames and order)."""

    rpy: np.ndarray
    position: np.ndarray
    angular_velocity: np.ndarray
    linear_velocity: np.ndarray

    def as_vector(self) -> np.ndarray:
        """(12,) = [rpy, position, angular velocity (world), linear velocity] (the MPC order)."""
        return np.concatenate(
            [
                np.asarray(v, dtype=float).reshape(-1)
                for v in (self.rpy, self.position, self.angular_velocity, self.linear_velocity)
            ]
        )

    @classmethod
    def from_vector(cls, x: np.ndarray) -> BodyState:
        """Inverse of ``as_vector``."""
        x = np.asarray(x, dtype=float)
        return cls(x[0:3].copy(), x[3:6].copy(), x[6:9].copy(), x[9:12].copy())


@dataclass
class RobotParams:
    """Robot constants for the single-rigid-body model.

    mass (kg); body_inertia (3, 3) about the CoM in the body frame (legs lumped or ignored, as the
    caller decides); friction: pyramid coefficient mu; fz_min_scale / fz_max_scale: stance-leg
    normal force bounds as multiples of one leg's weight share m g / 4; gravity (m/s^2).
    """

    mass: float
    body_inertia: np.ndarray
    friction: float = 0.45
    fz_min_scale: float = 0.1
    fz_max_scale: float = 10.0
    gravity: float = 9.81

    def __post_init__(self) -> None:
        self.body_inertia = np.asarray(self.body_inertia, dtype=float)
        if not (np.isfinite(self.mass) and self.mass > 0):
            raise ValueError(f"mass must be a positive finite number, got {self.mass}")
        if self.body_inertia.shape != (3, 3) or not np.all(np.isfinite(self.body_inertia)):
            raise ValueError(f"body_inertia must be a finite (3, 3) matrix, got {self.body_inertia.shape}")
        if np.any(np.linalg.eigvalsh(0.5 * (self.body_inertia + self.body_inertia.T)) <= 0):
            raise ValueError("body_inertia must be symmetric positive definite")
        if not self.friction > 0:
            raise ValueError(f"friction must be positive, got {self.friction}")
        if not 0 <= self.fz_min_scale <= self.fz_max_scale:
            raise ValueError(
                f"need 0 <= fz_min_scale <= fz_max_scale, got {self.fz_min_scale}, {self.fz_max_scale}"
            )

    @property
    def fz_min(self) -> float:
        """Stance-leg minimum normal force (N): fz_min_scale * m g / 4."""
        return self.fz_min_scale * self.mass * self.gravity / N_LEGS

    @property
    def fz_max(self) -> float:
        """Stance-leg maximum normal force (N): fz_max_scale * m g / 4."""
        return self.fz_max_scale * self.mass * self.gravity / N_LEGS


def _default_mpc_weights() -> np.ndarray:
    # rpy, position, angular velocity, linear velocity (motion_imitation's reference numbers)
    return np.array([5.0, 5.0, 0.2, 0.0, 0.0, 10.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0])


def _default_osqp_settings() -> dict:
    # polishing off: OSQP 1.x prints "Polishing not needed" even with verbose=False; the exact
    # projection afterwards removes the (<= ~1e-2 N) tolerance-level violations instead
    return dict(eps_abs=1e-4, eps_rel=1e-4, max_iter=4000, polishing=False, adaptive_rho=True)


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


@dataclass
class SolveStats:
    """What the last solve did.

    status / status_val: OSQP's; iterations: ADMM iterations; solver_time: OSQP's run time (s,
    update + solve + polish); wall_time: the whole ``solve`` call (s, incl. building the QP);
    fallback: the previous solution was returned; projection_correction: largest |change| (N)
    made when projecting the QP solution onto the exact constraints.
    """

    status: str = "unsolved"
    status_val: int = -1
    iterations: int = 0
    solver_time: float = 0.0
    wall_time: float = 0.0
    fallback: bool = False
    projection_correction: float = 0.0


# --------------------------------------------------------------------------------------------
# Math helpers
# --------------------------------------------------------------------------------------------


def skew(v: np.ndarray) -> np.ndarray:
    """[v]x with [v]x w = v x w; works on (..., 3) -> (..., 3, 3)."""
    v = np.asarray(v, dtype=float)
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def rot_z(yaw: float) -> np.ndarray:
    """Rotation about world z by ``yaw``."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_to_matrix(rpy: np.ndarray) -> np.ndarray:
    """R = R_z(yaw) R_y(pitch) R_x(roll) (extrinsic x-y-z)."""
    return Rotation.from_euler("xyz", np.asarray(rpy, dtype=float)).as_matrix()


def continuous_dynamics(
    yaw: float, foot_positions: np.ndarray, mass: float, body_inertia: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Single-rigid-body dynamics x_dot = A x + B u linearised about ``yaw``.

    x = [rpy, p, omega, v, g] (13,), u = [f_1 .. f_4] (12,). Small roll/pitch give
    rpy_dot ~ R_z(yaw)^T omega; p_dot = v; omega_dot = I_w^-1 sum r_i x f_i with
    I_w = R_z I_body R_z^T; v_dot = sum f_i / m - g z (g is state 12, held constant).
    """
    rz = rot_z(yaw)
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


def _friction_block(mu: float) -> np.ndarray:
    """Constraint rows for one leg's (f_x, f_y, f_z): pyramid, then the three force bounds."""
    return np.array(
        [
            [1.0, 0.0, -mu],  # f_x - mu f_z <= 0
            [1.0, 0.0, mu],  # f_x + mu f_z >= 0
            [0.0, 1.0, -mu],  # f_y - mu f_z <= 0
            [0.0, 1.0, mu],  # f_y + mu f_z >= 0
            [1.0, 0.0, 0.0],  # f_x: free (stance) / 0 (swing)
            [0.0, 1.0, 0.0],  # f_y: free (stance) / 0 (swing)
            [0.0, 0.0, 1.0],  # f_z in [f_min, f_max] (stance) / 0 (swing)
        ]
    )


def _constraint_bounds(contacts: np.ndarray, fz_min: float, fz_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Bounds for ``_friction_block`` rows of every (step, leg) in ``contacts`` (K, 4) bool."""
    inf = np.inf
    stance_lo = np.array([-inf, 0.0, -inf, 0.0, -inf, -inf, fz_min])
    stance_hi = np.array([0.0, inf, 0.0, inf, inf, inf, fz_max])
    swing_lo = np.array([-inf, 0.0, -inf, 0.0, 0.0, 0.0, 0.0])
    swing_hi = np.array([0.0, inf, 0.0, inf, 0.0, 0.0, 0.0])
    c = contacts.reshape(-1, 1)
    lo = np.where(c, stance_lo, swing_lo).reshape(-1)
    hi = np.where(c, stance_hi, swing_hi).reshape(-1)
    return lo, hi


def project_forces(forces: np.ndarray, contacts: np.ndarray, params: RobotParams) -> np.ndarray:
    """Exact projection onto the constraints: swing legs 0, f_z clipped, |f_xy| <= mu f_z."""
    f = np.array(forces, dtype=float).reshape(-1, N_LEGS, 3)
    c = np.asarray(contacts, dtype=bool).reshape(-1, N_LEGS)
    fz = np.clip(f[..., 2], params.fz_min, params.fz_max)
    limit = params.friction * fz
    f[..., 0] = np.clip(f[..., 0], -limit, limit)
    f[..., 1] = np.clip(f[..., 1], -limit, limit)
    f[..., 2] = fz
    f[~c] = 0.0
    return f.reshape(np.shape(forces))


# --------------------------------------------------------------------------------------------
# Input validation
# --------------------------------------------------------------------------------------------


def _check_array(name: str, value: object, shape: tuple[int, ...]) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise ValueError(f"{name} must be a numeric array of shape {shape}") from err
    if arr.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains NaN or inf: {arr}")
    return arr


def _check_contacts(name: str, value: object, shape: tuple[int, ...]) -> np.ndarray:
    arr = np.asarray(value)
    if arr.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {arr.shape}")
    if arr.dtype != bool:
        if not np.issubdtype(arr.dtype, np.number) or not np.all(np.isin(arr, (0, 1))):
            raise ValueError(f"{name} must be boolean (or 0/1)")
        arr = arr.astype(bool)
    return arr


def _check_state(name: str, state: BodyState) -> BodyState:
    for attr in ("rpy", "position", "angular_velocity", "linear_velocity"):
        if not hasattr(state, attr):
            raise ValueError(f"{name} must have attribute {attr!r} (a BodyState)")
    return BodyState(
        *(
            _check_array(f"{name}.{attr}", getattr(state, attr), (3,))
            for attr in ("rpy", "position", "angular_velocity", "linear_velocity")
        )
    )


# --------------------------------------------------------------------------------------------
# OSQP wrapper with a fixed pattern
# --------------------------------------------------------------------------------------------


class _FixedPatternQP:
    """min 1/2 x^T P x + q^T x  s.t.  l <= A x <= u, with P dense (full upper triangle kept) and A fixed.

    OSQP is set up on the first solve (its Ruiz scaling then fits real data) and only updated
    afterwards; the upper-triangle pattern is stored with explicit zeros so it never changes.
    """

    def __init__(self, n: int, a: sp.csc_matrix, settings: dict) -> None:
        self.n = n
        self.a = sp.csc_matrix(a)
        self.settings = dict(settings)
        self.settings["verbose"] = False
        self._osqp_v1 = int(osqp.__version__.split(".")[0]) >= 1
        if not self._osqp_v1:  # osqp 0.6 setting names (setup.py allows osqp >= 0.6.5)
            for new, old in (("polishing", "polish"), ("warm_starting", "warm_start")):
                if new in self.settings:
                    self.settings[old] = self.settings.pop(new)
        cols, rows = np.tril_indices(n)  # column-major upper triangle: column c holds rows 0..c
        self._rows, self._cols = rows, cols
        self._indptr = np.concatenate([[0], np.cumsum(np.arange(1, n + 1))])
        self._solver: osqp.OSQP | None = None
        self.x: np.ndarray | None = None
        self.y: np.ndarray | None = None

    def solve(
        self, p_dense: np.ndarray, q: np.ndarray, lo: np.ndarray, hi: np.ndarray
    ) -> tuple[np.ndarray, object, bool]:
        px = p_dense[self._rows, self._cols]
        if self._solver is None:
            p = sp.csc_matrix((px, self._rows, self._indptr), shape=(self.n, self.n))
            self._solver = osqp.OSQP()
            self._solver.setup(p, q, self.a, lo, hi, **self.settings)
        else:
            self._solver.update(Px=px, q=q, l=lo, u=hi)
            if self.x is not None:
                self._solver.warm_start(x=self.x, y=self.y)
        result = self._solver.solve(raise_error=False) if self._osqp_v1 else self._solver.solve()
        status = str(result.info.status)
        x = np.asarray(result.x, dtype=float) if result.x is not None else np.full(self.n, np.nan)
        usable = status in _OK_STATUSES and np.all(np.isfinite(x))
        if usable:
            self.x, self.y = x.copy(), np.asarray(result.y, dtype=float).copy()
        return x, result.info, usable

    def reset(self) -> None:
        """Next solve starts cold (OSQP would otherwise reuse its last iterate)."""
        self.x = self.y = None
        if self._solver is not None:
            self._solver.warm_start(x=np.zeros(self.n), y=np.zeros(self.a.shape[0]))


def _finish(
    x: np.ndarray,
    info,
    usable: bool,
    contacts: np.ndarray,
    params: RobotParams,
    previous: np.ndarray | None,
    on_failure: str,
    stats: SolveStats,
) -> np.ndarray:
    """Status bookkeeping, failure policy and the exact projection shared by both solvers."""
    stats.status, stats.status_val = str(info.status), int(info.status_val)
    stats.iterations, stats.solver_time = int(info.iter), float(info.run_time)
    stats.fallback = False
    if not usable:
        if on_failure == "fallback" and previous is not None:
            stats.fallback = True
            warnings.warn(
                f"stance QP failed (OSQP status {info.status!r}); reusing the previous forces",
                RuntimeWarning,
                stacklevel=3,
            )
            out = project_forces(np.reshape(previous, (-1, N_LEGS, 3)), contacts, params)
            stats.projection_correction = 0.0
            return out
        raise StanceQPError(
            f"stance QP failed: OSQP status {info.status!r} after {info.iter} iterations", str(info.status)
        )
    forces = x.reshape(-1, N_LEGS, 3)
    projected = project_forces(forces, contacts, params)
    stats.projection_correction = float(np.max(np.abs(projected - forces)))
    return projected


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

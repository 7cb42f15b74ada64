"""Stance-leg ground-reaction-force solvers for the quadruped expert controller: the shared
pieces (body state, robot constants, friction constraints, the fixed-pattern OSQP wrapper).

Two solvers (in ``convex_mpc`` and ``force_qp``) turn a body state, the feet and a contact
pattern into the forces the stance feet push on the ground with (the controller maps them to
torques with tau = -J^T f):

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

import warnings
from dataclasses import dataclass

import numpy as np
import osqp
import scipy.sparse as sp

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


def _default_osqp_settings() -> dict:
    # polishing off: OSQP 1.x prints "Polishing not needed" even with verbose=False; the exact
    # projection afterwards removes the (<= ~1e-2 N) tolerance-level violations instead
    return dict(eps_abs=1e-4, eps_rel=1e-4, max_iter=4000, polishing=False, adaptive_rho=True)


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

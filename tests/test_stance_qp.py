"""Stance force solvers (convex MPC and single-step QP) on an A1-like single rigid body.

A1-like numbers: 12.45 kg, trunk inertia diag(0.0159, 0.0378, 0.0457) about the CoM (the legs'
contribution to the inertia is ignored), feet at (+-0.183, +-0.13, -0.27) from the CoM.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from mushroom_loco.expert_generation.convex_mpc import (
    ConvexMPC,
    ConvexMPCConfig,
    condense,
    continuous_dynamics,
    discretize,
)
from mushroom_loco.expert_generation.force_qp import SingleStepForceQP
from mushroom_loco.expert_generation.stance_qp import BodyState, RobotParams, StanceQPError, skew
from mushroom_loco.rotations import rotation_matrix_z

MASS = 12.45
INERTIA = np.diag([0.0159, 0.0378, 0.0457])
FEET = np.array(
    [  # FR, FL, RR, RL
        [0.183, -0.13, -0.27],
        [0.183, 0.13, -0.27],
        [-0.183, -0.13, -0.27],
        [-0.183, 0.13, -0.27],
    ]
)
WEIGHT = MASS * 9.81
HORIZON, DT = 10, 0.025
TROT = np.array([True, False, False, True])  # FR + RL diagonal


@pytest.fixture
def params() -> RobotParams:
    return RobotParams(mass=MASS, body_inertia=INERTIA)


def standing(yaw: float = 0.0) -> BodyState:
    return BodyState(np.array([0.0, 0.0, yaw]), np.array([0.0, 0.0, 0.27]), np.zeros(3), np.zeros(3))


def reference(state: BodyState, v_world=(0.0, 0.0), yaw_rate: float = 0.0) -> np.ndarray:
    """What the caller builds: the state held, the commanded velocity integrated."""
    t = np.arange(1, HORIZON + 1) * DT
    ref = np.tile(state.as_vector(), (HORIZON, 1))
    ref[:, 2] += yaw_rate * t
    ref[:, 3:5] += np.outer(t, v_world)
    ref[:, 8] = yaw_rate
    ref[:, 9:11] = v_world
    return ref


def mpc_forces(params, state, feet=FEET, contacts=None, ref=None, solver=None) -> np.ndarray:
    solver = solver or ConvexMPC(params)
    schedule = np.ones((HORIZON, 4), bool) if contacts is None else np.tile(contacts, (HORIZON, 1))
    return solver.solve(state, feet, schedule, reference(state) if ref is None else ref)


def qp_forces(params, state, desired=None, feet=FEET, contacts=None, solver=None) -> np.ndarray:
    solver = solver or SingleStepForceQP(params)
    contacts = np.ones(4, bool) if contacts is None else contacts
    return solver.solve(state, state if desired is None else desired, feet, contacts)


def assert_feasible(forces: np.ndarray, contacts: np.ndarray, params: RobotParams, tol: float = 1e-6) -> None:
    stance = forces[contacts]
    assert np.all(np.abs(stance[:, 0]) <= params.friction * stance[:, 2] + tol)
    assert np.all(np.abs(stance[:, 1]) <= params.friction * stance[:, 2] + tol)
    assert np.all(stance[:, 2] >= params.fz_min - tol) and np.all(stance[:, 2] <= params.fz_max + tol)
    assert np.all(np.abs(forces[~contacts]) <= tol)


def yaw_torque(forces: np.ndarray, feet: np.ndarray = FEET) -> float:
    return float(np.cross(feet, forces).sum(axis=0)[2])


# ------------------------------------------------------------------------ physics of the answer


@pytest.mark.parametrize("which", ["mpc", "qp"])
@pytest.mark.parametrize("yaw", [0.0, 1.0])
def test_standing_still_carries_the_weight(params, which, yaw):
    state, feet = standing(yaw), FEET @ rotation_matrix_z(yaw).T
    forces = mpc_forces(params, state, feet) if which == "mpc" else qp_forces(params, state, feet=feet)
    assert forces.shape == (4, 3)
    assert abs(forces[:, 2].sum() - WEIGHT) <= 0.02 * WEIGHT
    assert np.all(np.abs(forces[:, :2]) <= 1e-3 * WEIGHT)
    assert_feasible(forces, np.ones(4, bool), params)


@pytest.mark.parametrize("which", ["mpc", "qp"])
def test_swing_legs_get_exactly_zero(params, which):
    state = standing()
    forces = (
        mpc_forces(params, state, contacts=TROT)
        if which == "mpc"
        else qp_forces(params, state, contacts=TROT)
    )
    assert np.all(np.abs(forces[~TROT]) <= 1e-6)
    assert abs(forces[TROT, 2].sum() - WEIGHT) <= 0.02 * WEIGHT
    assert np.all(forces[TROT, 2] > 0.3 * WEIGHT)
    assert_feasible(forces, TROT, params)


@pytest.mark.parametrize("which", ["mpc", "qp"])
def test_friction_cone_holds_under_large_demand(params, which):
    state = standing()
    if which == "mpc":
        forces = mpc_forces(params, state, ref=reference(state, v_world=(2.0, 1.0)))
    else:
        desired = BodyState(state.rpy, state.position, state.angular_velocity, np.array([2.0, 1.0, 0.0]))
        forces = qp_forces(params, state, desired)
    mu = params.friction
    assert np.all(np.abs(forces[:, 0]) <= mu * forces[:, 2] + 1e-6)
    assert np.all(np.abs(forces[:, 1]) <= mu * forces[:, 2] + 1e-6)
    # the demand really saturates the cone (otherwise the test proves nothing)
    assert np.max(np.abs(forces[:, :2]).sum(axis=1) / (mu * forces[:, 2])) > 0.99
    assert forces[:, 0].sum() > 0


@pytest.mark.parametrize("which", ["mpc", "qp"])
def test_commands_produce_matching_net_force_and_torque(params, which):
    state = standing()
    if which == "mpc":
        forward = mpc_forces(params, state, ref=reference(state, v_world=(0.5, 0.0)))
        turning = mpc_forces(params, state, ref=reference(state, yaw_rate=1.0))
    else:
        ahead = BodyState(state.rpy, state.position, np.zeros(3), np.array([0.5, 0.0, 0.0]))
        spin = BodyState(state.rpy, state.position, np.array([0.0, 0.0, 1.0]), np.zeros(3))
        forward, turning = qp_forces(params, state, ahead), qp_forces(params, state, spin)
    assert forward[:, 0].sum() > 1.0
    assert yaw_torque(turning) > 0.01
    assert abs(turning[:, 2].sum() - WEIGHT) <= 0.02 * WEIGHT


def test_mpc_reference_yaw_is_unwrapped(params):
    """Current yaw just below +pi, reference just above it (written as -pi + ...): a small left turn."""
    yaw = np.pi - 0.01
    state = standing(yaw)
    ref = reference(state)
    ref[:, 2] = -np.pi + 0.01
    forces = mpc_forces(params, state, FEET @ rotation_matrix_z(yaw).T, ref=ref)
    assert 0 < yaw_torque(forces, FEET @ rotation_matrix_z(yaw).T) < 2.0


def test_mpc_plain_force_regulariser_option(params):
    mpc = ConvexMPC(params, ConvexMPCConfig(regularize_about_gravity=False))
    forces = mpc_forces(params, standing(), solver=mpc)
    assert_feasible(forces, np.ones(4, bool), params)
    assert forces[:, 2].sum() > 0.9 * WEIGHT


# ------------------------------------------------------------------------ model matrices


def test_skew_is_cross_product():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(2, 3))
    np.testing.assert_allclose(skew(a) @ b, np.cross(a, b), atol=1e-14)


def test_discrete_dynamics_match_euler_integration(params):
    rng = np.random.default_rng(1)
    yaw = 0.7
    a, b = continuous_dynamics(yaw, FEET @ rotation_matrix_z(yaw).T, MASS, INERTIA)
    x0 = np.concatenate([rng.normal(scale=0.1, size=12), [9.81]])
    u = rng.normal(scale=10.0, size=12) + np.tile([0, 0, WEIGHT / 4], 4)

    small = 1e-3
    ad, bd = discretize(a, b, small)
    np.testing.assert_allclose(ad @ x0 + bd @ u, x0 + small * (a @ x0 + b @ u), atol=1e-3)

    ad, bd = discretize(a, b, DT)  # the MPC step against a fine Euler integration
    x, substeps = x0.copy(), 5000
    for _ in range(substeps):
        x = x + DT / substeps * (a @ x + b @ u)
    np.testing.assert_allclose(ad @ x0 + bd @ u, x, atol=1e-3)

    from scipy.linalg import expm  # the nilpotent series equals the matrix exponential

    block = np.zeros((25, 25))
    block[:13, :13], block[:13, 13:] = a, b
    e = expm(block * DT)
    np.testing.assert_allclose(ad, e[:13, :13], atol=1e-12)
    np.testing.assert_allclose(bd, e[:13, 13:], atol=1e-12)


def test_condensed_prediction_equals_rollout():
    rng = np.random.default_rng(2)
    a, b = continuous_dynamics(0.3, FEET, MASS, INERTIA)
    ad, bd = discretize(a, b, DT)
    a_qp, b_qp = condense(ad, bd, HORIZON)
    assert a_qp.shape == (13 * HORIZON, 13) and b_qp.shape == (13 * HORIZON, 12 * HORIZON)
    x0 = np.concatenate([rng.normal(size=12), [9.81]])
    u = rng.normal(scale=20.0, size=(HORIZON, 12))
    x, rollout = x0, []
    for k in range(HORIZON):
        x = ad @ x + bd @ u[k]
        rollout.append(x)
    predicted = a_qp @ x0 + b_qp @ u.reshape(-1)
    np.testing.assert_allclose(predicted, np.concatenate(rollout), rtol=1e-12, atol=1e-10)


# ------------------------------------------------------------------------ solver behaviour


def _timings(solve, n: int = 50) -> tuple[float, float]:
    times = []
    for _ in range(n):
        times.append(solve())
    return float(np.median(times)), float(np.percentile(times, 95))


def test_warm_start_and_timing(params):
    state = standing()
    ref = reference(state, v_world=(0.5, 0.0), yaw_rate=0.5)
    schedule = np.tile(TROT, (HORIZON, 1))
    mpc = ConvexMPC(params)
    mpc.solve(state, FEET, schedule, ref)
    first = mpc.stats.iterations
    mpc.solve(state, FEET, schedule, ref)
    assert mpc.stats.iterations <= first
    assert mpc.stats.status == "solved"

    desired = BodyState(state.rpy, state.position, np.array([0, 0, 0.5]), np.array([0.5, 0, 0]))
    qp = SingleStepForceQP(params)
    qp.solve(state, desired, FEET, TROT)
    first_qp = qp.stats.iterations
    qp.solve(state, desired, FEET, TROT)
    assert qp.stats.iterations <= first_qp

    def mpc_call() -> float:
        mpc.solve(state, FEET, schedule, ref)
        return mpc.stats.wall_time

    def qp_call() -> float:
        qp.solve(state, desired, FEET, TROT)
        return qp.stats.wall_time

    mpc_med, mpc_p95 = _timings(mpc_call)
    qp_med, qp_p95 = _timings(qp_call)
    print(
        f"\nConvexMPC (horizon {HORIZON}) solve: median {mpc_med * 1e3:.2f} ms, "
        f"p95 {mpc_p95 * 1e3:.2f} ms, {first} iterations cold / {mpc.stats.iterations} warm"
    )
    print(
        f"SingleStepForceQP solve: median {qp_med * 1e3:.3f} ms, p95 {qp_p95 * 1e3:.3f} ms, "
        f"{first_qp} iterations cold / {qp.stats.iterations} warm"
    )


def test_failure_raises_or_falls_back(params):
    state = standing()
    schedule = np.ones((HORIZON, 4), bool)
    mpc = ConvexMPC(params)
    good = mpc.solve(state, FEET, schedule, reference(state))
    mpc._qp._solver.update_settings(max_iter=1)  # make the next solve stop unsolved
    hard = reference(state, v_world=(1.0, 0.0))
    with pytest.raises(StanceQPError, match="maximum iterations"):
        mpc.solve(state, FEET, schedule, hard)

    mpc.config.on_failure = "fallback"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        forces = mpc.solve(state, FEET, np.tile(TROT, (HORIZON, 1)), hard)
    assert mpc.stats.fallback and any(issubclass(w.category, RuntimeWarning) for w in caught)
    np.testing.assert_allclose(forces[TROT], good[TROT])
    assert np.all(forces[~TROT] == 0.0)

    mpc.reset()  # no previous solution: nothing to fall back on
    with pytest.raises(StanceQPError):
        mpc.solve(state, FEET, schedule, hard)


# ------------------------------------------------------------------------ bad input


def _nan_in(state: BodyState, field: str) -> BodyState:
    values = {
        k: np.array(getattr(state, k), dtype=float)
        for k in ("rpy", "position", "angular_velocity", "linear_velocity")
    }
    values[field][1] = np.nan
    return BodyState(**values)


@pytest.mark.parametrize("field", ["rpy", "position", "angular_velocity", "linear_velocity"])
def test_nan_state_is_rejected(params, field):
    state, bad = standing(), _nan_in(standing(), field)
    with pytest.raises(ValueError, match=f"state.{field}"):
        ConvexMPC(params).solve(bad, FEET, np.ones((HORIZON, 4), bool), reference(state))
    with pytest.raises(ValueError, match=f"state.{field}"):
        SingleStepForceQP(params).solve(bad, state, FEET, np.ones(4, bool))
    with pytest.raises(ValueError, match=f"desired.{field}"):
        SingleStepForceQP(params).solve(state, bad, FEET, np.ones(4, bool))


def test_wrong_shapes_are_rejected(params):
    state = standing()
    mpc, qp = ConvexMPC(params), SingleStepForceQP(params)
    schedule, ref = np.ones((HORIZON, 4), bool), reference(state)
    with pytest.raises(ValueError, match="foot_positions"):
        mpc.solve(state, FEET[:3], schedule, ref)
    with pytest.raises(ValueError, match="contacts"):
        mpc.solve(state, FEET, np.ones(4, bool), ref)
    with pytest.raises(ValueError, match="reference"):
        mpc.solve(state, FEET, schedule, ref[:, :9])
    with pytest.raises(ValueError, match="reference"):
        mpc.solve(state, FEET, schedule, np.where(np.eye(HORIZON, 12, dtype=bool), np.nan, ref))
    with pytest.raises(ValueError, match="state.rpy"):
        mpc.solve(BodyState(np.zeros(4), state.position, np.zeros(3), np.zeros(3)), FEET, schedule, ref)
    with pytest.raises(ValueError, match="contacts"):
        qp.solve(state, state, FEET, np.ones((2, 4), bool))
    with pytest.raises(ValueError, match="contacts"):
        qp.solve(state, state, FEET, np.array([1, 0, 2, 1]))
    with pytest.raises(ValueError, match="foot_positions"):
        qp.solve(state, state, FEET.T, np.ones(4, bool))
    with pytest.raises(ValueError, match="body_inertia"):
        RobotParams(mass=MASS, body_inertia=np.eye(2))

"""Adapters from the controller's view (a ``RobotState`` and the MPC reference) to the stance
QPs of ``stance_qp``: the horizon convex MPC or the single-step force QP."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from mushroom_loco.expert_generation.convex_mpc import ConvexMPC, ConvexMPCConfig
from mushroom_loco.expert_generation.force_qp import SingleStepForceQP, SingleStepQPConfig
from mushroom_loco.expert_generation.stance_qp import BodyState, RobotParams
from mushroom_loco.expert_generation.state import RobotState
from mushroom_loco.registry import Registry


class StanceForces:
    """Common part: the solver, its timing, and the body state the QPs take."""

    solver: ConvexMPC | SingleStepForceQP
    solves_every_step: bool  # False: re-plan only every MPC step (the plan's first forces are held)

    @property
    def last_solve_time(self) -> float:
        return self.solver.stats.wall_time

    @staticmethod
    def body(rpy: np.ndarray, com: np.ndarray, state: RobotState) -> BodyState:
        return BodyState(rpy, com, state.base_ang_vel, state.base_lin_vel)


class MPCStance(StanceForces):
    """Ground forces from the convex MPC over the gait's contact schedule (fallback to the last
    plan if OSQP fails once, so a single bad solve does not drop the robot)."""

    solves_every_step = False

    def __init__(self, params: RobotParams, horizon: int, dt: float, state_weights: np.ndarray) -> None:
        self.solver = ConvexMPC(
            params,
            ConvexMPCConfig(horizon=horizon, dt=dt, state_weights=state_weights, on_failure="fallback"),
        )

    def forces(
        self,
        rpy: np.ndarray,
        com: np.ndarray,
        state: RobotState,
        feet_rel: np.ndarray,
        reference: np.ndarray,
        schedule: np.ndarray,
        in_stance: np.ndarray,
    ) -> np.ndarray:
        schedule = schedule.copy()
        schedule[0] = in_stance
        return self.solver.solve(self.body(rpy, com, state), feet_rel, schedule, reference)


class SingleStepStance(StanceForces):
    """The thesis expert's stance controller: PD on the body pose to a desired wrench, one QP."""

    solves_every_step = True

    def __init__(self, params: RobotParams) -> None:
        config = SingleStepQPConfig(on_failure="fallback")
        config.kp_linear = np.array([0.0, 0.0, 100.0])
        self.solver = SingleStepForceQP(params, config)

    def forces(
        self,
        rpy: np.ndarray,
        com: np.ndarray,
        state: RobotState,
        feet_rel: np.ndarray,
        reference: np.ndarray,
        schedule: np.ndarray,
        in_stance: np.ndarray,
    ) -> np.ndarray:
        desired = BodyState.from_vector(reference[0])
        return self.solver.solve(self.body(rpy, com, state), desired, feet_rel, in_stance)


def make_stance_solver(kind: str, mass: float, inertia: np.ndarray, config) -> MPCStance | SingleStepStance:
    """The stance solver ``kind`` (``STANCE_SOLVERS``) for a body of ``mass`` and ``inertia``;
    ``config`` is the controller's (friction, MPC horizon, step and state weights)."""
    params = RobotParams(mass=mass, body_inertia=inertia, friction=config.friction)
    return STANCE_SOLVERS.get(kind)(params, config)


# name -> builder(params, controller config)
STANCE_SOLVERS: Registry[Callable[..., StanceForces]] = Registry("stance solver")
STANCE_SOLVERS.register(
    "mpc",
    lambda params, config: MPCStance(
        params, config.horizon, config.mpc_dt, np.asarray(config.mpc_state_weights)
    ),
)
STANCE_SOLVERS.register("qp", lambda params, config: SingleStepStance(params))

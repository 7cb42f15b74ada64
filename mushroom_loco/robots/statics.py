"""Static stance torques: what the joints must push so the feet carry the body's weight.

Low PD gains such as the APEX study's kp 20 on the Go2 cannot hold the stand pose on their
own (the base sags ~0.1 m); a standing controller adds this feed-forward to the PD law, and
for a humanoid also a balance feedback (``balance_gains``).
"""

from __future__ import annotations

import mujoco
import numpy as np
import scipy.linalg

from mushroom_loco.robots.spec import RobotSpec


def stance_torques(model: mujoco.MjModel, data: mujoco.MjData, robot: RobotSpec) -> np.ndarray:
    """Joint torques (spec order) that balance gravity with the weight shared equally by the feet.

    Static equilibrium: τ = b(q) − Σ_i J_i(q)ᵀ f_i with f_i = (0, 0, m g / n_feet) at each foot
    site and b the bias forces (gravity at rest). Evaluated at the state in ``data``.
    """
    mujoco.mj_forward(model, data)
    weight = float(model.body_subtreemass[model.body(robot.base_body).id] * -model.opt.gravity[2])
    force = np.array([0.0, 0.0, weight / len(robot.feet)])
    jacp = np.zeros((3, model.nv))
    generalized = data.qfrc_bias.copy()
    for site in robot.feet:
        mujoco.mj_jacSite(model, data, jacp, None, model.site(site).id)
        generalized -= jacp.T @ force
    dofs = [int(model.joint(name).dofadr[0]) for name in robot.joint_names]
    return generalized[dofs]


def balance_gains(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    substeps: int = 1,
    position_weight: float = 1.0,
    velocity_weight: float = 0.01,
    action_weight: float = 1.0,
) -> np.ndarray:
    """Discrete LQR gains K (nu × 2nv) about the state in ``data``: ctrl = ctrl₀ − K [Δq, q̇].

    A humanoid on PD gains from reflected inertia (the G1's 10 Hz) tips about its ankles
    (one unstable mode, ~2.6 /s); this feedback on the PD targets is the smallest standing
    controller that holds it. Linearized with ``mjd_transitionFD`` at the current ctrl; with
    ``substeps`` > 1 the control is held over that many physics steps (zero-order hold:
    A ← Aⁿ, B ← (I + A + … + Aⁿ⁻¹) B).
    """
    nv = model.nv
    a = np.zeros((2 * nv, 2 * nv))
    b = np.zeros((2 * nv, model.nu))
    mujoco.mjd_transitionFD(model, data, 1e-6, True, a, b, None, None)
    a_held, b_held = np.eye(2 * nv), np.zeros_like(b)
    for _ in range(substeps):
        b_held = a @ b_held + b
        a_held = a @ a_held
    a, b = a_held, b_held
    q = np.diag(np.r_[np.full(nv, position_weight), np.full(nv, velocity_weight)])
    r = action_weight * np.eye(model.nu)
    p = scipy.linalg.solve_discrete_are(a, b, q, r)
    return np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)


class StandingController:
    """Holds a robot at its default pose on PD position actuators: targets at the default pose,
    the static stance feed-forward in ``qfrc_applied``, and optionally LQR balance feedback.

    ``model`` must carry PD position actuators (``PositionControl``); the constructor puts
    ``data`` in the default standing state. Call it every ``substeps`` physics steps.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        robot: RobotSpec,
        balance: bool = True,
        substeps: int = 1,
    ) -> None:
        data.qpos[:] = robot.default_qpos
        data.qvel[:] = 0.0
        self._dofs = [int(model.joint(name).dofadr[0]) for name in robot.joint_names]
        data.qfrc_applied[self._dofs] = stance_torques(model, data, robot)
        self.targets = np.asarray(robot.default_pose, dtype=float)
        data.ctrl[:] = self.targets
        mujoco.mj_forward(model, data)
        self._qpos0 = data.qpos.copy()
        self._gains = balance_gains(model, data, substeps) if balance else None
        self._dq = np.zeros(model.nv)

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """Set and return ``data.ctrl`` for the current state."""
        if self._gains is None:
            data.ctrl[:] = self.targets
        else:
            mujoco.mj_differentiatePos(model, self._dq, 1.0, self._qpos0, data.qpos)
            data.ctrl[:] = self.targets - self._gains @ np.concatenate([self._dq, data.qvel])
        return data.ctrl

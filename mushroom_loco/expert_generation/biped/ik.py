"""Whole-body inverse kinematics of the G1 on its MuJoCo model, one frame at a time.

The pelvis height and orientation, the waist and the arms are set by the caller; the IK moves
the pelvis x, y and the 12 leg joints (14 unknowns) to put the whole-body CoM x, y (2 equations)
and both sole sites' positions and orientations (12) on their targets: a square problem solved by
damped Gauss-Newton (Levenberg-Marquardt: a step that does not lower the error is refused and
the damping raised) with MuJoCo's Jacobians, warm-started from the previous frame, leg joints
clipped to their ranges after every step. An unreachable target leaves a residual, reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from mushroom_loco.robots.g1.spec import G1, LEG_JOINTS, SIDES

FOOT_SITES = tuple(f"{side}_foot_site" for side in SIDES)
MAX_STEP = 0.2  # rad (or m) per Gauss-Newton step: keeps a step inside the linear regime


@dataclass(frozen=True)
class IKResidual:
    """Largest remaining error of one solve: foot position (m), foot orientation (rad), CoM x, y (m)."""

    foot_position: float
    foot_orientation: float
    com: float
    iterations: int
    clipped: bool


def yaw_matrix(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_error(target: np.ndarray, current: np.ndarray) -> np.ndarray:
    """World-frame rotation vector that turns ``current`` into ``target`` (3x3 matrices)."""
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, (target @ current.T).ravel())
    vel = np.empty(3)
    mujoco.mju_quat2Vel(vel, quat, 1.0)
    return vel


class WholeBodyIK:
    """Damped Gauss-Newton on (pelvis x, y, leg joints) for CoM xy and both feet's poses."""

    def __init__(self, model: mujoco.MjModel, damping: float = 1e-4) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        self.damping = damping
        self.pelvis = model.body(G1.base_body).id
        self.sites = [model.site(name).id for name in FOOT_SITES]
        leg = [f"{side}_{j}_joint" for side in SIDES for j in LEG_JOINTS]
        self.leg_qpos = np.array([model.joint(n).qposadr[0] for n in leg])
        self.leg_dof = np.array([model.joint(n).dofadr[0] for n in leg])
        self.cols = np.concatenate([[0, 1], self.leg_dof])  # free-joint x, y are dofs 0 and 1
        self.lower = model.jnt_range[[model.joint(n).id for n in leg], 0]
        self.upper = model.jnt_range[[model.joint(n).id for n in leg], 1]
        self._jacp = np.zeros((3, model.nv))
        self._jacr = np.zeros((3, model.nv))

    def _errors(self, com_xy: np.ndarray, feet_pos: np.ndarray, feet_rot: np.ndarray) -> np.ndarray:
        d = self.data
        err = [com_xy - d.subtree_com[self.pelvis, :2]]
        for k, site in enumerate(self.sites):
            err.append(feet_pos[k] - d.site_xpos[site])
            err.append(rotation_error(feet_rot[k], d.site_xmat[site].reshape(3, 3)))
        return np.concatenate(err)

    def _jacobian(self) -> np.ndarray:
        m, d = self.model, self.data
        rows = []
        mujoco.mj_jacSubtreeCom(m, d, self._jacp, self.pelvis)
        rows.append(self._jacp[:2, self.cols].copy())
        for site in self.sites:
            mujoco.mj_jacSite(m, d, self._jacp, self._jacr, site)
            rows += [self._jacp[:, self.cols].copy(), self._jacr[:, self.cols].copy()]
        return np.vstack(rows)

    def _forward(self, qpos: np.ndarray) -> None:
        self.data.qpos[:] = qpos
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_comPos(self.model, self.data)

    def solve(
        self,
        qpos: np.ndarray,
        com_xy: np.ndarray,
        feet_pos: np.ndarray,
        feet_yaw: np.ndarray,
        tol: float = 1e-7,
        max_iter: int = 30,
    ) -> tuple[np.ndarray, IKResidual]:
        """Solve from ``qpos`` (its pelvis z, orientation, waist and arms are kept) and return the new
        qpos and the residual. feet_pos (2, 3) are sole-site targets, feet_yaw (2,) their headings."""
        q = np.array(qpos, dtype=np.float64)
        feet_rot = np.stack([yaw_matrix(y) for y in feet_yaw])
        clipped = False
        damping = self.damping
        self._forward(q)
        err = self._errors(com_xy, feet_pos, feet_rot)
        cost = float(err @ err)
        it = 0
        while it < max_iter and np.max(np.abs(err)) >= tol:
            it += 1
            J = self._jacobian()
            step = np.linalg.solve(J.T @ J + damping * np.eye(J.shape[1]), J.T @ err)
            step *= min(1.0, MAX_STEP / np.max(np.abs(step)))
            trial = q.copy()
            trial[:2] += step[:2]
            legs = trial[self.leg_qpos] + step[2:]
            trial[self.leg_qpos] = np.clip(legs, self.lower, self.upper)
            self._forward(trial)
            trial_err = self._errors(com_xy, feet_pos, feet_rot)
            trial_cost = float(trial_err @ trial_err)
            if trial_cost < cost:  # Levenberg-Marquardt: accept and trust the model more
                q, err, cost = trial, trial_err, trial_cost
                clipped = clipped or bool(np.any(trial[self.leg_qpos] != legs))
                damping = max(self.damping, damping / 10.0)
            else:  # reject, damp harder; the data hold the trial, so restore q's kinematics
                damping *= 10.0
                self._forward(q)
                if damping > 1e6:
                    break
        e = err
        residual = IKResidual(
            foot_position=float(max(np.linalg.norm(e[2:5]), np.linalg.norm(e[8:11]))),
            foot_orientation=float(max(np.linalg.norm(e[5:8]), np.linalg.norm(e[11:14]))),
            com=float(np.linalg.norm(e[:2])),
            iterations=it,
            clipped=clipped,
        )
        return q, residual

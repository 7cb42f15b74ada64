"""Dynamic feasibility of a kinematic reference by inverse dynamics: can the G1's motors and the
ground, pushing only inside friction cones, produce this motion?

For every row, ``mj_inverse`` (constraints off) gives the generalized force the motion needs,
``M q̈ + c``. The ground can supply it only through the sole points of the feet in contact (the
clip's stance flags, and only while the point is within ``CONTACT_HEIGHT`` of the ground), each
force a non-negative combination of the edges of a linearized friction cone (a pyramid of
``N_EDGES`` edges, friction ``μ``). One bounded least squares (``scipy.optimize.nnls``) picks the
edge weights that reproduce the free joint's six rows (weighted ``BASE_WEIGHT``: the unactuated
base must be matched first) while keeping the joint torques small relative to their limits. What
remains unexplained at the base is the clip's **infeasible wrench** (a floating robot needs its
whole weight from nowhere); the joint torques that remain are compared with the motors' limits.
The cones are met by construction, so the **cone margin** is reported as the friction each frame
uses, ‖f_t‖ / f_n of its stance feet, against μ.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from scipy.optimize import nnls

from mushroom_loco.datasets import TrajectoryDataset
from mushroom_loco.robots.g1.spec import G1

from .checks import SOLE_GEOMS, _inverse_model, derivatives

FRICTION = 0.6  # the G1 soles' sliding friction in g1.xml (the floor's 0.8 yields to their priority)
N_EDGES = 8  # edges of each point's friction pyramid
CONTACT_HEIGHT = 0.02  # m: a sole point higher than this above the ground pushes on nothing
BASE_WEIGHT = 100.0  # the free joint's rows against the torque regularization (1 per limit)
GRAVITY = 9.81


@dataclass(frozen=True)
class FeasibilityReport:
    """Numbers of one clip; ``feasible`` when no frame needs a base wrench beyond the tolerances
    nor a torque beyond its motor's limit."""

    max_torque_ratio: float  # max over frames and joints of |τ| / τ_limit
    worst_joint: str
    frames_over_limit: float  # fraction of frames with a joint beyond its limit
    max_base_force: float  # N, the largest unexplained force at the free joint
    max_base_torque: float  # N·m, the largest unexplained moment
    max_friction_used: float  # max over frames of the stance forces' ‖f_t‖ / f_n (≤ μ)
    weight: float  # N, the robot's weight (for scale)
    torque_ratio: np.ndarray  # (T, n_joints)
    base_force: np.ndarray  # (T,)
    base_torque: np.ndarray  # (T,)
    feasible: bool


class InfeasibleReference(ValueError):
    """A clip the robot cannot execute: names the frames and what they would need."""


def _cone_edges(mu: float, n_edges: int) -> np.ndarray:
    angles = 2 * np.pi * np.arange(n_edges) / n_edges
    edges = np.stack([mu * np.cos(angles), mu * np.sin(angles), np.ones(n_edges)], axis=1)
    return edges / np.linalg.norm(edges, axis=1, keepdims=True)


def _sole_points(model: mujoco.MjModel, data: mujoco.MjData, foot: int) -> list[tuple[np.ndarray, int]]:
    """(world point at the capsule's bottom, body id) for both ends of a foot's two sole capsules."""
    out = []
    for name in SOLE_GEOMS[foot]:
        g = model.geom(name).id
        axis = data.geom_xmat[g].reshape(3, 3)[:, 2] * model.geom_size[g, 1]
        bottom = np.array([0.0, 0.0, model.geom_size[g, 0]])
        for end in (data.geom_xpos[g] + axis, data.geom_xpos[g] - axis):
            out.append((end - bottom, int(model.geom_bodyid[g])))
    return out


def dynamic_feasibility(
    clip: TrajectoryDataset,
    mu: float = FRICTION,
    force_tolerance: float = 0.05,
    torque_tolerance: float = 5.0,
) -> FeasibilityReport:
    """Inverse-dynamics feasibility of a G1 clip with stance flags (``contacts``). Feasible: every
    frame's unexplained base force within ``force_tolerance`` of the weight, its moment within
    ``torque_tolerance`` N·m, every joint torque within its limit."""
    if clip.robot != G1.name:
        raise ValueError(f"dynamic_feasibility checks G1 clips, got one for {clip.robot!r}")
    if clip.contacts is None:
        raise ValueError("the clip has no stance flags ('contacts'): the check needs them")
    if not mu > 0:
        raise ValueError(f"expected a friction coefficient mu > 0, got {mu}")
    model = _inverse_model()
    data = mujoco.MjData(model)
    limits = np.asarray(G1.torque_limits, dtype=float)
    joint_dofs = np.array([model.jnt_dofadr[model.joint(name).id] for name in G1.joint_names])
    weight = float(np.sum(model.body_mass) * GRAVITY)
    edges = _cone_edges(mu, N_EDGES)
    n = len(clip)
    ratio = np.zeros((n, len(limits)))
    base_force, base_torque, friction_used = np.zeros(n), np.zeros(n), np.zeros(n)
    jacp = np.zeros((3, model.nv))
    for part in clip.trajectory_slices():
        qvel, qacc = derivatives(clip.qpos[part], clip.frequency)
        for k, t in enumerate(range(part.start, part.stop)):
            data.qpos[:], data.qvel[:], data.qacc[:] = clip.qpos[t], qvel[k], qacc[k]
            mujoco.mj_inverse(model, data)
            needed = data.qfrc_inverse.copy()
            columns = []  # generalized force of each cone edge at each stance point
            for foot in np.flatnonzero(clip.contacts[t]):
                for point, body in _sole_points(model, data, foot):
                    if point[2] > CONTACT_HEIGHT:
                        continue
                    mujoco.mj_jac(model, data, jacp, None, point, body)
                    columns.append(jacp.T @ edges.T)
            joints = needed[joint_dofs]
            if columns:
                forces = np.concatenate(columns, axis=1)  # (nv, n_points · N_EDGES)
                rows = np.concatenate([BASE_WEIGHT * forces[:6], forces[joint_dofs] / limits[:, None]])
                target = np.concatenate([BASE_WEIGHT * needed[:6], joints / limits])
                weights, _ = nnls(rows, target, maxiter=50 * rows.shape[1])
                supplied = forces @ weights
                points = weights.reshape(-1, N_EDGES) @ edges  # (n_points, 3) world forces
                normal = points[:, 2].sum()
                tangent = np.linalg.norm(points[:, :2].sum(0))
                friction_used[t] = tangent / normal if normal > 1e-9 else 0.0
            else:
                supplied = np.zeros(model.nv)
            residual = needed - supplied
            base_force[t] = np.linalg.norm(residual[:3])
            base_torque[t] = np.linalg.norm(residual[3:6])
            ratio[t] = np.abs(residual[joint_dofs]) / limits
    over = ratio.max(axis=1) > 1.0
    worst = int(np.argmax(ratio.max(axis=0)))
    feasible = bool(
        not over.any()
        and base_force.max() <= force_tolerance * weight
        and base_torque.max() <= torque_tolerance
    )
    return FeasibilityReport(
        max_torque_ratio=float(ratio.max()),
        worst_joint=G1.joint_names[worst],
        frames_over_limit=float(over.mean()),
        max_base_force=float(base_force.max()),
        max_base_torque=float(base_torque.max()),
        max_friction_used=float(friction_used.max()),
        weight=weight,
        torque_ratio=ratio,
        base_force=base_force,
        base_torque=base_torque,
        feasible=feasible,
    )


def require_feasible(clip: TrajectoryDataset, name: str = "the clip", **tolerances) -> FeasibilityReport:
    """``dynamic_feasibility``, raising ``InfeasibleReference`` naming the frames that fail."""
    report = dynamic_feasibility(clip, **tolerances)
    if not report.feasible:
        force_tolerance = tolerances.get("force_tolerance", 0.05) * report.weight
        bad = np.flatnonzero(
            (report.torque_ratio.max(axis=1) > 1.0)
            | (report.base_force > force_tolerance)
            | (report.base_torque > tolerances.get("torque_tolerance", 5.0))
        )
        raise InfeasibleReference(
            f"{name} is not dynamically feasible in {len(bad)} of {len(clip)} frames "
            f"(first {bad[:5].tolist()}): it needs up to {report.max_base_force:.0f} N and "
            f"{report.max_base_torque:.1f} N·m at the base that no stance foot can push (weight "
            f"{report.weight:.0f} N), and {report.max_torque_ratio:.2f}× the torque limit of "
            f"{report.worst_joint}"
        )
    return report

"""Walking references for the G1: footstep plan → ZMP reference → CoM by preview control →
swing feet → whole-body IK per frame (internal rate) → sampled TrajectoryDataset.

The cart-table model ignores the legs' and arms' own dynamics, so the multibody ZMP of the IK
motion misses the reference by a few mm to cm. ``zmp_iterations`` rounds of Kajita's correction
feed that miss back: preview control run on (reference - multibody ZMP) shifts the CoM plan and
the IK is solved again.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass

import numpy as np

from mushroom_loco.datasets import TrajectoryDataset
from mushroom_loco.datasets.format import FORMAT_VERSION
from mushroom_loco.datasets.importers.motion_math import central_velocity
from mushroom_loco.robots.g1.spec import G1
from mushroom_loco.rotations import yaw_quaternion

from . import arms as arm_poses
from .checks import derivatives, g1_model, multibody_zmp, site_positions
from .footsteps import WalkPlan, commanded_velocity, plan_footsteps, stance_flags, zmp_knots
from .ik import IKResidual, WholeBodyIK
from .lipm import preview_com, preview_gains
from .swing import feet_trajectories, interpolate_knots, min_jerk

GOAL_NAMES = ("lin_vel_x", "lin_vel_y", "ang_vel_z")
GENERATOR = "mushroom_loco.expert_generation.biped"


@dataclass(frozen=True)
class WalkResult:
    """The dataset plus what it was made from, at the dataset's rows (for the checks)."""

    dataset: TrajectoryDataset
    plan: WalkPlan
    com_target: np.ndarray  # (N, 2)
    feet_target: np.ndarray  # (N, 2, 3)
    feet_yaw: np.ndarray  # (N, 2)
    zmp_reference: np.ndarray  # (N, 2)
    residuals: list[IKResidual]  # one per internal frame
    com_height: float
    seconds: float  # wall-clock time of the generation


def internal_grid(plan: WalkPlan, rate: float, internal_rate: float) -> tuple[np.ndarray, int]:
    """Internal sample times and the stride that picks the output rows (every ``stride``-th)."""
    stride = max(1, int(round(internal_rate / rate)))
    n_out = int(np.floor(plan.duration * rate + 1e-9)) + 1
    t = np.arange((n_out - 1) * stride + 1) / (rate * stride)
    return t, stride


def _frame_qpos(plan: WalkPlan, pelvis_yaw: np.ndarray, arms: np.ndarray) -> np.ndarray:
    """qpos rows with everything the IK does not move: pelvis z and orientation, waist 0, arms; legs
    at the home pose as the first guess."""
    model = g1_model()
    q = np.tile(np.concatenate([[0.0, 0.0, plan.pelvis_height, 1, 0, 0, 0], G1.default_pose]), (len(arms), 1))
    q[:, 3:7] = np.stack([yaw_quaternion(y) for y in pelvis_yaw])
    q[:, arm_poses.qpos_indices(model, arm_poses.waist_names())] = 0.0
    q[:, arm_poses.qpos_indices(model, arm_poses.arm_names())] = arms
    return q


def _solve_frames(
    ik: WholeBodyIK, q: np.ndarray, com: np.ndarray, feet: np.ndarray, yaw: np.ndarray
) -> tuple[np.ndarray, list[IKResidual]]:
    out = q.copy()
    residuals = []
    legs = ik.leg_qpos
    warm = q[0].copy()
    for t in range(len(q)):
        guess = q[t].copy()
        guess[:2] = warm[:2] + (com[t] - com[t - 1] if t else 0.0)
        guess[legs] = warm[legs]
        out[t], res = ik.solve(guess, com[t], feet[t], yaw[t])
        residuals.append(res)
        warm = out[t]
    return out, residuals


def settle(com: np.ndarray, target: np.ndarray, t: np.ndarray, window: float) -> np.ndarray:
    """Blend the CoM plan onto ``target`` over the last ``window`` seconds (min-jerk weight), so the
    clip ends at rest on the feet's midpoint as it started. Preview control alone leaves a slow
    tail of ~1 cm; in the final double support the ZMP may move freely between the feet."""
    w = min_jerk((t - (t[-1] - window)) / window)[:, None]
    return com + w * (target - com)


def _mean_angle(a: np.ndarray) -> np.ndarray:
    return np.arctan2(np.sin(a).sum(axis=1), np.cos(a).sum(axis=1))


def generate(
    plan: WalkPlan,
    rate: float = 30.0,
    internal_rate: float = 120.0,
    zmp_iterations: int = 4,
    zmp_tolerance: float = 0.005,
) -> WalkResult:
    """Generate ``plan`` sampled at ``rate`` Hz (computed at the nearest multiple of it to
    ``internal_rate``), with the data the checks need. Up to ``zmp_iterations`` multibody ZMP
    corrections are made, fewer once the multibody ZMP is within ``zmp_tolerance`` (m) of the
    reference everywhere."""
    if not (np.isfinite(rate) and rate > 0):
        raise ValueError(f"rate: must be a positive number of Hz, got {rate!r}")
    start = time.perf_counter()
    model = g1_model()
    ik = WholeBodyIK(model)
    t, stride = internal_grid(plan, rate, internal_rate)
    hz = rate * stride
    steps = plan_footsteps(plan)
    feet, feet_yaw = feet_trajectories(steps, t)
    feet_yaw_unwrapped = np.unwrap(feet_yaw, axis=0)
    pelvis_yaw = _mean_angle(feet_yaw_unwrapped)
    pelvis_yaw = np.unwrap(pelvis_yaw)
    zmp_ref = interpolate_knots(*zmp_knots(steps), t)

    # CoM height of the standing pose (arms included) sets the pendulum length.
    arms0 = arm_poses.box_pose() if plan.arms == "box" else arm_poses.home_arms()
    q0 = _frame_qpos(plan, pelvis_yaw[:1], arms0[None, :])[0]
    q0, _ = ik.solve(q0, zmp_ref[0], feet[0], feet_yaw[0])
    com_height = float(ik.data.subtree_com[ik.pelvis, 2])
    gains = preview_gains(1.0 / hz, com_height)
    com_states, _ = preview_com(zmp_ref, gains)
    window = 0.5 * plan.stand_duration
    com = settle(com_states[:, 0], zmp_ref[-1], t, window)

    if plan.arms == "box":
        arms = np.tile(arm_poses.box_pose(), (len(t), 1))
    else:
        heading = np.stack([np.cos(pelvis_yaw), np.sin(pelvis_yaw)], axis=1)
        ahead = np.einsum("tfk,tk->tf", feet[:, :, :2] - com[:, None, :], heading)
        arms = arm_poses.swing_arms(ahead)
    base = _frame_qpos(plan, pelvis_yaw, arms)
    base[0] = q0
    qpos, residuals = _solve_frames(ik, base, com, feet, feet_yaw)
    rounds = 0
    for rounds in range(1, zmp_iterations + 1):  # noqa: B007 (rounds is reported)
        qvel, qacc = derivatives(qpos, hz)
        miss = zmp_ref - multibody_zmp(qpos, qvel, qacc)
        if np.max(np.abs(miss)) < zmp_tolerance:
            rounds -= 1
            break
        correction, _ = preview_com(miss - miss[0], gains)
        com = settle(com + correction[:, 0], zmp_ref[-1], t, window)
        qpos, residuals = _solve_frames(ik, qpos, com, feet, feet_yaw)

    rows = slice(None, None, stride)
    out_t = t[rows]
    qpos_out = np.ascontiguousarray(qpos[rows])
    split = np.array([0, len(qpos_out)], dtype=np.int64)
    ds = TrajectoryDataset(
        qpos=qpos_out,
        qvel=central_velocity(qpos_out, split, rate),
        split_points=split,
        metadata=_metadata(plan, rate, hz, rounds, com_height, residuals),
        goals=commanded_velocity(plan, out_t),
        feet_pos=site_positions(qpos_out),
        contacts=stance_flags(steps, out_t),
    )
    return WalkResult(
        dataset=ds,
        plan=plan,
        com_target=com[rows],
        feet_target=feet[rows],
        feet_yaw=feet_yaw[rows],
        zmp_reference=zmp_ref[rows],
        residuals=residuals,
        com_height=com_height,
        seconds=time.perf_counter() - start,
    )


def _metadata(
    plan: WalkPlan,
    rate: float,
    hz: float,
    zmp_iterations: int,
    com_height: float,
    residuals: list[IKResidual],
) -> dict:
    settings = asdict(plan)
    source = (
        f"{GENERATOR}: ZMP preview-control walk (LIPM z_c={com_height:.4f} m) + whole-body IK on g1.xml; "
        + ", ".join(f"{k}={v}" for k, v in settings.items())
    )
    return {
        "format_version": FORMAT_VERSION,
        "robot": G1.name,
        "joint_names": list(G1.joint_names),
        "frequency": float(rate),
        "source": source,
        "goal_names": list(GOAL_NAMES),
        "generator": {
            "name": GENERATOR,
            "plan": settings,
            "internal_rate": float(hz),
            "zmp_corrections": int(zmp_iterations),
            "com_height": com_height,
            "ik_max_foot_position": max(r.foot_position for r in residuals),
            "ik_max_foot_orientation": max(r.foot_orientation for r in residuals),
            "ik_max_com": max(r.com for r in residuals),
            "ik_clipped_frames": int(sum(r.clipped for r in residuals)),
        },
    }


def generate_walk(
    plan: WalkPlan,
    rate: float = 30.0,
    internal_rate: float = 120.0,
    zmp_iterations: int = 4,
    zmp_tolerance: float = 0.005,
) -> TrajectoryDataset:
    """The walk of ``plan`` as a TrajectoryDataset at ``rate`` Hz (see :func:`generate`)."""
    return generate(plan, rate, internal_rate, zmp_iterations, zmp_tolerance).dataset


__all__ = ["GOAL_NAMES", "WalkResult", "generate", "generate_walk", "internal_grid"]

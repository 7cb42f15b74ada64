"""Check numbers of one generated clip, as a flat dict (for the CLI, the README and the benchmark)."""

from __future__ import annotations

import numpy as np

from mushroom_loco.datasets.validation import validate, velocity_consistency
from mushroom_loco.robots.g1.spec import G1
from mushroom_loco.rotations import quat_to_rpy

from . import arms, checks
from .footsteps import WalkPlan
from .generator import WalkResult, generate


def loop_closure(result: WalkResult) -> dict[str, float]:
    """How well the clip loops: joint mismatch of its first and last rows, their speeds, and the
    base displacement and turn between them (what a looped clip adds per repetition)."""
    q, v = result.dataset.qpos, result.dataset.qvel
    yaw = np.unwrap(quat_to_rpy(q[:, 3:7])[:, 2])
    return {
        "loop_joint_mismatch_rad": float(np.max(np.abs(q[-1, 7:] - q[0, 7:]))),
        "end_speed_max": float(max(np.abs(v[0]).max(), np.abs(v[-1]).max())),
        "distance_m": float(np.linalg.norm(q[-1, :2] - q[0, :2])),
        "turn_rad": float(yaw[-1] - yaw[0]),
    }


def clip_report(name: str, plan: WalkPlan, rate: float = 30.0) -> tuple[dict, WalkResult]:
    """Generate ``plan``, validate it against the G1 and run every check."""
    result = generate(plan, rate=rate)
    ds = result.dataset
    validate(ds, G1, frequency=rate)
    zmp = checks.zmp_check(ds)
    slide = checks.foot_slide(ds)
    coll = checks.self_collision(ds)
    ik = checks.ik_error(ds, result.com_target, result.feet_target, result.feet_yaw)
    columns = arms.qpos_indices(checks.g1_model(), arms.arm_names())
    pose = arms.box_pose() if plan.arms == "box" else arms.home_arms()
    arm = checks.arm_pose_check(ds, pose, columns)
    walking = float(plan.n_steps * plan.step_duration)
    row = {
        "clip": name,
        "speed": plan.speed,
        "turn_rate": plan.turn_rate,
        "direction": plan.direction,
        "arms": plan.arms,
        "seconds": float((len(ds) - 1) / rate),
        "walking_seconds": walking,
        "rows": len(ds),
        "generation_s_per_motion_s": result.seconds / plan.duration,
        "zmp_max_violation_m": zmp.max_violation,
        "zmp_mean_distance_m": zmp.mean_distance,
        "slide_max_m": slide.max_displacement,
        "slide_max_speed": slide.max_speed,
        "self_min_distance_m": coll.min_distance,
        "self_closest_pair": "/".join(coll.pair),
        "ik_foot_position_m": ik.foot_position,
        "ik_foot_orientation_rad": ik.foot_orientation,
        "ik_com_m": ik.com,
        "ik_clipped_frames": ds.metadata["generator"]["ik_clipped_frames"],
        "zmp_corrections": ds.metadata["generator"]["zmp_corrections"],
        "arm_max_deviation_rad": arm.max_joint_deviation,
        "hand_forward_m": [arm.min_hand_forward, arm.max_hand_forward],
        "velocity_consistency": max(velocity_consistency(ds).values()),
        **loop_closure(result),
    }
    return row, result


def markdown_table(rows: list[dict]) -> str:
    head = (
        "| clip | v (m/s) | wz (rad/s) | arms | s | rows | ZMP max viol. (m) | slide (m) "
        "| min self dist. (m) | IK foot pos / ori / CoM | loop joint mismatch (rad) | gen. s per s |"
    )
    lines = [head, "|" + "---|" * 12]
    for r in rows:
        lines.append(
            f"| `{r['clip']}` | {r['speed']:.2f} | {r['turn_rate']:.2f} | {r['arms']} | {r['seconds']:.1f} | "
            f"{r['rows']} | {r['zmp_max_violation_m']:+.4f} | {r['slide_max_m']:.1e} | "
            f"{r['self_min_distance_m']:.4f} ({r['self_closest_pair']}) | {r['ik_foot_position_m']:.1e} m / "
            f"{r['ik_foot_orientation_rad']:.1e} rad / {r['ik_com_m']:.1e} m | "
            f"{r['loop_joint_mismatch_rad']:.1e} | "
            f"{r['generation_s_per_motion_s']:.3f} |"
        )
    return "\n".join(lines)

"""The naming and leg layout every Unitree-style quadruped spec shares.

Legs FR, FL, RR, RL, each with hip (abduction), thigh and calf joints named
``{leg}_{joint}_joint``; foot site ``{leg}_foot_site`` and collision geom ``{leg}_foot`` on the
body ``{leg}_calf``. Per-joint numbers are given for one leg (hip, thigh, calf) and repeated for
the four; the hip offsets are mirrored by the leg's (front +, left +) signs.
"""

from __future__ import annotations

from pathlib import Path

from mushroom_loco.robots.spec import LegGeometry, RobotSpec

LEGS = ("FR", "FL", "RR", "RL")
LEG_JOINTS = ("hip", "thigh", "calf")
LEG_SIGNS = ((1, -1), (1, 1), (-1, -1), (-1, 1))  # (front +, left +) of FR, FL, RR, RL

Range = tuple[float, float]
PerLegJoint = tuple[float, float, float]  # hip, thigh, calf


def quadruped_spec(
    *,
    name: str,
    mjcf_path: Path,
    base_body: str,
    stand_pose: PerLegJoint,
    default_base_height: float,
    joint_ranges: tuple[Range, Range, Range],
    torque_limits: PerLegJoint,
    velocity_limits: PerLegJoint,
    kp: PerLegJoint,
    kd: PerLegJoint,
    position_force_limits: PerLegJoint,
    hip_offset: tuple[float, float],
    abduction_offset: float,
    thigh_length: float,
    calf_length: float,
    foot_radius: float,
    mass: float,
    rear_joint_ranges: tuple[Range, Range, Range] | None = None,
) -> RobotSpec:
    """The ``RobotSpec`` of a quadruped with the shared naming.

    stand_pose, torque_limits (N·m), velocity_limits (rad/s), kp (N·m/rad), kd (N·m·s/rad),
    position_force_limits (N·m): (hip, thigh, calf) of one leg, the same for all four;
    joint_ranges (rad): (hip, thigh, calf) ranges of the front legs, and of the rear legs unless
    ``rear_joint_ranges`` differ; hip_offset (m): |x|, |y| of the abduction joints in the base
    frame; abduction_offset (m): |y| from abduction to thigh joint; thigh_length, calf_length,
    foot_radius (m): see ``LegGeometry``; mass (kg).
    """
    rear = joint_ranges if rear_joint_ranges is None else rear_joint_ranges
    hx, hy = hip_offset
    return RobotSpec(
        name=name,
        mjcf_path=mjcf_path,
        base_body=base_body,
        joint_names=tuple(f"{leg}_{joint}_joint" for leg in LEGS for joint in LEG_JOINTS),
        default_pose=tuple(stand_pose) * len(LEGS),
        default_base_height=default_base_height,
        joint_ranges=tuple(r for leg in LEGS for r in (joint_ranges if leg.startswith("F") else rear)),
        torque_limits=tuple(torque_limits) * len(LEGS),
        velocity_limits=tuple(velocity_limits) * len(LEGS),
        kp=tuple(kp) * len(LEGS),
        kd=tuple(kd) * len(LEGS),
        position_force_limits=tuple(position_force_limits) * len(LEGS),
        feet=tuple(f"{leg}_foot_site" for leg in LEGS),
        foot_bodies=tuple(f"{leg}_calf" for leg in LEGS),
        foot_geoms=tuple(f"{leg}_foot" for leg in LEGS),
        legs=LegGeometry(
            hip_offsets=tuple((sx * hx, sy * hy, 0.0) for sx, sy in LEG_SIGNS),
            abduction_offsets=tuple(sy * abduction_offset for _, sy in LEG_SIGNS),
            thigh_length=thigh_length,
            calf_length=calf_length,
            foot_radius=foot_radius,
        ),
        mass=mass,
    )

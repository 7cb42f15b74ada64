"""Facts of the Unitree A1 (Unitree's URDF, MuJoCo Menagerie and pybullet_data agree).

Torque limit ±34 N·m and position gains (kp 100, force ±33.5 N·m) follow the thesis
(seed 002, section 4.3). The thesis's position actuator has no derivative term: the joint
damping of the model (1 N·m·s/rad abduction, 2 hip/knee) damps it, so ``kd`` is zero.
"""

from pathlib import Path

from mushroom_loco.robots.spec import LegGeometry, RobotSpec

LEGS = ("FR", "FL", "RR", "RL")
LEG_JOINTS = ("hip", "thigh", "calf")
LEG_SIGNS = ((1, -1), (1, 1), (-1, -1), (-1, 1))  # (front +, left +) of FR, FL, RR, RL

HIP_RANGE = (-0.802851, 0.802851)
THIGH_RANGE = (-1.0472, 4.18879)
CALF_RANGE = (-2.69653, -0.916298)
STAND_POSE = (0.0, 0.9, -1.8)

A1 = RobotSpec(
    name="a1",
    mjcf_path=Path(__file__).with_name("a1.xml"),
    base_body="trunk",
    joint_names=tuple(f"{leg}_{joint}_joint" for leg in LEGS for joint in LEG_JOINTS),
    default_pose=STAND_POSE * 4,
    default_base_height=0.27,
    joint_ranges=(HIP_RANGE, THIGH_RANGE, CALF_RANGE) * 4,
    torque_limits=(34.0,) * 12,
    velocity_limits=(21.0,) * 12,
    kp=(100.0,) * 12,
    kd=(0.0,) * 12,
    position_force_limits=(33.5,) * 12,
    feet=tuple(f"{leg}_foot_site" for leg in LEGS),
    foot_bodies=tuple(f"{leg}_calf" for leg in LEGS),
    foot_geoms=tuple(f"{leg}_foot" for leg in LEGS),
    legs=LegGeometry(
        hip_offsets=tuple((sx * 0.183, sy * 0.047, 0.0) for sx, sy in LEG_SIGNS),
        abduction_offsets=tuple(sy * 0.08505 for _, sy in LEG_SIGNS),
        thigh_length=0.2,
        calf_length=0.2,
        foot_radius=0.02,
    ),
    mass=12.45,
)

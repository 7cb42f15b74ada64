"""Facts of the Unitree Go2 (Unitree's URDF numbers; see robots/go2/go2.xml).

PD gains are the APEX study's (seed 000: kp 20, kd 0.5, 50 Hz policy on a 200 Hz simulation).
The calf motor has an extra ~1.917 reduction: 45.43 N·m and 15.70 rad/s, the others 23.7 N·m
and 30.1 rad/s. kp 20 alone lets the stand sag to ~0.19 m; see ``robots.statics``.
"""

from pathlib import Path

from mushroom_loco.robots.spec import LegGeometry, RobotSpec

LEGS = ("FR", "FL", "RR", "RL")
LEG_JOINTS = ("hip", "thigh", "calf")
LEG_SIGNS = ((1, -1), (1, 1), (-1, -1), (-1, 1))  # (front +, left +) of FR, FL, RR, RL

HIP_RANGE = (-1.0472, 1.0472)
FRONT_THIGH_RANGE = (-1.5708, 3.4907)
REAR_THIGH_RANGE = (-0.5236, 4.5379)
CALF_RANGE = (-2.7227, -0.83776)
STAND_POSE = (0.0, 0.9, -1.8)
TORQUES = (23.7, 23.7, 45.43)
SPEEDS = (30.1, 30.1, 15.70)


def _leg_ranges(leg: str) -> tuple[tuple[float, float], ...]:
    thigh = FRONT_THIGH_RANGE if leg.startswith("F") else REAR_THIGH_RANGE
    return (HIP_RANGE, thigh, CALF_RANGE)


GO2 = RobotSpec(
    name="go2",
    mjcf_path=Path(__file__).with_name("go2.xml"),
    base_body="base",
    joint_names=tuple(f"{leg}_{joint}_joint" for leg in LEGS for joint in LEG_JOINTS),
    default_pose=STAND_POSE * 4,
    default_base_height=0.287,
    joint_ranges=tuple(r for leg in LEGS for r in _leg_ranges(leg)),
    torque_limits=TORQUES * 4,
    velocity_limits=SPEEDS * 4,
    kp=(20.0,) * 12,
    kd=(0.5,) * 12,
    position_force_limits=TORQUES * 4,
    feet=tuple(f"{leg}_foot_site" for leg in LEGS),
    foot_bodies=tuple(f"{leg}_calf" for leg in LEGS),
    foot_geoms=tuple(f"{leg}_foot" for leg in LEGS),
    legs=LegGeometry(
        hip_offsets=tuple((sx * 0.1934, sy * 0.0465, 0.0) for sx, sy in LEG_SIGNS),
        abduction_offsets=tuple(sy * 0.0955 for _, sy in LEG_SIGNS),
        thigh_length=0.213,
        calf_length=0.213,
        foot_radius=0.022,
    ),
    mass=15.21,
)

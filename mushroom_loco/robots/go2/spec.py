"""Facts of the Unitree Go2 (Unitree's URDF numbers; see robots/go2/go2.xml).

PD gains are the APEX study's (kp 20, kd 0.5, 50 Hz policy on a 200 Hz simulation).
The calf motor has an extra ~1.917 reduction: 45.43 N·m and 15.70 rad/s, the others 23.7 N·m
and 30.1 rad/s. kp 20 alone lets the stand sag to ~0.19 m; see ``robots.statics``.
"""

from pathlib import Path

from mushroom_loco.robots.quadruped import quadruped_spec

HIP_RANGE = (-1.0472, 1.0472)
FRONT_THIGH_RANGE = (-1.5708, 3.4907)
REAR_THIGH_RANGE = (-0.5236, 4.5379)
CALF_RANGE = (-2.7227, -0.83776)
TORQUES = (23.7, 23.7, 45.43)
SPEEDS = (30.1, 30.1, 15.70)

GO2 = quadruped_spec(
    name="go2",
    mjcf_path=Path(__file__).with_name("go2.xml"),
    base_body="base",
    stand_pose=(0.0, 0.9, -1.8),
    default_base_height=0.287,
    joint_ranges=(HIP_RANGE, FRONT_THIGH_RANGE, CALF_RANGE),
    rear_joint_ranges=(HIP_RANGE, REAR_THIGH_RANGE, CALF_RANGE),
    torque_limits=TORQUES,
    velocity_limits=SPEEDS,
    kp=(20.0,) * 3,
    kd=(0.5,) * 3,
    position_force_limits=TORQUES,
    hip_offset=(0.1934, 0.0465),
    abduction_offset=0.0955,
    thigh_length=0.213,
    calf_length=0.213,
    foot_radius=0.022,
    mass=15.21,
)

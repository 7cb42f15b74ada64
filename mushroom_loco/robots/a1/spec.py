"""Facts of the Unitree A1 (Unitree's URDF, MuJoCo Menagerie and pybullet_data agree).

Torque limit ±34 N·m and position gains (kp 100, force ±33.5 N·m) follow the thesis
(section 4.3). The thesis's position actuator has no derivative term: the joint
damping of the model (1 N·m·s/rad abduction, 2 hip/knee) damps it, so ``kd`` is zero.
"""

from pathlib import Path

from mushroom_loco.robots.quadruped import quadruped_spec

HIP_RANGE = (-0.802851, 0.802851)
THIGH_RANGE = (-1.0472, 4.18879)
CALF_RANGE = (-2.69653, -0.916298)

A1 = quadruped_spec(
    name="a1",
    mjcf_path=Path(__file__).with_name("a1.xml"),
    base_body="trunk",
    stand_pose=(0.0, 0.9, -1.8),
    default_base_height=0.27,
    joint_ranges=(HIP_RANGE, THIGH_RANGE, CALF_RANGE),
    torque_limits=(34.0,) * 3,
    velocity_limits=(21.0,) * 3,
    kp=(100.0,) * 3,
    kd=(0.0,) * 3,
    position_force_limits=(33.5,) * 3,
    hip_offset=(0.183, 0.047),
    abduction_offset=0.08505,
    thigh_length=0.2,
    calf_length=0.2,
    foot_radius=0.02,
    mass=12.45,
)

"""Facts of the Unitree G1 humanoid, 29 DoF, rev 1.0 (see robots/g1/g1.xml).

Masses, joint ranges, motor classes (peak torque, speed, reflected rotor inertia) and the
home pose follow Unitree's published G1 numbers. Link offsets are those of Unitree's public
29-DoF URDF (``g1_29dof_rev_1_0``); they are kept here as named constants so the MJCF and
the kinematics test read the same numbers.

PD gains derive from the armature (reflected inertia) for a 10 Hz natural frequency and a
damping ratio of 2: ``kp = a·ω²``, ``kd = 2·ζ·a·ω`` with ``ω = 2π·10``. These gains are soft:
the two ankles together give 57 N·m/rad of pitch stiffness while gravity tips the body about
them with m·g·h ≈ 33.3 · 9.81 · 0.64 ≈ 210 N·m/rad. A PD stand with constant targets (even with
the static stance feed-forward of ``robots.statics``) is therefore unstable in the sagittal
plane (linearized divergence rate ≈ 2.6 /s: the robot tips over within ~1.5 s); standing needs
a balance feedback on top, as a policy provides (tests/test_g1_model.py uses a small LQR).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import pi
from pathlib import Path

from mushroom_loco.robots.spec import RobotSpec

SIDES = ("left", "right")
LEG_JOINTS = ("hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll")
WAIST_JOINTS = ("waist_yaw", "waist_roll", "waist_pitch")
ARM_JOINTS = (
    "shoulder_pitch",
    "shoulder_roll",
    "shoulder_yaw",
    "elbow",
    "wrist_roll",
    "wrist_pitch",
    "wrist_yaw",
)


@dataclass(frozen=True)
class Motor:
    """One motor class: peak torque (N·m), peak speed (rad/s), reflected inertia (kg·m²)."""

    torque: float
    speed: float
    armature: float


# The "2x5020" class is two 5020 motors driving one joint through a parallel linkage
# (ankles, waist roll/pitch); its speed is not published separately, the 5020's is used.
MOTORS = {
    "7520-14": Motor(88.0, 32.0, 0.010178),
    "7520-22": Motor(139.0, 20.0, 0.025102),
    "2x5020": Motor(50.0, 37.0, 0.007219),
    "5020": Motor(25.0, 37.0, 0.003610),
    "4010": Motor(5.0, 22.0, 0.00425),
}

JOINT_MOTOR = {
    "hip_pitch": "7520-14",
    "hip_roll": "7520-22",
    "hip_yaw": "7520-14",
    "knee": "7520-22",
    "ankle_pitch": "2x5020",
    "ankle_roll": "2x5020",
    "waist_yaw": "7520-14",
    "waist_roll": "2x5020",
    "waist_pitch": "2x5020",
    "shoulder_pitch": "5020",
    "shoulder_roll": "5020",
    "shoulder_yaw": "5020",
    "elbow": "5020",
    "wrist_roll": "5020",
    "wrist_pitch": "4010",
    "wrist_yaw": "4010",
}

# Joint ranges (rad) of the left side and the waist; the right side mirrors the roll joints
# (hip_roll, shoulder_roll): right range = (-high, -low). All other ranges are symmetric.
RANGES = {
    "hip_pitch": (-2.5307, 2.8798),
    "hip_roll": (-0.5236, 2.9671),
    "hip_yaw": (-2.7576, 2.7576),
    "knee": (-0.0873, 2.8798),
    "ankle_pitch": (-0.8727, 0.5236),
    "ankle_roll": (-0.2618, 0.2618),
    "waist_yaw": (-2.618, 2.618),
    "waist_roll": (-0.52, 0.52),
    "waist_pitch": (-0.52, 0.52),
    "shoulder_pitch": (-3.0892, 2.6704),
    "shoulder_roll": (-1.5882, 2.2515),
    "shoulder_yaw": (-2.618, 2.618),
    "elbow": (-1.0472, 2.0944),
    "wrist_roll": (-1.9722, 1.9722),
    "wrist_pitch": (-1.6144, 1.6144),
    "wrist_yaw": (-1.6144, 1.6144),
}
MIRRORED_RANGES = ("hip_roll", "shoulder_roll")

# Home pose (rad); shoulder_roll is +0.2 on the left and -0.2 on the right (arms slightly out).
HOME = {
    "hip_pitch": -0.1,
    "knee": 0.3,
    "ankle_pitch": -0.2,
    "shoulder_pitch": 0.2,
    "shoulder_roll": 0.2,
    "elbow": 1.28,
}

NATURAL_FREQUENCY = 2.0 * pi * 10.0  # rad/s
DAMPING_RATIO = 2.0

# --- link geometry (m, rad), left side; the right side negates y and rotations about x ------
# Body offsets in the parent body's frame, from Unitree's 29-DoF URDF (rev 1.0).
PELVIS_TO_HIP_PITCH = (0.0, 0.064452, -0.1027)
HIP_PITCH_TO_HIP_ROLL = (0.0, 0.052, -0.030465)
HIP_ROLL_TO_HIP_YAW = (0.025001, 0.0, -0.12412)
HIP_YAW_TO_KNEE = (-0.078273, 0.0021489, -0.17734)
KNEE_TO_ANKLE_PITCH = (0.0, -9.4445e-05, -0.30001)
ANKLE_PITCH_TO_ANKLE_ROLL = (0.0, 0.0, -0.017558)
# The hip_roll link frame is pitched by -HIP_TILT about y (the thigh's yaw axis leans 10°
# forward); the knee frame pitches back by +HIP_TILT, so the straight leg hangs vertically.
HIP_TILT = 0.1749

PELVIS_TO_WAIST_YAW = (0.0, 0.0, 0.0)
WAIST_YAW_TO_WAIST_ROLL = (-0.0039635, 0.0, 0.044)
WAIST_ROLL_TO_TORSO = (0.0, 0.0, 0.0)

TORSO_TO_SHOULDER_PITCH = (0.0039563, 0.10022, 0.24778)
SHOULDER_PITCH_TO_SHOULDER_ROLL = (0.0, 0.038, -0.013831)
SHOULDER_ROLL_TO_SHOULDER_YAW = (0.0, 0.00624, -0.1032)
SHOULDER_YAW_TO_ELBOW = (0.015783, 0.0, -0.080518)
ELBOW_TO_WRIST_ROLL = (0.1, 0.00188791, -0.01)
WRIST_ROLL_TO_WRIST_PITCH = (0.038, 0.0, 0.0)
WRIST_PITCH_TO_WRIST_YAW = (0.046, 0.0, 0.0)
# The shoulder_pitch link frame is rolled by +SHOULDER_TILT about x (left; right: negative),
# the shoulder_roll frame rolls back by the same angle (URDF: 0.27931 / -0.27925; one value here).
SHOULDER_TILT = 0.27925

# Sites and foot sole (our choices, in the frame of the body that carries them).
# Sole: two capsules per foot running heel to toe, bottom of the sole SOLE_Z below the
# ankle_roll origin; the foot site is the centre of the sole.
FOOT_HEEL_X = -0.05
FOOT_TOE_X = 0.12
FOOT_HALF_WIDTH = 0.026  # capsule axes at y = ±FOOT_HALF_WIDTH
FOOT_RADIUS = 0.01
SOLE_Z = -0.035
ANKLE_ROLL_TO_FOOT_SITE = (0.035, 0.0, SOLE_Z)
WRIST_YAW_TO_WRIST_SITE = (0.0, 0.0, 0.0)  # wrist centre (origin of the wrist_yaw link)
WRIST_YAW_TO_HAND_SITE = (0.08, 0.0, 0.0)  # middle of the rubber hand

# Pelvis z at which the soles just touch the floor in the home pose (from the kinematics above).
HOME_BASE_HEIGHT = 0.7842


def _mirror(side: str, name: str, value: tuple[float, float]) -> tuple[float, float]:
    if side == "right" and name in MIRRORED_RANGES:
        return (-value[1], -value[0])
    return value


def _home(side: str, name: str) -> float:
    value = HOME.get(name, 0.0)
    return -value if side == "right" and name == "shoulder_roll" else value


# Spec order: left leg, right leg, waist, left arm, right arm; entries are (side, joint).
JOINTS = (
    tuple((side, j) for side in SIDES for j in LEG_JOINTS)
    + tuple(("", j) for j in WAIST_JOINTS)
    + tuple((side, j) for side in SIDES for j in ARM_JOINTS)
)
JOINT_NAMES = tuple(f"{side}_{j}_joint" if side else f"{j}_joint" for side, j in JOINTS)
_MOTORS = tuple(MOTORS[JOINT_MOTOR[j]] for _, j in JOINTS)
ARMATURE = tuple(m.armature for m in _MOTORS)
TORQUE_LIMITS = tuple(m.torque for m in _MOTORS)
KP = tuple(a * NATURAL_FREQUENCY**2 for a in ARMATURE)
KD = tuple(2.0 * DAMPING_RATIO * a * NATURAL_FREQUENCY for a in ARMATURE)

G1 = RobotSpec(
    name="g1",
    mjcf_path=Path(__file__).with_name("g1.xml"),
    base_body="pelvis",
    joint_names=JOINT_NAMES,
    default_pose=tuple(_home(side, j) for side, j in JOINTS),
    default_base_height=HOME_BASE_HEIGHT,
    joint_ranges=tuple(_mirror(side, j, RANGES[j]) for side, j in JOINTS),
    torque_limits=TORQUE_LIMITS,
    velocity_limits=tuple(m.speed for m in _MOTORS),
    kp=KP,
    kd=KD,
    position_force_limits=TORQUE_LIMITS,
    feet=("left_foot_site", "right_foot_site"),
    foot_bodies=("left_ankle_roll_link", "right_ankle_roll_link"),
    # Each sole is two capsules, <side>_foot (outer edge) and <side>_foot_inner; the spec
    # names the outer one. Both touch the floor whenever the foot is flat.
    foot_geoms=("left_foot", "right_foot"),
    mass=33.3,
    hand_bodies=("left_wrist_yaw_link", "right_wrist_yaw_link"),
    force_sites=("left_wrist_site", "right_wrist_site", "left_hand_site", "right_hand_site"),
    armature=ARMATURE,
)

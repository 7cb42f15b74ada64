"""Arm (and waist) joint targets: the fixed box-carrying pose, or a counter-swing with the legs.

The arms are not IK unknowns: their angles are fixed per frame before the leg IK, which then
accounts for their mass when it puts the whole-body CoM on the plan.
"""

from __future__ import annotations

import mujoco
import numpy as np

from mushroom_loco.robots.g1.spec import ARM_JOINTS, G1, SIDES, WAIST_JOINTS

# Box carry (left arm; the right mirrors roll and yaw): upper arms forward and slightly in,
# elbows bent so the forearms point forward about level, wrists straight. The hand sites end
# about 0.36 m in front of the pelvis and 0.17 m above it (belly height), 0.29 m apart.
BOX_POSE = {
    "shoulder_pitch": -0.5,
    "shoulder_roll": 0.0,
    "shoulder_yaw": 0.15,
    "elbow": 0.3,
    "wrist_roll": 0.0,
    "wrist_pitch": 0.0,
    "wrist_yaw": 0.0,
}
MIRRORED = ("shoulder_roll", "shoulder_yaw", "wrist_roll", "wrist_yaw")
# Swing: the home arm pose, shoulder pitch moved by SWING_GAIN rad per metre that the same-side foot
# is ahead of the CoM (heading frame), opposite to the leg: foot forward → arm back (pitch +).
SWING_GAIN = 1.5
SWING_LIMIT = 0.45  # rad, bound on the swing offset


def arm_names() -> tuple[str, ...]:
    return tuple(f"{side}_{j}_joint" for side in SIDES for j in ARM_JOINTS)


def waist_names() -> tuple[str, ...]:
    return tuple(f"{j}_joint" for j in WAIST_JOINTS)


def box_pose() -> np.ndarray:
    """Arm joint angles (14,) in spec order (left arm, right arm) of the box-carrying pose."""
    out = []
    for side in SIDES:
        for j in ARM_JOINTS:
            v = BOX_POSE[j]
            out.append(-v if side == "right" and j in MIRRORED else v)
    return np.array(out)


def home_arms() -> np.ndarray:
    """Arm joint angles (14,) of the spec's home pose."""
    index = {n: i for i, n in enumerate(G1.joint_names)}
    return np.array([G1.default_pose[index[n]] for n in arm_names()])


def swing_arms(foot_ahead: np.ndarray) -> np.ndarray:
    """Arm angles (T, 14) for feet ahead of the CoM by foot_ahead (T, 2) m (left, right)."""
    arms = np.tile(home_arms(), (len(foot_ahead), 1))
    pitch = [arm_names().index(f"{side}_shoulder_pitch_joint") for side in SIDES]
    arms[:, pitch] += np.clip(SWING_GAIN * foot_ahead, -SWING_LIMIT, SWING_LIMIT)
    return arms


def qpos_indices(model: mujoco.MjModel, names: tuple[str, ...]) -> np.ndarray:
    return np.array([model.joint(n).qposadr[0] for n in names])

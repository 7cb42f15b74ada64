"""Analytic kinematics of a 3-DoF quadruped leg from the robot spec's ``LegGeometry``.

Hip frame = base frame translated to the abduction joint. With q = (q0 abduction about x,
q1 thigh about y, q2 knee about y), the foot is
  p = R_x(q0) · ([0, l_y, 0] + R_y(q1) ([0, 0, −l1] + R_y(q2) [0, 0, −l2]))
i.e. x = −l1 sin q1 − l2 sin(q1 + q2), z_s = −l1 cos q1 − l2 cos(q1 + q2) in the leg plane,
then (y, z) = R(q0) (l_y, z_s).
"""

from __future__ import annotations

import numpy as np

from mushroom_loco.robots.spec import LegGeometry


def foot_position(legs: LegGeometry, leg: int, q: np.ndarray) -> np.ndarray:
    """Foot (sphere centre) in the base frame for leg index ``leg`` at joint angles q (3,)."""
    return np.asarray(legs.hip_offsets[leg]) + _foot_in_hip(legs, leg, q)


def _foot_in_hip(legs: LegGeometry, leg: int, q: np.ndarray) -> np.ndarray:
    l_y, l1, l2 = legs.abduction_offsets[leg], legs.thigh_length, legs.calf_length
    q0, q1, q2 = q
    x = -l1 * np.sin(q1) - l2 * np.sin(q1 + q2)
    z_s = -l1 * np.cos(q1) - l2 * np.cos(q1 + q2)
    c0, s0 = np.cos(q0), np.sin(q0)
    return np.array([x, l_y * c0 - z_s * s0, l_y * s0 + z_s * c0])


def foot_jacobian(legs: LegGeometry, leg: int, q: np.ndarray) -> np.ndarray:
    """d foot_position / d q (3, 3) in the base frame."""
    l_y, l1, l2 = legs.abduction_offsets[leg], legs.thigh_length, legs.calf_length
    q0, q1, q2 = q
    c0, s0 = np.cos(q0), np.sin(q0)
    z_s = -l1 * np.cos(q1) - l2 * np.cos(q1 + q2)
    dx_dq1 = -l1 * np.cos(q1) - l2 * np.cos(q1 + q2)
    dx_dq2 = -l2 * np.cos(q1 + q2)
    dz_dq1 = l1 * np.sin(q1) + l2 * np.sin(q1 + q2)
    dz_dq2 = l2 * np.sin(q1 + q2)
    return np.array(
        [
            [0.0, dx_dq1, dx_dq2],
            [-l_y * s0 - z_s * c0, -s0 * dz_dq1, -s0 * dz_dq2],
            [l_y * c0 - z_s * s0, c0 * dz_dq1, c0 * dz_dq2],
        ]
    )


def inverse_kinematics(legs: LegGeometry, leg: int, foot_base: np.ndarray) -> np.ndarray:
    """Joint angles (3,) that put the foot at ``foot_base`` (base frame), knee bent backwards
    (q2 < 0, the A1/Go2 convention); targets out of reach are pulled onto the workspace."""
    l_y, l1, l2 = legs.abduction_offsets[leg], legs.thigh_length, legs.calf_length
    x, y, z = np.asarray(foot_base) - np.asarray(legs.hip_offsets[leg])
    plane_sq = max(y * y + z * z - l_y * l_y, 1e-9)
    z_s = -np.sqrt(plane_sq)
    q0 = np.arctan2(z, y) - np.arctan2(z_s, l_y)
    reach_sq = np.clip(x * x + plane_sq, (l1 - l2) ** 2 + 1e-9, (l1 + l2) ** 2 - 1e-9)
    q2 = -np.arccos(np.clip((reach_sq - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0))
    a, b = l1 + l2 * np.cos(q2), l2 * np.sin(q2)
    q1 = np.arctan2(-x, -z_s) - np.arctan2(b, a)
    q0 = (q0 + np.pi) % (2.0 * np.pi) - np.pi
    q1 = (q1 + 0.5 * np.pi) % (2.0 * np.pi) - 0.5 * np.pi  # thighs swing in [-π/2, 3π/2)
    return np.array([q0, q1, q2])

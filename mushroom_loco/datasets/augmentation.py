"""Yaw augmentation: flat-ground locomotion looks the same in every heading.

Rotating a whole trajectory about the world z axis gives another valid trajectory, so a
few recorded headings can be turned into many for imitation learning.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from mushroom_loco.kinematics.layout import as_index
from mushroom_loco.rotations import quat_multiply, rotation_matrix_z, yaw_quaternion

from .format import DatasetError, TrajectoryDataset
from .operations import concatenate
from .validation import validate

DIRECTION_GOALS = ("cos_direction", "sin_direction")


def rotate_yaw(dataset: TrajectoryDataset, angle: float) -> TrajectoryDataset:
    """Rotate every state by ``angle`` rad about the world z axis through the origin.

    World-frame quantities rotate (base x/y, base linear velocity, feet positions, a
    cos/sin direction goal); body-frame quantities (angular velocity, joints) do not.
    """
    validate(dataset, velocity_tolerance=None)
    angle = float(angle)
    rot = rotation_matrix_z(angle)
    layout = dataset.layout
    pos, quat, lin_vel = (as_index(i) for i in (layout.base_pos, layout.base_quat, layout.base_lin_vel))
    qpos = dataset.qpos.copy()
    qvel = dataset.qvel.copy()
    qpos[:, pos] = dataset.qpos[:, pos] @ rot.T
    qpos[:, quat] = quat_multiply(yaw_quaternion(angle), dataset.qpos[:, quat])
    qvel[:, lin_vel] = dataset.qvel[:, lin_vel] @ rot.T

    feet_pos = None
    if dataset.feet_pos is not None:
        feet_pos = dataset.feet_pos @ rot.T.astype(dataset.feet_pos.dtype)

    goals = None if dataset.goals is None else dataset.goals.copy()
    indices = _direction_goal_indices(dataset)
    if goals is not None and indices is not None:
        ic, is_ = indices
        c, s = dataset.goals[:, ic], dataset.goals[:, is_]
        goals[:, ic] = math.cos(angle) * c - math.sin(angle) * s
        goals[:, is_] = math.sin(angle) * c + math.cos(angle) * s

    metadata = dict(dataset.metadata)
    metadata["yaw_rotation"] = _wrap(float(metadata.get("yaw_rotation", 0.0)) + angle)
    return TrajectoryDataset(
        qpos=qpos,
        qvel=qvel,
        split_points=dataset.split_points.copy(),
        metadata=metadata,
        actions=None if dataset.actions is None else dataset.actions.copy(),
        action_mode=dataset.action_mode,
        goals=goals,
        feet_pos=feet_pos,
        contacts=None if dataset.contacts is None else dataset.contacts.copy(),
    )


def augment_yaw(dataset: TrajectoryDataset, angles: Sequence[float] | np.ndarray) -> TrajectoryDataset:
    """Concatenate one rotated copy per angle (include 0.0 to keep the original)."""
    angles = [float(a) for a in np.atleast_1d(np.asarray(angles, dtype=np.float64))]
    if not angles:
        raise DatasetError("angles", "augment_yaw needs at least one angle")
    result = concatenate([rotate_yaw(dataset, a) for a in angles])
    metadata = dict(dataset.metadata)
    metadata["augmented_yaw_angles"] = angles
    result.metadata = metadata
    return result


def _direction_goal_indices(dataset: TrajectoryDataset) -> tuple[int, int] | None:
    names = dataset.metadata.get("goal_names")
    if names is None or not all(n in names for n in DIRECTION_GOALS):
        return None
    names = list(names)
    return names.index(DIRECTION_GOALS[0]), names.index(DIRECTION_GOALS[1])


def _wrap(angle: float) -> float:
    """Angle in [-pi, pi) so repeated rotations keep a readable record."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi

"""Trajectory datasets of legged robots: the ``.npz`` format, its validation and transformations.

Layout (one row per sample, trajectories stacked and delimited by ``split_points``):
``qpos (N, 7 + n_joints)`` and ``qvel (N, 6 + n_joints)`` in MuJoCo's free-joint
convention (world-frame linear, body-frame angular velocity), optional ``actions``,
``goals``, ``feet_pos``, ``contacts``, and a JSON ``metadata`` record.
"""

from .augmentation import augment_yaw, rotate_yaw
from .format import FORMAT_VERSION, DatasetError, TrajectoryDataset
from .io import load_dataset, save_dataset
from .motion_library import MotionLibrary
from .operations import concatenate, split, train_test_split
from .resampling import resample
from .transitions import to_state_actions, to_transitions
from .validation import finite_difference_velocity, validate, velocity_consistency

__all__ = [
    "FORMAT_VERSION",
    "DatasetError",
    "MotionLibrary",
    "TrajectoryDataset",
    "augment_yaw",
    "concatenate",
    "finite_difference_velocity",
    "load_dataset",
    "resample",
    "rotate_yaw",
    "save_dataset",
    "split",
    "to_state_actions",
    "to_transitions",
    "train_test_split",
    "validate",
    "velocity_consistency",
]

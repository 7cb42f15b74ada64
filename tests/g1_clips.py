"""A small synthetic G1 clip for environment tests: the home pose gliding forward at 0.3 m/s with a
sinusoidal knee and shoulder motion (kinematic, not physical; independent of the generator)."""

import numpy as np

from mushroom_loco.datasets import FORMAT_VERSION, TrajectoryDataset
from mushroom_loco.datasets.importers.motion_math import central_velocity
from mushroom_loco.robots import get_robot


def gliding_clip(n: int = 90, rate: float = 30.0, speed: float = 0.3) -> TrajectoryDataset:
    g1 = get_robot("g1")
    t = np.arange(n) / rate
    qpos = np.tile(g1.default_qpos, (n, 1))
    qpos[:, 0] = speed * t
    names = list(g1.joint_names)
    for joint, amplitude in (("left_knee_joint", 0.2), ("right_shoulder_pitch_joint", 0.3)):
        qpos[:, 7 + names.index(joint)] += amplitude * np.sin(2 * np.pi * t)
    split = np.array([0, n])
    qvel = central_velocity(qpos, split, rate)
    goals = np.tile([speed, 0.0, 0.0], (n, 1))
    metadata = dict(
        format_version=FORMAT_VERSION,
        robot="g1",
        joint_names=names,
        frequency=rate,
        source="tests/g1_clips.py",
        goal_names=["lin_vel_x", "lin_vel_y", "ang_vel_yaw"],
    )
    return TrajectoryDataset(qpos, qvel, split, metadata=metadata, goals=goals)

"""What the controller reads from a simulator, in one convention for every backend.

World frame z up; quaternions (w, x, y, z); joints in the robot spec's order with the spec's
zero positions; feet in the spec's leg order. A backend converts its simulator's conventions
into this (see ``backends``), so the controller never knows which simulator runs it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class RobotState:
    """One snapshot of the robot.

    base_position (3,): base origin in the world; base_quat (4,): w, x, y, z;
    base_lin_vel (3,): world frame; base_ang_vel (3,): world frame;
    joint_pos, joint_vel (n_joints,): spec order; foot_positions (n_feet, 3): world frame;
    foot_jacobians (n_feet, 3, n_joints): d foot_position / d joint_pos (translational, world frame,
    joint columns only); contacts (n_feet,) bool: foot touches the ground; time: seconds.
    """

    base_position: np.ndarray
    base_quat: np.ndarray
    base_lin_vel: np.ndarray
    base_ang_vel: np.ndarray
    joint_pos: np.ndarray
    joint_vel: np.ndarray
    foot_positions: np.ndarray
    foot_jacobians: np.ndarray
    contacts: np.ndarray
    time: float


class SimulatorBackend:
    """A simulator the expert controller runs in.

    ``dt`` is the physics step; ``reset(yaw)`` stands the robot at its default pose on flat ground
    rotated by ``yaw`` about z; ``read()`` gives a ``RobotState``; ``apply_torques`` sets joint
    torques (spec order, N·m) held for the next ``step()``; ``mujoco_state()`` gives (qpos, qvel)
    in the dataset's MuJoCo convention (see ``mushroom_loco.datasets``) for recording.
    """

    name = "base"
    dt: float

    def reset(self, yaw: float = 0.0) -> RobotState:
        raise NotImplementedError

    def read(self) -> RobotState:
        raise NotImplementedError

    def apply_torques(self, torques: np.ndarray) -> None:
        raise NotImplementedError

    def step(self) -> None:
        raise NotImplementedError

    def mujoco_state(self) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def close(self) -> None:
        pass

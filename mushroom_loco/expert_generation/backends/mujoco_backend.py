"""Our own MuJoCo models as the expert's simulator (torque motors at the spec's limits)."""

from __future__ import annotations

import mujoco
import numpy as np

from mushroom_loco.environments.core.model import build_model
from mushroom_loco.environments.mdp.control import TorqueControl
from mushroom_loco.expert_generation.state import RobotState, SimulatorBackend
from mushroom_loco.kinematics.layout import StateLayout, as_index
from mushroom_loco.robots import RobotSpec
from mushroom_loco.rotations import quat_multiply, quat_to_matrix, yaw_quaternion


class MuJoCoBackend(SimulatorBackend):
    """``robot``'s MJCF with torque motors; ``timestep`` defaults to 1 ms (the thesis's rate)."""

    name = "mujoco"

    def __init__(self, robot: RobotSpec, timestep: float = 0.001) -> None:
        self.robot = robot
        self.model = build_model(robot, TorqueControl(robot), timestep)
        self.data = mujoco.MjData(self.model)
        self.dt = float(self.model.opt.timestep)
        self._steps = 0
        self._site_ids = [self.model.site(name).id for name in robot.feet]
        self._foot_geoms = np.array([self.model.geom(name).id for name in robot.foot_geoms])
        self.layout = StateLayout.from_model(self.model, robot)
        self._pos, self._quat, self._joint_pos = (
            as_index(i) for i in (self.layout.base_pos, self.layout.base_quat, self.layout.joint_pos)
        )
        self._lin_vel, self._ang_vel, self._joint_vel = (
            as_index(i) for i in (self.layout.base_lin_vel, self.layout.base_ang_vel, self.layout.joint_vel)
        )
        self._jac = np.zeros((3, self.layout.nv))
        self._limits = np.asarray(robot.torque_limits)

    def reset(self, yaw: float = 0.0) -> RobotState:
        mujoco.mj_resetData(self.model, self.data)
        qpos = self.robot.default_qpos.copy()
        qpos[self._quat] = quat_multiply(yaw_quaternion(yaw), qpos[self._quat])
        self.data.qpos[:] = qpos
        mujoco.mj_forward(self.model, self.data)
        self._steps = 0
        return self.read()

    def read(self) -> RobotState:
        model, data = self.model, self.data
        rot = quat_to_matrix(data.qpos[self._quat])
        jacobians = np.empty((len(self._site_ids), 3, self.robot.n_joints))
        for k, site in enumerate(self._site_ids):
            mujoco.mj_jacSite(model, data, self._jac, None, site)
            jacobians[k] = self._jac[:, self._joint_vel]
        n = data.ncon
        touching = np.concatenate([data.contact.geom1[:n], data.contact.geom2[:n]])
        return RobotState(
            base_position=data.qpos[self._pos].copy(),
            base_quat=data.qpos[self._quat].copy(),
            base_lin_vel=data.qvel[self._lin_vel].copy(),
            base_ang_vel=rot @ data.qvel[self._ang_vel],
            joint_pos=data.qpos[self._joint_pos].copy(),
            joint_vel=data.qvel[self._joint_vel].copy(),
            foot_positions=data.site_xpos[self._site_ids].copy(),
            foot_jacobians=jacobians,
            contacts=np.isin(self._foot_geoms, touching),
            time=self._steps * self.dt,
        )

    def apply_torques(self, torques: np.ndarray) -> None:
        self.data.ctrl[:] = np.clip(torques, -self._limits, self._limits)

    def step(self) -> None:
        mujoco.mj_step(self.model, self.data)
        self._steps += 1

    def mujoco_state(self) -> tuple[np.ndarray, np.ndarray]:
        return self.data.qpos.copy(), self.data.qvel.copy()

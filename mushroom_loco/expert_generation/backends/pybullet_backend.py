"""PyBullet's A1 (pybullet_data ``a1/a1.urdf``) as the expert's simulator, as the thesis ran it.

Torque control at 1 kHz by default. Everything reported crosses the PyBullet border through
``conventions`` (quaternion order, inertial base frame, joint names and order, world/body
frames), so ``read()`` and ``mujoco_state()`` are in our MuJoCo convention.

Physics choices: URDF inertias are used as written (``URDF_USE_INERTIA_FROM_FILE``; PyBullet
otherwise recomputes them from the collision boxes); URDF joints have no damping or friction, so
our MJCF's motor damping (``joint_damping``: 1 abduction, 2 hip/knee N·m·s/rad) is applied as a
torque −d q̇ every step (without it the trot bounces off the ground within a second; frictionloss
0.2 and armature 0.01 are not modelled); PyBullet's default link damping (0.04) is left as is;
foot lateral friction ``foot_friction`` (0.8, our MJCF's foot friction) against the plane's 1.0,
which PyBullet multiplies into 0.8; no spinning/rolling friction.
"""

from __future__ import annotations

import numpy as np
import pybullet as p
import pybullet_data

from mushroom_loco.expert_generation.state import RobotState, SimulatorBackend
from mushroom_loco.kinematics.layout import as_index
from mushroom_loco.kinematics.pybullet_conventions import (
    PyBulletMapping,
    mujoco_to_pybullet,
    pybullet_to_mujoco,
)
from mushroom_loco.robots import RobotSpec, get_robot
from mushroom_loco.rotations import quat_to_matrix, xyzw_to_wxyz, yaw_quaternion

A1_URDF = "a1/a1.urdf"
PLANE_URDF = "plane.urdf"


class PyBulletA1Backend(SimulatorBackend):
    """The A1 URDF on a plane in its own DIRECT PyBullet client (instances coexist).

    ``timestep``: physics step (s); ``time`` in the state is exactly ``n_steps * timestep``.
    ``settle_steps``: after ``reset`` run that many steps of a joint PD (spec ``kp``, ``settle_kd``)
    to the default pose so the feet carry the weight, then set the clock back to 0; 0 (default)
    returns the exact default pose, feet ~1.4 mm above the ground, as the MuJoCo backend does.
    ``contact_tolerance``: a foot is in contact when a contact point with the plane is closer
    than this (m); Bullet reports points up to ~2 cm away, and a resting foot sits at about -1e-5.
    """

    name = "pybullet"

    def __init__(
        self,
        robot: RobotSpec | None = None,
        timestep: float = 0.001,
        foot_friction: float = 0.8,
        settle_steps: int = 0,
        settle_kd: float = 2.0,
        contact_tolerance: float = 1e-3,
        gravity: float = 9.81,
        joint_damping: tuple[float, float, float] = (1.0, 2.0, 2.0),
    ) -> None:
        self.robot = robot if robot is not None else get_robot("a1")
        if self.robot.name != "a1":
            raise ValueError(f"PyBulletA1Backend simulates the A1 only, not {self.robot.name!r}")
        self.dt = float(timestep)
        self.settle_steps = int(settle_steps)
        self.settle_kd = float(settle_kd)
        self.contact_tolerance = float(contact_tolerance)
        self.client_id = p.connect(p.DIRECT)
        cid = self.client_id
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=cid)
        p.setGravity(0.0, 0.0, -gravity, physicsClientId=cid)
        p.setPhysicsEngineParameter(fixedTimeStep=self.dt, numSubSteps=0, physicsClientId=cid)
        self.plane_id = p.loadURDF(PLANE_URDF, physicsClientId=cid)
        p.changeDynamics(self.plane_id, -1, lateralFriction=1.0, physicsClientId=cid)
        self.robot_id = p.loadURDF(
            A1_URDF,
            [0.0, 0.0, self.robot.default_base_height],
            flags=p.URDF_USE_INERTIA_FROM_FILE,
            physicsClientId=cid,
        )
        self.mapping = PyBulletMapping.from_pybullet(p, self.robot_id, cid, self.robot)
        for link in self.mapping.foot_links:
            p.changeDynamics(self.robot_id, link, lateralFriction=foot_friction, physicsClientId=cid)
        movable = list(self.mapping.movable_indices)
        # Velocity motors hold every joint by default; zero force frees the joints for torque control.
        p.setJointMotorControlArray(
            self.robot_id, movable, p.VELOCITY_CONTROL, forces=[0.0] * len(movable), physicsClientId=cid
        )
        self._limits = np.asarray(self.robot.torque_limits, dtype=float)
        self._kp = np.asarray(self.robot.kp, dtype=float)
        self._default_pose = np.asarray(self.robot.default_pose, dtype=float)
        self._foot_local = [list(v) for v in self.mapping.foot_local_positions]
        self._torques = np.zeros(self.robot.n_joints)
        # the URDF has no joint damping; our MJCF's motor damping (abduction 1, hip/knee 2 N·m·s/rad)
        # is applied as a torque −d q̇ so both simulators model the same motors
        self._damping = np.tile(np.asarray(joint_damping, dtype=float), 4)
        self._steps = 0
        layout = self.mapping.layout  # (qpos, qvel) as ``conventions`` builds them
        self._pos, self._quat, self._joint_pos = (
            as_index(i) for i in (layout.base_pos, layout.base_quat, layout.joint_pos)
        )
        self._lin_vel, self._ang_vel, self._joint_vel = (
            as_index(i) for i in (layout.base_lin_vel, layout.base_ang_vel, layout.joint_vel)
        )
        self._quat_ref = np.array([1.0, 0.0, 0.0, 0.0])
        self.reset()

    # -- state -----------------------------------------------------------------------------------

    def _set_state(self, qpos: np.ndarray, qvel: np.ndarray) -> None:
        """Put the simulator in our (qpos, qvel), converted through ``conventions``."""
        cid, body = self.client_id, self.robot_id
        state = mujoco_to_pybullet(qpos, qvel, self.mapping)
        self._quat_ref = np.asarray(qpos[self._quat], dtype=float).copy()
        p.resetBasePositionAndOrientation(body, state.base_pos, state.base_quat_xyzw, physicsClientId=cid)
        p.resetBaseVelocity(body, state.base_lin_vel_world, state.base_ang_vel_world, physicsClientId=cid)
        for j in self.mapping.movable_indices:
            p.resetJointState(body, j, state.joint_pos_urdf[j], state.joint_vel_urdf[j], physicsClientId=cid)
        # Contacts are otherwise those of the last step, before the state was overwritten.
        p.performCollisionDetection(physicsClientId=cid)

    def _raw(self) -> tuple[tuple, tuple, np.ndarray, np.ndarray]:
        """PyBullet's base pose, base velocity and URDF-indexed joint positions/velocities."""
        cid, body = self.client_id, self.robot_id
        pose = p.getBasePositionAndOrientation(body, physicsClientId=cid)
        vel = p.getBaseVelocity(body, physicsClientId=cid)
        movable = self.mapping.movable_indices
        states = p.getJointStates(body, movable, physicsClientId=cid)
        q = np.zeros(self.mapping.n_urdf_joints)
        dq = np.zeros(self.mapping.n_urdf_joints)
        q[list(movable)] = [s[0] for s in states]
        dq[list(movable)] = [s[1] for s in states]
        return pose, vel, q, dq

    def _converted(self) -> tuple[np.ndarray, np.ndarray, tuple, np.ndarray]:
        """Our (qpos, qvel), PyBullet's base quaternion (x, y, z, w) and URDF-indexed joint positions.

        PyBullet flips its quaternion's sign now and then (seen mid-turn); the reported one keeps
        the sign of the last one reported, so recorded quaternions are continuous like MuJoCo's.
        """
        (pos, quat), (lin, ang), q, dq = self._raw()
        qpos, qvel = pybullet_to_mujoco(pos, quat, lin, ang, q, dq, self.mapping)
        if qpos[self._quat] @ self._quat_ref < 0.0:
            qpos[self._quat] *= -1.0
        self._quat_ref = qpos[self._quat].copy()
        return qpos, qvel, quat, q

    def mujoco_state(self) -> tuple[np.ndarray, np.ndarray]:
        qpos, qvel, _, _ = self._converted()
        return qpos, qvel

    def set_mujoco_state(self, qpos: np.ndarray, qvel: np.ndarray | None = None) -> None:
        """Put the robot in a dataset-convention state (tests, replay); the clock is not touched."""
        self._set_state(np.asarray(qpos, dtype=float), np.zeros(self.robot.nv) if qvel is None else qvel)

    def reset(self, yaw: float = 0.0) -> RobotState:
        qpos = self.robot.default_qpos.copy()
        qpos[self._quat] = yaw_quaternion(yaw)
        self._set_state(qpos, np.zeros(self.robot.nv))
        self._torques = np.zeros(self.robot.n_joints)
        for _ in range(self.settle_steps):
            state = self.read()
            self.apply_torques(
                self._kp * (self._default_pose - state.joint_pos) - self.settle_kd * state.joint_vel
            )
            self.step()
        self._torques = np.zeros(self.robot.n_joints)
        self._steps = 0
        return self.read()

    def read(self) -> RobotState:
        cid, body, mapping = self.client_id, self.robot_id, self.mapping
        qpos, qvel, quat, q = self._converted()
        rot = quat_to_matrix(qpos[self._quat], normalize=True)
        # calculateJacobian's floating-base joint columns are in PyBullet's base (inertial) frame.
        rot_base = quat_to_matrix(xyzw_to_wxyz(quat), normalize=True)
        links = p.getLinkStates(
            body, list(mapping.foot_links), computeForwardKinematics=1, physicsClientId=cid
        )
        dof_q = [float(q[j]) for j in mapping.movable_indices]
        zeros = [0.0] * len(dof_q)
        n_feet = len(mapping.foot_links)
        feet = np.empty((n_feet, 3))
        jacobians = np.empty((n_feet, 3, self.robot.n_joints))
        contacts = np.zeros(n_feet, dtype=bool)
        for k, link in enumerate(mapping.foot_links):
            # Index 0/1 (inertial frame, double precision); index 4 (link frame) is float32.
            com_rot = quat_to_matrix(xyzw_to_wxyz(links[k][1]), normalize=True)
            feet[k] = np.asarray(links[k][0]) + com_rot @ np.asarray(self._foot_local[k])
            lin_jac, _ = p.calculateJacobian(
                body, link, self._foot_local[k], dof_q, zeros, zeros, physicsClientId=cid
            )
            jac = np.asarray(lin_jac)[:, -len(dof_q) :]
            jacobians[k] = mapping.jacobian_to_spec(rot_base @ jac)
            points = p.getContactPoints(body, self.plane_id, link, -1, physicsClientId=cid)
            contacts[k] = any(pt[8] < self.contact_tolerance for pt in points)
        return RobotState(
            base_position=qpos[self._pos].copy(),
            base_quat=qpos[self._quat].copy(),
            base_lin_vel=qvel[self._lin_vel].copy(),
            base_ang_vel=rot @ qvel[self._ang_vel],
            joint_pos=qpos[self._joint_pos].copy(),
            joint_vel=qvel[self._joint_vel].copy(),
            foot_positions=feet,
            foot_jacobians=jacobians,
            contacts=contacts,
            time=self._steps * self.dt,
        )

    # -- actuation ---------------------------------------------------------------------------------

    def apply_torques(self, torques: np.ndarray) -> None:
        """Spec-order torques, clipped at the spec's limits, held until changed (re-sent every step)."""
        self._torques = np.clip(np.asarray(torques, dtype=float), -self._limits, self._limits)

    def step(self) -> None:
        joint_vel = self._converted()[1][self._joint_vel] if self._damping.any() else 0.0
        indices, forces = self.mapping.torques_to_urdf(self._torques - self._damping * joint_vel)
        p.setJointMotorControlArray(
            self.robot_id, indices, p.TORQUE_CONTROL, forces=forces, physicsClientId=self.client_id
        )
        p.stepSimulation(physicsClientId=self.client_id)
        self._steps += 1

    @property
    def time(self) -> float:
        return self._steps * self.dt

    def close(self) -> None:
        if self.client_id >= 0 and p.isConnected(self.client_id):
            p.disconnect(physicsClientId=self.client_id)
        self.client_id = -1

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # interpreter shutdown: pybullet may already be gone
            pass

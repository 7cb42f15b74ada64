"""PyBullet as the physics of ``LocoWorlds(backend="pybullet")``: the sim-to-sim engine.

A policy trained in MuJoCo is checked in a second engine with everything else held fixed: the same
robot (``urdf.model_to_urdf`` of the very model the MuJoCo worlds run), the same control law at the
same rate (per physics substep: the actuator law of the model, or ``PDControl.linear_law``'s
τ = clip(A − B·q − C·q̇) with the action prior), and the same observation, reward and termination
terms, computed on the worlds' ``MjData`` — the host mirrors, into which PyBullet's state is
copied after every control step (``mj_forward`` then gives the body positions and contacts the
terms read). Only the dynamics differ: Bullet's featherstone solver and contact model.

What URDF cannot carry is applied here: MuJoCo's joint damping as a torque −b·q̇, its dry joint
friction as Bullet's velocity motor at target 0 with that force. Rotor inertia (``armature``,
0.01 kg·m² on the Go2) has no Bullet field and is left out — a real difference of the engines'
robots, reported with the results. Contact: the plane has friction 1 and each link the larger of
its geoms' and the floor's MuJoCo friction (MuJoCo takes the larger of a pair, Bullet multiplies).
One DIRECT client per world; per-world masses, inertias and friction (domain randomization) are
applied; a per-world centre-of-mass offset is refused (Bullet cannot move a loaded link's).
"""

from __future__ import annotations

import os
import tempfile
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from mushroom_loco.environments.core.urdf import model_to_urdf
from mushroom_loco.kinematics.pybullet_conventions import (
    PyBulletMapping,
    mujoco_to_pybullet,
    pybullet_to_mujoco,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    from mushroom_loco.robots import RobotSpec


SUPPORTED_ROBOTS = ("a1", "go2")


class PyBulletBackendError(ValueError):
    """A model or option the pybullet backend does not simulate."""


def _same(name: str) -> str:
    return name


class PyBulletPhysics:
    """N PyBullet worlds of ``model``'s robot on a plane, mirrored into the host ``datas``."""

    def __init__(self, model: mujoco.MjModel, datas: Sequence[mujoco.MjData], robot: RobotSpec) -> None:
        import pybullet as p
        import pybullet_data

        if robot.name not in SUPPORTED_ROBOTS:
            raise PyBulletBackendError(
                f"the pybullet backend runs the quadrupeds {SUPPORTED_ROBOTS}, not {robot.name!r}: Bullet "
                "applies joint torques explicitly, and the G1's PD damping on its light wrist and ankle "
                "links is unstable at the training rate (thrown off the ground within 0.1 s)"
            )
        if model.opt.gravity[2] >= 0 or np.any(model.opt.gravity[:2]):
            raise PyBulletBackendError(f"gravity must point down -z, got {model.opt.gravity}")
        bad = [i for i in range(model.nu) if model.actuator_trntype[i] != 0 or model.actuator_dyntype[i] != 0]
        if bad:
            raise PyBulletBackendError(f"actuators {bad} are not direct joint actuators without dynamics")
        self._p = p
        self.robot = robot
        self.n_worlds = len(datas)
        self.timestep = float(model.opt.timestep)
        text, self.joint_dynamics = model_to_urdf(model, robot.base_body, tuple(robot.feet))
        self._nominal = model
        floor = model.geom("floor").id
        if model.geom_type[floor] != mujoco.mjtGeom.mjGEOM_PLANE:
            raise PyBulletBackendError(
                "the pybullet backend has a plane for ground; terrain is not built in Bullet"
            )
        self._actuator_joints = model.actuator_trnid[:, 0].copy()
        spec_of_joint = {int(j): k for k, j in enumerate(model.joint(n).id for n in robot.joint_names)}
        # the spec joint each actuator drives, built once for the substeps
        outside = [k for k, j in enumerate(self._actuator_joints) if int(j) not in spec_of_joint]
        if outside:
            raise PyBulletBackendError(f"actuators {outside} drive joints outside the robot spec's")
        self._spec_of_actuator = np.array([spec_of_joint[int(j)] for j in self._actuator_joints])
        self._joint_of_spec = np.array([model.joint(name).id for name in robot.joint_names])
        self._qpos_of_joint = model.jnt_qposadr[self._joint_of_spec]
        self._dof_of_joint = model.jnt_dofadr[self._joint_of_spec]
        fd, path = tempfile.mkstemp(suffix=".urdf", prefix="mushroom_loco_")
        with os.fdopen(fd, "w") as f:
            f.write(text)
        try:
            self.clients, self.bodies = [], []
            for _ in range(self.n_worlds):
                cid = p.connect(p.DIRECT)
                p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=cid)
                p.setGravity(*model.opt.gravity, physicsClientId=cid)
                p.setPhysicsEngineParameter(fixedTimeStep=self.timestep, numSubSteps=0, physicsClientId=cid)
                plane = p.loadURDF("plane.urdf", physicsClientId=cid)
                p.changeDynamics(plane, -1, lateralFriction=1.0, restitution=0.0, physicsClientId=cid)
                body = p.loadURDF(path, flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=cid)
                self.clients.append(cid)
                self.bodies.append(body)
        finally:
            os.unlink(path)
        p0, c0, b0 = p, self.clients[0], self.bodies[0]
        self.mapping = PyBulletMapping.from_pybullet(p0, b0, c0, robot, joint_name=_same, foot_link=_same)
        infos = [
            p0.getJointInfo(b0, j, physicsClientId=c0) for j in range(p0.getNumJoints(b0, physicsClientId=c0))
        ]
        self._link_of_body = {info[12].decode(): info[0] for info in infos}
        self._link_of_body[robot.base_body] = -1
        # (MuJoCo body id, Bullet link) of every body of the robot, and Bullet's principal moments
        self._links = [
            (model.body(name).id, link)
            for name, link in self._link_of_body.items()
            if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name) >= 0
        ]
        self._loaded_inertia = {
            link: np.array(p0.getDynamicsInfo(b0, link, physicsClientId=c0)[2]) for _, link in self._links
        }
        self._joint_ids = list(self.mapping.urdf_joint_indices)
        order = [self.joint_dynamics.names.index(name) for name in robot.joint_names]
        self._damping = self.joint_dynamics.damping[order]
        self._frictionloss = self.joint_dynamics.frictionloss[order]
        self._floor_friction = float(model.geom_friction[floor, 0])
        self._written_mass = [None] * self.n_worlds
        self._written_friction = [None] * self.n_worlds
        for i in range(self.n_worlds):
            cid, body = self.clients[i], self.bodies[i]
            for link in [-1, *range(p.getNumJoints(body, physicsClientId=cid))]:
                # Bullet damps every link's velocity by default (0.04); MuJoCo has no such drag
                p.changeDynamics(body, link, linearDamping=0.0, angularDamping=0.0, physicsClientId=cid)
            # Bullet's velocity motors at target 0 with MuJoCo's frictionloss as their force: dry friction
            p.setJointMotorControlArray(
                body,
                self._joint_ids,
                p.VELOCITY_CONTROL,
                targetVelocities=[0.0] * len(self._joint_ids),
                forces=list(self._frictionloss),
                physicsClientId=cid,
            )
        self.load(datas, np.arange(self.n_worlds))

    @property
    def device_name(self) -> str:
        return "pybullet"

    def load(self, datas: Sequence[mujoco.MjData], ids: np.ndarray) -> None:
        """Put worlds ``ids`` into their mirrors' (qpos, qvel)."""
        p = self._p
        for i in np.asarray(ids, dtype=int):
            cid, body = self.clients[i], self.bodies[i]
            qpos = self._spec_order(datas[i].qpos)
            qvel = self._spec_order_vel(datas[i].qvel)
            state = mujoco_to_pybullet(qpos, qvel, self.mapping)
            p.resetBasePositionAndOrientation(body, state.base_pos, state.base_quat_xyzw, physicsClientId=cid)
            p.resetBaseVelocity(body, state.base_lin_vel_world, state.base_ang_vel_world, physicsClientId=cid)
            for j in self._joint_ids:
                p.resetJointState(
                    body, j, state.joint_pos_urdf[j], state.joint_vel_urdf[j], physicsClientId=cid
                )

    def step(
        self,
        models: Sequence[mujoco.MjModel],
        datas: Sequence[mujoco.MjData],
        ctrl: np.ndarray,
        n_substeps: int,
        active: np.ndarray | None,
        law: tuple | None = None,
    ) -> None:
        """``n_substeps`` Bullet steps of the ``active`` worlds under ``ctrl`` (the model's actuator
        law) or ``law`` (``PDControl.linear_law``), recomputed before every substep."""
        p = self._p
        ids = range(self.n_worlds) if active is None else np.flatnonzero(active)
        for i in ids:
            model, data, cid, body = models[i], datas[i], self.clients[i], self.bodies[i]
            self._sync_model(i, model)
            torques = np.zeros(len(self._joint_ids))
            for _ in range(n_substeps):
                q, qd = self._joints(cid, body)
                if law is None:
                    torques = self._actuator_torques(model, ctrl[i], q, qd)
                else:
                    a, b, c, limit = law
                    torques = np.clip(a[i] - b[i] * q - c[i] * qd, -limit, limit)
                applied = torques - self._damping * qd
                p.setJointMotorControlArray(
                    body, self._joint_ids, p.TORQUE_CONTROL, forces=list(applied), physicsClientId=cid
                )
                self._apply_body_forces(data, cid, body)
                p.stepSimulation(physicsClientId=cid)
            qpos, qvel = self._read(cid, body, data.qpos)
            data.qpos[:], data.qvel[:] = qpos, qvel
            data.time += n_substeps * self.timestep
            data.ctrl[:] = ctrl[i] if law is None else torques
            mujoco.mj_forward(model, data)  # body positions and contacts of the new state, for the terms
            data.actuator_force[:] = self._actuator_order(torques)

    # conversions -------------------------------------------------------------------------------
    def _spec_order(self, qpos: np.ndarray) -> np.ndarray:
        return np.concatenate([qpos[:7], qpos[self._qpos_of_joint]])

    def _spec_order_vel(self, qvel: np.ndarray) -> np.ndarray:
        return np.concatenate([qvel[:6], qvel[self._dof_of_joint]])

    def _read(self, cid: int, body: int, last_qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        p = self._p
        pos, quat = p.getBasePositionAndOrientation(body, physicsClientId=cid)
        lin, ang = p.getBaseVelocity(body, physicsClientId=cid)
        states = p.getJointStates(body, self._joint_ids, physicsClientId=cid)
        q_urdf = np.zeros(self.mapping.n_urdf_joints)
        qd_urdf = np.zeros(self.mapping.n_urdf_joints)
        q_urdf[self._joint_ids] = [s[0] for s in states]
        qd_urdf[self._joint_ids] = [s[1] for s in states]
        spec_qpos, spec_qvel = pybullet_to_mujoco(pos, quat, lin, ang, q_urdf, qd_urdf, self.mapping)
        if spec_qpos[3:7] @ last_qpos[3:7] < 0.0:  # Bullet flips the quaternion's sign at times
            spec_qpos[3:7] *= -1.0
        qpos, qvel = last_qpos.copy(), np.zeros(len(spec_qvel))
        qpos[:7], qpos[self._qpos_of_joint] = spec_qpos[:7], spec_qpos[7:]
        qvel[:6], qvel[self._dof_of_joint] = spec_qvel[:6], spec_qvel[6:]
        return qpos, qvel

    def _joints(self, cid: int, body: int) -> tuple[np.ndarray, np.ndarray]:
        states = self._p.getJointStates(body, self._joint_ids, physicsClientId=cid)
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def _actuator_order(self, spec_torques: np.ndarray) -> np.ndarray:
        """Spec-joint torques as the model's actuator forces (actuator k drives joint trnid[k])."""
        return np.asarray(spec_torques)[self._spec_of_actuator]

    def _actuator_torques(
        self, model: mujoco.MjModel, ctrl: np.ndarray, q: np.ndarray, qd: np.ndarray
    ) -> np.ndarray:
        """MuJoCo's affine actuator force gain·ctrl + b0 + b1·q + b2·q̇ (motors, position servos),
        clipped as the model clips it, per spec joint."""
        torques = np.zeros(len(self._joint_ids))
        for k in range(model.nu):
            joint = int(self._spec_of_actuator[k])
            u = float(ctrl[k])
            if model.actuator_ctrllimited[k]:
                u = float(np.clip(u, *model.actuator_ctrlrange[k]))
            gain, bias = model.actuator_gainprm[k], model.actuator_biasprm[k]
            force = gain[0] * u
            if model.actuator_biastype[k] != 0:
                force += bias[0] + bias[1] * q[joint] + bias[2] * qd[joint]
            if model.actuator_forcelimited[k]:
                force = float(np.clip(force, *model.actuator_forcerange[k]))
            torques[joint] += force
        return torques

    def _sync_model(self, i: int, model: mujoco.MjModel) -> None:
        """Per-world masses, inertias and friction (a randomizer's draw) into world ``i``'s Bullet
        bodies. Bullet recomputes a link's inertia from its collision shapes when only its mass is
        given, so the principal moments loaded from the URDF go with it, scaled as the model's."""
        p, cid, body = self._p, self.clients[i], self.bodies[i]
        if model is not self._nominal and not np.array_equal(model.body_ipos, self._nominal.body_ipos):
            raise PyBulletBackendError(
                "a per-world centre-of-mass offset (domain randomization's base_com) cannot be given to a "
                "loaded Bullet body; evaluate with randomization=None or ranges without base_com"
            )
        written = self._written_mass[i]
        if written is None:
            written = self._written_mass[i] = (
                self._nominal.body_mass.copy(),
                self._nominal.body_inertia.copy(),
            )
        if not (
            np.array_equal(written[0], model.body_mass) and np.array_equal(written[1], model.body_inertia)
        ):
            for bid, link in self._links:
                scale = model.body_inertia[bid].sum() / self._nominal.body_inertia[bid].sum()
                p.changeDynamics(
                    body,
                    link,
                    mass=float(model.body_mass[bid]),
                    localInertiaDiagonal=list(self._loaded_inertia[link] * scale),
                    physicsClientId=cid,
                )
            self._written_mass[i] = (model.body_mass.copy(), model.body_inertia.copy())
        friction = self._written_friction[i]
        if friction is None or not np.array_equal(friction, model.geom_friction):
            floor = model.geom_friction[model.geom("floor").id, 0]
            for bid, link in self._links:
                geoms = np.flatnonzero(model.geom_bodyid == bid)
                mu = max([floor, *model.geom_friction[geoms, 0]])
                p.changeDynamics(body, link, lateralFriction=float(mu), physicsClientId=cid)
            self._written_friction[i] = model.geom_friction.copy()

    def _apply_body_forces(self, data: mujoco.MjData, cid: int, body: int) -> None:
        """The mirror's ``xfrc_applied`` (wrist forces, pushes by force) at each body's centre of mass."""
        rows = np.flatnonzero(np.any(data.xfrc_applied != 0.0, axis=1))
        for b in rows:
            name = mujoco.mj_id2name(self._nominal, mujoco.mjtObj.mjOBJ_BODY, int(b))
            link = self._link_of_body.get(name)
            if link is None:
                raise PyBulletBackendError(f"a force on body {name!r}, which is not in the Bullet robot")
            force, torque = data.xfrc_applied[b, :3], data.xfrc_applied[b, 3:]
            self._p.applyExternalForce(
                body, link, list(force), list(data.xipos[b]), self._p.WORLD_FRAME, physicsClientId=cid
            )
            self._p.applyExternalTorque(body, link, list(torque), self._p.WORLD_FRAME, physicsClientId=cid)

    def close(self) -> None:
        for cid in self.clients:
            try:
                self._p.disconnect(physicsClientId=cid)
            except Exception:  # already gone (interpreter exit)
                pass
        self.clients = []

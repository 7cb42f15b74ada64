"""The one place where PyBullet's conventions become ours (and back).

PyBullet differs from our MuJoCo convention in five ways, all handled here:

* quaternions are (x, y, z, w); ours are (w, x, y, z);
* the base angular velocity is world frame; our qvel holds it in the body frame;
* PyBullet's *base frame* is the trunk's principal inertial frame (centre of mass, axes of the
  diagonalised inertia tensor), not the URDF trunk origin. For pybullet_data's ``a1/a1.urdf``
  it sits at (0.0127, 0.0022, 0.0005) m in the trunk frame, rotated by about 0.75°; base
  position, orientation and linear velocity are therefore shifted to the trunk origin;
* joints are addressed by URDF joint index and named ``*_upper_joint`` / ``*_lower_joint``
  where our spec says ``*_thigh_joint`` / ``*_calf_joint``;
* a floating-base ``calculateJacobian`` gives its joint columns in the base (inertial) frame.

Joint zeros and axes of the URDF equal our MJCF's (same origins, same axes: measured foot
positions agree to ~1e-9 m), so every sign is +1 and every offset 0; they stay explicit fields
so a URDF that differs needs only a different mapping. ``q_urdf = sign * q_spec + offset``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from types import ModuleType

import numpy as np

from mushroom_loco.kinematics.layout import StateLayout, as_index
from mushroom_loco.robots import RobotSpec
from mushroom_loco.rotations import quat_conjugate, quat_multiply, quat_to_matrix, wxyz_to_xyzw, xyzw_to_wxyz

# Our spec's joint kind -> the A1 URDF's (pybullet_data / Unitree a1_description).
A1_URDF_JOINT_KINDS = {"hip": "hip", "thigh": "upper", "calf": "lower"}


def a1_urdf_joint_name(spec_joint: str) -> str:
    """URDF name of a spec joint: "FR_thigh_joint" -> "FR_upper_joint"."""
    leg, kind, suffix = spec_joint.split("_")
    return f"{leg}_{A1_URDF_JOINT_KINDS[kind]}_{suffix}"


def a1_urdf_foot_link(spec_foot: str) -> str:
    """URDF link of a spec foot site: "FR_foot_site" -> "FR_toe" (its frame is the sphere centre)."""
    return f"{spec_foot.split('_')[0]}_toe"


@dataclass(frozen=True)
class PyBulletMapping:
    """How one loaded URDF's indices and frames relate to the spec (built by name lookups).

    urdf_joint_indices[k], jacobian_columns[k]: URDF joint index and joint column of
    ``calculateJacobian`` (DoF order) of spec joint k; movable_indices: URDF indices of all
    movable joints in DoF order (``calculateJacobian``'s ``objPositions`` order);
    base_inertial_pos / base_inertial_quat_xyzw: PyBullet's base frame in the trunk frame;
    foot_links: URDF link index of each spec foot; foot_local_positions: the foot point (sphere
    centre = link frame origin) in that link's inertial frame, as ``calculateJacobian`` wants it.
    """

    joint_names: tuple[str, ...]
    urdf_joint_indices: tuple[int, ...]
    jacobian_columns: tuple[int, ...]
    movable_indices: tuple[int, ...]
    n_urdf_joints: int
    signs: tuple[float, ...]
    offsets: tuple[float, ...]
    base_inertial_pos: tuple[float, float, float]
    base_inertial_quat_xyzw: tuple[float, float, float, float]
    foot_links: tuple[int, ...]
    foot_inertial_pos: tuple[tuple[float, float, float], ...]
    foot_inertial_quat_xyzw: tuple[tuple[float, float, float, float], ...]

    @classmethod
    def from_pybullet(
        cls,
        pybullet_module: ModuleType,
        body_id: int,
        client_id: int,
        robot: RobotSpec,
        signs: Sequence[float] | None = None,
        offsets: Sequence[float] | None = None,
        joint_name: Callable[[str], str] = a1_urdf_joint_name,
        foot_link: Callable[[str], str] = a1_urdf_foot_link,
    ) -> PyBulletMapping:
        """Look every spec joint and foot up by name in the loaded URDF ``body_id`` (``joint_name``
        and ``foot_link`` give a spec name's URDF name: pybullet_data's A1 by default)."""
        pb = pybullet_module
        n = pb.getNumJoints(body_id, physicsClientId=client_id)
        infos = [pb.getJointInfo(body_id, j, physicsClientId=client_id) for j in range(n)]
        joint_index = {info[1].decode(): info[0] for info in infos}
        link_index = {info[12].decode(): info[0] for info in infos}
        movable = tuple(info[0] for info in infos if info[2] != pb.JOINT_FIXED)
        missing = [j for j in robot.joint_names if joint_name(j) not in joint_index]
        missing += [f for f in robot.feet if foot_link(f) not in link_index]
        if missing:
            raise KeyError(f"URDF has no joint/link for spec names {missing}")
        indices = tuple(joint_index[joint_name(j)] for j in robot.joint_names)
        feet = tuple(link_index[foot_link(f)] for f in robot.feet)
        base = pb.getDynamicsInfo(body_id, -1, physicsClientId=client_id)
        foot_dyn = [pb.getDynamicsInfo(body_id, link, physicsClientId=client_id) for link in feet]
        return cls(
            joint_names=tuple(robot.joint_names),
            urdf_joint_indices=indices,
            jacobian_columns=tuple(movable.index(i) for i in indices),
            movable_indices=movable,
            n_urdf_joints=n,
            signs=tuple(float(s) for s in (signs if signs is not None else [1.0] * len(indices))),
            offsets=tuple(float(o) for o in (offsets if offsets is not None else [0.0] * len(indices))),
            base_inertial_pos=tuple(float(v) for v in base[3]),
            base_inertial_quat_xyzw=tuple(float(v) for v in base[4]),
            foot_links=feet,
            foot_inertial_pos=tuple(tuple(float(v) for v in d[3]) for d in foot_dyn),
            foot_inertial_quat_xyzw=tuple(tuple(float(v) for v in d[4]) for d in foot_dyn),
        )

    @property
    def layout(self) -> StateLayout:
        """Our (qpos, qvel) layout: the free joint first, then the spec's joints."""
        return StateLayout.floating_base(len(self.joint_names))

    @property
    def foot_local_positions(self) -> np.ndarray:
        """(n_feet, 3): each foot link's frame origin in its inertial frame (zeros for the A1 toes)."""
        return np.array(
            [
                -quat_to_matrix(xyzw_to_wxyz(np.asarray(q)), normalize=True).T @ np.asarray(c)
                for c, q in zip(self.foot_inertial_pos, self.foot_inertial_quat_xyzw)
            ]
        ).reshape(len(self.foot_links), 3)

    def joint_positions_to_spec(self, joint_pos_urdf: np.ndarray) -> np.ndarray:
        """Spec-order positions from an array indexed by URDF joint index."""
        q = np.asarray(joint_pos_urdf, dtype=float)[list(self.urdf_joint_indices)]
        return np.asarray(self.signs) * (q - np.asarray(self.offsets))

    def joint_velocities_to_spec(self, joint_vel_urdf: np.ndarray) -> np.ndarray:
        """Spec-order velocities from an array indexed by URDF joint index."""
        return np.asarray(self.signs) * np.asarray(joint_vel_urdf, dtype=float)[list(self.urdf_joint_indices)]

    def joint_positions_to_urdf(self, joint_pos_spec: np.ndarray) -> np.ndarray:
        """Array indexed by URDF joint index (fixed joints 0) from spec-order positions."""
        out = np.zeros(self.n_urdf_joints)
        out[list(self.urdf_joint_indices)] = np.asarray(self.signs) * np.asarray(joint_pos_spec) + np.asarray(
            self.offsets
        )
        return out

    def joint_velocities_to_urdf(self, joint_vel_spec: np.ndarray) -> np.ndarray:
        """Array indexed by URDF joint index (fixed joints 0) from spec-order velocities."""
        out = np.zeros(self.n_urdf_joints)
        out[list(self.urdf_joint_indices)] = np.asarray(self.signs) * np.asarray(joint_vel_spec)
        return out

    def torques_to_urdf(self, torques_spec: np.ndarray) -> tuple[list[int], list[float]]:
        """(URDF joint indices, torques) for ``setJointMotorControlArray`` from spec-order torques.

        A sign flip of the axis flips the torque too (power tau * qdot is frame independent).
        """
        tau = np.asarray(self.signs) * np.asarray(torques_spec, dtype=float)
        return list(self.urdf_joint_indices), [float(t) for t in tau]

    def jacobian_to_spec(self, joint_jacobian: np.ndarray) -> np.ndarray:
        """(3, n_spec) d position / d q_spec from ``calculateJacobian``'s joint columns (DoF order)."""
        return np.asarray(joint_jacobian)[:, list(self.jacobian_columns)] * np.asarray(self.signs)

    def base_rotation_inertial(self) -> np.ndarray:
        """Rotation of PyBullet's base (inertial) frame relative to the trunk frame."""
        return quat_to_matrix(xyzw_to_wxyz(np.asarray(self.base_inertial_quat_xyzw)), normalize=True)


@dataclass(frozen=True)
class PyBulletState:
    """A state in PyBullet's terms: what ``resetBasePositionAndOrientation`` & co. take."""

    base_pos: np.ndarray
    base_quat_xyzw: np.ndarray
    base_lin_vel_world: np.ndarray
    base_ang_vel_world: np.ndarray
    joint_pos_urdf: np.ndarray
    joint_vel_urdf: np.ndarray


def pybullet_to_mujoco(
    base_pos: Sequence[float],
    base_quat_xyzw: Sequence[float],
    base_lin_vel_world: Sequence[float],
    base_ang_vel_world: Sequence[float],
    joint_pos_urdf: Sequence[float],
    joint_vel_urdf: Sequence[float],
    mapping: PyBulletMapping,
) -> tuple[np.ndarray, np.ndarray]:
    """PyBullet's base (inertial-frame) pose/velocity and URDF-indexed joints -> our (qpos, qvel).

    qpos = [trunk origin xyz, trunk quat wxyz, joints in spec order];
    qvel = [trunk origin linear velocity (world), angular velocity (trunk frame), joint velocities].
    """
    quat_com = xyzw_to_wxyz(np.asarray(base_quat_xyzw, dtype=float))
    quat_in = xyzw_to_wxyz(np.asarray(mapping.base_inertial_quat_xyzw))
    quat = quat_multiply(quat_com, quat_conjugate(quat_in))
    quat = quat / np.linalg.norm(quat)
    rot = quat_to_matrix(quat, normalize=True)
    omega = np.asarray(base_ang_vel_world, dtype=float)
    lever = -rot @ np.asarray(mapping.base_inertial_pos)  # centre of mass -> trunk origin (world)
    pos = np.asarray(base_pos, dtype=float) + lever
    lin_vel = np.asarray(base_lin_vel_world, dtype=float) + np.cross(omega, lever)
    layout = mapping.layout
    qpos, qvel = np.empty(layout.nq), np.empty(layout.nv)
    qpos[as_index(layout.base_pos)] = pos
    qpos[as_index(layout.base_quat)] = quat
    qpos[as_index(layout.joint_pos)] = mapping.joint_positions_to_spec(joint_pos_urdf)
    qvel[as_index(layout.base_lin_vel)] = lin_vel
    qvel[as_index(layout.base_ang_vel)] = rot.T @ omega
    qvel[as_index(layout.joint_vel)] = mapping.joint_velocities_to_spec(joint_vel_urdf)
    return qpos, qvel


def mujoco_to_pybullet(qpos: np.ndarray, qvel: np.ndarray, mapping: PyBulletMapping) -> PyBulletState:
    """Inverse of :func:`pybullet_to_mujoco`: our (qpos, qvel) -> what PyBullet's reset calls take."""
    qpos = np.asarray(qpos, dtype=float)
    qvel = np.asarray(qvel, dtype=float)
    layout = mapping.layout
    quat = qpos[as_index(layout.base_quat)] / np.linalg.norm(qpos[as_index(layout.base_quat)])
    rot = quat_to_matrix(quat, normalize=True)
    quat_com = quat_multiply(quat, xyzw_to_wxyz(np.asarray(mapping.base_inertial_quat_xyzw)))
    omega = rot @ qvel[as_index(layout.base_ang_vel)]
    lever = rot @ np.asarray(mapping.base_inertial_pos)  # trunk origin -> centre of mass (world)
    return PyBulletState(
        base_pos=qpos[as_index(layout.base_pos)] + lever,
        base_quat_xyzw=wxyz_to_xyzw(quat_com / np.linalg.norm(quat_com)),
        base_lin_vel_world=qvel[as_index(layout.base_lin_vel)] + np.cross(omega, lever),
        base_ang_vel_world=omega,
        joint_pos_urdf=mapping.joint_positions_to_urdf(qpos[as_index(layout.joint_pos)]),
        joint_vel_urdf=mapping.joint_velocities_to_urdf(qvel[as_index(layout.joint_vel)]),
    )

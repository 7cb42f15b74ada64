"""The robot spec: every physical fact about a robot that the rest of the package reads.

Environments, datasets and controllers read joint names, limits and gains from here
(by name), never from literals, so a new robot is one spec plus one MJCF file.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mushroom_loco.registry import UnknownNameError

# Size of the base's MuJoCo free joint in qpos (x y z qw qx qy qz) and qvel (v_world, w_body).
FREE_NQ = 7
FREE_NV = 6


class UnknownRobotError(UnknownNameError):
    """Raised for a robot name that has no spec; the message lists the valid names."""


@dataclass(frozen=True)
class LegGeometry:
    """Kinematics of a 3-DoF quadruped leg (abduction about x, thigh and knee about y).

    hip_offsets: abduction-joint origins in the base frame, per leg; abduction_offsets: y offset
    from the abduction joint to the thigh joint, per leg (left +, right −); thigh_length and
    calf_length: knee-to-thigh and foot-to-knee distances along −z at zero angles; foot_radius.
    """

    hip_offsets: tuple[tuple[float, float, float], ...]
    abduction_offsets: tuple[float, ...]
    thigh_length: float
    calf_length: float
    foot_radius: float


@dataclass(frozen=True)
class RobotSpec:
    """Facts of one robot; tuples keep the dataclass hashable and immutable.

    Attributes:
        name: short registry name ("a1").
        mjcf_path: path of the MJCF shipped inside the package.
        base_body: name of the floating base body (the free joint's body).
        joint_names: actuated hinge names in actuator order.
        default_pose: joint positions of the standing pose, in ``joint_names`` order.
        default_base_height: base z (m) when standing in ``default_pose`` on flat ground.
        joint_ranges: (low, high) per joint in rad.
        torque_limits: peak motor torque per joint in N·m (torque-mode action scale).
        velocity_limits: peak joint speed per joint in rad/s.
        kp: PD position-actuator stiffness per joint (N·m/rad).
        kd: PD damping per joint (N·m·s/rad); position actuators use the joint damping.
        position_force_limits: force range of the PD position actuators per joint (N·m).
        feet: names of the foot sites, in leg order.
        foot_bodies: names of the bodies that carry the foot geoms, in leg order.
        foot_geoms: names of the foot collision geoms, in leg order.
        mass: total mass in kg.
        hand_bodies: bodies of the hands (humanoids), in left/right order; empty for quadrupeds.
        force_sites: sites where external perturbation forces are applied (e.g. wrists, hands).
        armature: reflected rotor inertia per joint (kg·m²) where the gains derive from it.
        legs: leg kinematics for analytic IK (quadrupeds), None otherwise.
    """

    name: str
    mjcf_path: Path
    base_body: str
    joint_names: tuple[str, ...]
    default_pose: tuple[float, ...]
    default_base_height: float
    joint_ranges: tuple[tuple[float, float], ...]
    torque_limits: tuple[float, ...]
    velocity_limits: tuple[float, ...]
    kp: tuple[float, ...]
    kd: tuple[float, ...]
    position_force_limits: tuple[float, ...]
    feet: tuple[str, ...]
    foot_bodies: tuple[str, ...]
    foot_geoms: tuple[str, ...]
    mass: float
    hand_bodies: tuple[str, ...] = ()
    force_sites: tuple[str, ...] = ()
    armature: tuple[float, ...] = ()
    legs: LegGeometry | None = None

    def __post_init__(self) -> None:
        n = len(self.joint_names)
        per_joint = {
            "default_pose": self.default_pose,
            "joint_ranges": self.joint_ranges,
            "torque_limits": self.torque_limits,
            "velocity_limits": self.velocity_limits,
            "kp": self.kp,
            "kd": self.kd,
            "position_force_limits": self.position_force_limits,
        }
        if self.armature:
            per_joint["armature"] = self.armature
        for field, values in per_joint.items():
            if len(values) != n:
                raise ValueError(
                    f"RobotSpec {self.name!r}: {field} has {len(values)} entries, "
                    f"expected one per joint ({n})"
                )
        if not (len(self.feet) == len(self.foot_bodies) == len(self.foot_geoms)):
            raise ValueError(f"RobotSpec {self.name!r}: feet, foot_bodies, foot_geoms differ in length")

    @property
    def n_joints(self) -> int:
        return len(self.joint_names)

    @property
    def nq(self) -> int:
        """Generalized positions: free joint (x y z qw qx qy qz) plus one per hinge."""
        return FREE_NQ + self.n_joints

    @property
    def nv(self) -> int:
        """Generalized velocities: free joint (3 linear world, 3 angular body) plus hinges."""
        return FREE_NV + self.n_joints

    @property
    def default_qpos(self) -> np.ndarray:
        """Standing configuration at the origin with identity orientation."""
        return np.concatenate([[0.0, 0.0, self.default_base_height, 1.0, 0.0, 0.0, 0.0], self.default_pose])

    @property
    def joint_low(self) -> np.ndarray:
        return np.array([r[0] for r in self.joint_ranges])

    @property
    def joint_high(self) -> np.ndarray:
        return np.array([r[1] for r in self.joint_ranges])

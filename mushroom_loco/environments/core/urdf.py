"""A compiled floating-base MuJoCo model as URDF, for a second physics engine (PyBullet).

Written from the ``MjModel`` (after our model building: the same masses, inertias, joint ranges and
collision shapes the MuJoCo envs simulate), so the two engines get one robot: one link per body
with its mass, centre of mass and full inertia tensor in the link frame; one revolute joint per
hinge (axis, range, effort from the actuator's range); collision geometry from the geoms that can
collide (box, sphere, capsule, cylinder); each site of ``sites`` (the feet) as a fixed child link,
so forward kinematics can be compared point by point. What URDF cannot say is returned beside it
(``JointDynamics``: damping, dry friction, armature) for the engine to apply itself.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

_GEOM_TYPES = {
    mujoco.mjtGeom.mjGEOM_BOX: "box",
    mujoco.mjtGeom.mjGEOM_SPHERE: "sphere",
    mujoco.mjtGeom.mjGEOM_CAPSULE: "capsule",
    mujoco.mjtGeom.mjGEOM_CYLINDER: "cylinder",
}


class UrdfConversionError(ValueError):
    """A model part URDF (or this converter) cannot express: a non-hinge joint below the base, a mesh."""


@dataclass(frozen=True)
class JointDynamics:
    """Per hinge (URDF joint order = MuJoCo joint order): what the engine adds to the torques."""

    names: tuple[str, ...]
    damping: np.ndarray  # N·m·s/rad, MuJoCo's dof_damping
    frictionloss: np.ndarray  # N·m, MuJoCo's dry joint friction
    armature: np.ndarray  # kg·m², rotor inertia PyBullet has no field for


def _origin(pos: np.ndarray, quat_wxyz: np.ndarray) -> str:
    with warnings.catch_warnings():  # at gimbal lock scipy folds the angles; the rotation is the same
        warnings.simplefilter("ignore", UserWarning)
        rpy = Rotation.from_quat(np.roll(quat_wxyz, -1)).as_euler("xyz")  # URDF rpy: fixed axes x, y, z
    return f'<origin xyz="{" ".join(f"{v:.10g}" for v in pos)}" rpy="{" ".join(f"{v:.10g}" for v in rpy)}"/>'


def _inertial(model: mujoco.MjModel, body: int) -> str:
    rot = Rotation.from_quat(np.roll(model.body_iquat[body], -1)).as_matrix()
    tensor = rot @ np.diag(model.body_inertia[body]) @ rot.T  # principal axes -> the link frame
    ixx, iyy, izz = np.diag(tensor)
    ixy, ixz, iyz = tensor[0, 1], tensor[0, 2], tensor[1, 2]
    return (
        f"<inertial>{_origin(model.body_ipos[body], np.array([1.0, 0, 0, 0]))}"
        f'<mass value="{model.body_mass[body]:.10g}"/>'
        f'<inertia ixx="{ixx:.10g}" ixy="{ixy:.10g}" ixz="{ixz:.10g}" iyy="{iyy:.10g}" '
        f'iyz="{iyz:.10g}" izz="{izz:.10g}"/></inertial>'
    )


def _collisions(model: mujoco.MjModel, body: int) -> str:
    out = []
    for geom in np.flatnonzero(model.geom_bodyid == body):
        if model.geom_contype[geom] == 0 and model.geom_conaffinity[geom] == 0:
            continue  # visual only
        kind = _GEOM_TYPES.get(int(model.geom_type[geom]))
        if kind is None:
            raise UrdfConversionError(
                f"geom {model.geom(geom).name!r} of body {model.body(body).name!r} is of a type URDF "
                "export does not write (box, sphere, capsule, cylinder only)"
            )
        size = model.geom_size[geom]
        shape = {
            "box": f'<box size="{2 * size[0]:.10g} {2 * size[1]:.10g} {2 * size[2]:.10g}"/>',
            "sphere": f'<sphere radius="{size[0]:.10g}"/>',
            "capsule": f'<capsule radius="{size[0]:.10g}" length="{2 * size[1]:.10g}"/>',
            "cylinder": f'<cylinder radius="{size[0]:.10g}" length="{2 * size[1]:.10g}"/>',
        }[kind]
        name = quoteattr(model.geom(geom).name or f"geom{geom}")
        out.append(
            f"<collision name={name}>{_origin(model.geom_pos[geom], model.geom_quat[geom])}"
            f"<geometry>{shape}</geometry></collision>"
        )
    return "".join(out)


def model_to_urdf(
    model: mujoco.MjModel, base_body: str, sites: tuple[str, ...] = ()
) -> tuple[str, JointDynamics]:
    """URDF text of the tree under ``base_body`` (a free-joint body) and the hinges' dynamics."""
    base = model.body(base_body).id
    links, joints, names = [], [], []
    damping, friction, armature = [], [], []
    for body in range(base, model.nbody):
        if body != base and not _under(model, body, base):
            continue
        name = model.body(body).name
        links.append(
            f"<link name={quoteattr(name)}>{_inertial(model, body)}{_collisions(model, body)}</link>"
        )
        if body == base:
            continue
        if (
            model.body_jntnum[body] != 1
            or model.jnt_type[model.body_jntadr[body]] != mujoco.mjtJoint.mjJNT_HINGE
        ):
            raise UrdfConversionError(f"body {name!r} needs exactly one hinge joint for URDF export")
        joint = model.body_jntadr[body]
        dof = model.jnt_dofadr[joint]
        jname = model.joint(joint).name
        if np.any(model.jnt_pos[joint] != 0):
            raise UrdfConversionError(f"joint {jname!r} is not at its body's origin")
        low, high = model.jnt_range[joint] if model.jnt_limited[joint] else (-np.pi, np.pi)
        actuators = np.flatnonzero((model.actuator_trnid[:, 0] == joint) & (model.actuator_trntype == 0))
        effort = float(np.abs(model.actuator_ctrlrange[actuators]).max()) if len(actuators) else 0.0
        axis = " ".join(f"{v:.10g}" for v in model.jnt_axis[joint])
        joints.append(
            f'<joint name={quoteattr(jname)} type="revolute">'
            f"<parent link={quoteattr(model.body(model.body_parentid[body]).name)}/>"
            f"<child link={quoteattr(name)}/>{_origin(model.body_pos[body], model.body_quat[body])}"
            f'<axis xyz="{axis}"/><limit lower="{low:.10g}" upper="{high:.10g}" effort="{effort:.10g}" '
            f'velocity="100"/></joint>'
        )
        names.append(jname)
        damping.append(model.dof_damping[dof])
        friction.append(model.dof_frictionloss[dof])
        armature.append(model.dof_armature[dof])
    for site_name in sites:
        site = model.site(site_name).id
        parent = model.body(model.site_bodyid[site]).name
        links.append(  # a massless frame: PyBullet reports its pose, it adds nothing to the dynamics
            f'<link name={quoteattr(site_name)}><inertial><mass value="0"/>'
            '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>'
        )
        joints.append(
            f'<joint name={quoteattr(site_name + "_fixed")} type="fixed"><parent link={quoteattr(parent)}/>'
            f"<child link={quoteattr(site_name)}/>"
            f"{_origin(model.site_pos[site], model.site_quat[site])}</joint>"
        )
    text = (
        '<?xml version="1.0"?>\n<robot name="mushroom_loco">\n' + "\n".join(links + joints) + "\n</robot>\n"
    )
    return text, JointDynamics(tuple(names), np.array(damping), np.array(friction), np.array(armature))


def _under(model: mujoco.MjModel, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = model.body_parentid[body]
    return False

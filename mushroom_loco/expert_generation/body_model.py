"""The single rigid body the MPC plans with: total mass and the composite inertia of the whole
robot at its standing pose about the centre of mass, in the base frame, from our MJCF."""

from __future__ import annotations

import mujoco
import numpy as np

from mushroom_loco.robots import RobotSpec


def rigid_body_model(robot: RobotSpec) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, 3×3 inertia in the base frame about the CoM, CoM offset from the base origin in the
    base frame) with the legs at the default pose."""
    model = mujoco.MjModel.from_xml_path(str(robot.mjcf_path))
    data = mujoco.MjData(model)
    data.qpos[:] = robot.default_qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    base = model.body(robot.base_body).id
    bodies = [b for b in range(1, model.nbody) if _descends_from(model, b, base)]
    mass = float(sum(model.body_mass[b] for b in bodies))
    com = sum(model.body_mass[b] * data.xipos[b] for b in bodies) / mass
    inertia = np.zeros((3, 3))
    for b in bodies:
        rot = data.ximat[b].reshape(3, 3)
        r = data.xipos[b] - com
        inertia += rot @ np.diag(model.body_inertia[b]) @ rot.T + model.body_mass[b] * (
            r @ r * np.eye(3) - np.outer(r, r)
        )
    base_rot = data.xmat[base].reshape(3, 3)
    return mass, base_rot.T @ inertia @ base_rot, base_rot.T @ (com - data.xpos[base])


def _descends_from(model: mujoco.MjModel, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = model.body_parentid[body]
    return False

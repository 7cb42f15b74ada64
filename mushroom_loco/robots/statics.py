"""Static stance torques: what the joints must push so the feet carry the body's weight.

Low PD gains such as the APEX study's kp 20 on the Go2 cannot hold the stand pose on their
own (the base sags ~0.1 m); a standing controller adds this feed-forward to the PD law.
"""

from __future__ import annotations

import mujoco
import numpy as np

from mushroom_loco.robots.spec import RobotSpec


def stance_torques(model: mujoco.MjModel, data: mujoco.MjData, robot: RobotSpec) -> np.ndarray:
    """Joint torques (spec order) that balance gravity with the weight shared equally by the feet.

    Static equilibrium: τ = b(q) − Σ_i J_i(q)ᵀ f_i with f_i = (0, 0, m g / n_feet) at each foot
    site and b the bias forces (gravity at rest). Evaluated at the state in ``data``.
    """
    mujoco.mj_forward(model, data)
    weight = float(model.body_subtreemass[model.body(robot.base_body).id] * -model.opt.gravity[2])
    force = np.array([0.0, 0.0, weight / len(robot.feet)])
    jacp = np.zeros((3, model.nv))
    generalized = data.qfrc_bias.copy()
    for site in robot.feet:
        mujoco.mj_jacSite(model, data, jacp, None, model.site(site).id)
        generalized -= jacp.T @ force
    dofs = [int(model.joint(name).dofadr[0]) for name in robot.joint_names]
    return generalized[dofs]

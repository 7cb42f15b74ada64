"""Kinematic walking references for the Unitree G1: footstep plan, ZMP preview control of the CoM
(cart-table model), swing-foot trajectories and whole-body IK on the MuJoCo model, written as
validated :class:`~mushroom_loco.datasets.TrajectoryDataset` clips; see :mod:`.checks` for the
physical checks (multibody ZMP, foot slide, self-collision, IK error).

    from mushroom_loco.expert_generation.biped import WalkPlan, generate_walk
    ds = generate_walk(WalkPlan(step_length=0.25, step_duration=0.5, n_steps=24), rate=30.0)
"""

from .footsteps import ARM_MODES, WalkPlan, plan_footsteps
from .generator import GOAL_NAMES, WalkResult, generate, generate_walk

__all__ = ["ARM_MODES", "GOAL_NAMES", "WalkPlan", "WalkResult", "generate", "generate_walk", "plan_footsteps"]

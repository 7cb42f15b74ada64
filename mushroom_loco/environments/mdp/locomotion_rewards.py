"""Reward terms of velocity-command locomotion and reference imitation (APEX, Table 4).

Registered in ``REWARD_TERMS``; weights and groups are the task's choice (see unitree_go2.py).
Velocity terms read the command (the goal: vx, vy in the heading frame, ωz) from the view;
imitation terms read a ``ReferenceMotion`` hook passed as a parameter.

  lin_vel_tracking          exp(−‖v*_xy − v_xy‖² / σ), heading frame, σ 0.25 (legged_gym)
  ang_vel_tracking          exp(−(ω*_z − ω_z)² / σ)
  feet_slip                 Σ_feet contact · ‖v_foot,xy‖ (negative weight)
  body_height               (h − h*)², h* fixed or the reference's height (negative weight)
  ang_vel_xy                ‖ω_xy‖² of the base (negative weight)
  stumble                   1 where a foot pushes sideways more than 5× its normal load: a foot
                            striking a riser or an obstacle's side (legged_gym's; negative weight)
  joint_acceleration        ‖(q̇_t − q̇_{t−1}) / dt‖² (negative weight; keeps q̇_{t−1} per world)
  imitation_joint_angles    exp(−mean_j (q_j − q_ref,j)² / σ), σ 0.01
  imitation_foot_positions  exp(−Σ_feet ‖p − p_ref‖² / σ), feet relative to the base in the
                            heading frame, σ 0.01
  imitation_orientation     exp(−‖quat − quat_ref‖² / σ), σ 0.5 (the APEX authors' code)
  imitation_foot_contacts   mean_feet 1[contact = the clip's contact] (not APEX's: the pace's rear
                            feet lift 2.6-2.8 cm in its clip, which the foot-position term barely sees)
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mushroom_loco.environments.mdp.rewards import REWARD_TERMS, RewardContext, RewardTerm

if TYPE_CHECKING:
    from mushroom_loco.environments.motion.reference import ReferenceMotion


class LinearVelocityTracking(RewardTerm):
    def __init__(self, sigma: float = 0.25) -> None:
        self.sigma = sigma

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        err = ctx.target_velocity_xy - ctx.base_velocity_xy
        return np.exp(-(err * err).sum(axis=-1) / self.sigma)


class AngularVelocityTracking(RewardTerm):
    def __init__(self, sigma: float = 0.25) -> None:
        self.sigma = sigma

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        view = ctx.view
        err = view.goal[:, 2] - view.qvel[:, view.layout.base_ang_vel[2]]
        return np.exp(-err * err / self.sigma)


class FeetSlip(RewardTerm):
    def __call__(self, ctx: RewardContext) -> np.ndarray:
        view = ctx.view
        speed = np.linalg.norm(view.foot_velocities[:, :, :2], axis=-1)
        return np.sum(view.foot_contacts * speed, axis=-1)


class BodyHeight(RewardTerm):
    """(h − h*)²; h* is ``target`` (m) or, with ``reference``, the clip's height at the frame."""

    def __init__(self, target: float = 0.28, reference: ReferenceMotion | None = None) -> None:
        self.target, self.reference = target, reference

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        height = ctx.view.base_height  # above the ground under the base
        target = (
            self.target if self.reference is None else self.reference.base_height[self.reference.scored_frame]
        )
        return (height - target) ** 2


class BaseAngularVelocityXY(RewardTerm):
    def __call__(self, ctx: RewardContext) -> np.ndarray:
        view = ctx.view
        return np.sum(view.qvel[:, view.layout.base_ang_vel[:2]] ** 2, axis=-1)


class Stumble(RewardTerm):
    """legged_gym's stumble: 1 in the worlds where a foot's horizontal contact force exceeds
    ``ratio`` times its vertical one (world frame), as when a swing foot hits a step's riser; a foot
    standing on a slope is not stumbling (its reaction carries the weight, vertically)."""

    def __init__(self, ratio: float = 5.0) -> None:
        self.ratio = ratio

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        forces = ctx.view.foot_forces
        sideways = np.linalg.norm(forces[..., :2], axis=-1) > self.ratio * np.abs(forces[..., 2])
        return np.any(sideways, axis=-1).astype(float)


class JointAcceleration(RewardTerm):
    def bind(self, n_worlds: int, n_feet: int) -> None:
        self._previous = None

    def reset(self, worlds: np.ndarray) -> None:
        if self._previous is not None:
            self._previous[worlds] = np.nan  # the first step of an episode has no acceleration

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        joint_vel = ctx.view.qvel[:, ctx.view.layout.joint_vel]
        if self._previous is None:
            self._previous = np.full_like(joint_vel, np.nan)
        acc = (joint_vel - self._previous) / ctx.dt
        value = np.where(np.isnan(acc), 0.0, acc * acc).sum(axis=-1)
        self._previous = np.where(ctx.active[:, None], joint_vel, self._previous)
        return value


class ImitationJointAngles(RewardTerm):
    def __init__(self, reference: ReferenceMotion, sigma: float = 0.01) -> None:
        self.reference, self.sigma = reference, sigma

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        err = (
            ctx.view.qpos[:, ctx.view.layout.joint_pos]
            - self.reference.joint_pos[self.reference.scored_frame]
        )
        return np.exp(-np.mean(err * err, axis=-1) / self.sigma)


class ImitationFootPositions(RewardTerm):
    def __init__(self, reference: ReferenceMotion, sigma: float = 0.01) -> None:
        self.reference, self.sigma = reference, sigma

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        view = ctx.view
        feet = view.site_positions(view.robot.feet) - view.qpos[:, view.layout.base_pos][:, None, :]
        err = view.to_heading(feet) - self.reference.feet_heading[self.reference.scored_frame]
        return np.exp(-np.sum(err * err, axis=(1, 2)) / self.sigma)


class ImitationOrientation(RewardTerm):
    def __init__(self, reference: ReferenceMotion, sigma: float = 0.5) -> None:
        self.reference, self.sigma = reference, sigma

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        quat = ctx.view.qpos[:, ctx.view.layout.base_quat]
        reference = self.reference.base_quat[self.reference.scored_frame]
        sign = np.where(np.sum(quat * reference, axis=-1) < 0.0, -1.0, 1.0)[:, None]  # q and −q agree
        err = quat - sign * reference
        return np.exp(-np.sum(err * err, axis=-1) / self.sigma)


class ImitationFootContacts(RewardTerm):
    """The fraction of feet whose contact state is the clip's at the scored frame: pays for the
    footfall pattern itself, which position terms with σ 0.01 m² hardly see for low swings."""

    def __init__(self, reference: ReferenceMotion) -> None:
        self.reference = reference

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        wanted = self.reference.foot_contacts[self.reference.scored_frame]
        return np.mean(ctx.view.foot_contacts == wanted, axis=-1)


for _name, _factory in {
    "lin_vel_tracking": LinearVelocityTracking,
    "ang_vel_tracking": AngularVelocityTracking,
    "feet_slip": FeetSlip,
    "body_height": BodyHeight,
    "ang_vel_xy": BaseAngularVelocityXY,
    "stumble": Stumble,
    "joint_acceleration": JointAcceleration,
    "imitation_joint_angles": ImitationJointAngles,
    "imitation_foot_positions": ImitationFootPositions,
    "imitation_foot_contacts": ImitationFootContacts,
    "imitation_orientation": ImitationOrientation,
}.items():
    REWARD_TERMS.register(_name, _factory)

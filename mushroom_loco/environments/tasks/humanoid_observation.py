"""Observation terms of MimicKit's humanoid AMP / ADD environments (the MAP study's G1), registered
beside the others in ``OBSERVATION_TERMS``.

MimicKit observes the character relative to its heading (yaw-only) frame, so that a policy is
invariant to where it walks and which way it faces:

  root_rotation_heading_6d   H⁻¹R, the base rotation relative to the heading, first two columns (6)
  base_ang_vel_heading       base angular velocity in the heading frame (3)
  key_bodies_heading         the feet sites and the hand bodies relative to the base, heading frame
                             (3·(n_feet + n_hands)): MimicKit's key bodies of the G1 are its feet and
                             hands
  reference_diff_hands       ADD's differential vector for the hands: the reference's hands relative
                             to its root in its heading frame minus the robot's (3·n_hands)
  reference_diff_rotation_heading   H_ref⁻¹R_ref − H⁻¹R (6): the root's tilt error without its
                             heading, for tasks that steer away from the clip's own heading
"""

from __future__ import annotations

import numpy as np

from mushroom_loco.environments.mdp.observation import observation_term
from mushroom_loco.environments.motion.tracking import TRACKING_STATE, six_d
from mushroom_loco.kinematics.view import StateView


def _relative_heading(view: StateView) -> np.ndarray:
    return np.einsum("nji,njk->nik", view.heading_rotation, view.base_rotation)


@observation_term("root_rotation_heading_6d", lambda s: 6)
def root_rotation_heading_6d(view: StateView) -> np.ndarray:
    return six_d(_relative_heading(view))


@observation_term("base_ang_vel_heading", lambda s: 3)
def base_ang_vel_heading(view: StateView) -> np.ndarray:
    world = np.einsum("nij,nj->ni", view.base_rotation, view.qvel[:, view.idx.ang_vel])
    return view.to_heading(world)


def hands_heading(view: StateView) -> np.ndarray:
    """(N, n_hands, 3) hand bodies relative to the base in the heading frame."""
    relative = view.body_positions(view.robot.hand_bodies) - view.qpos[:, view.idx.base_pos][:, None, :]
    return view.to_heading(relative)


@observation_term("key_bodies_heading", lambda s: 3 * (s.n_feet + s.n_hands))
def key_bodies_heading(view: StateView) -> np.ndarray:
    points = np.concatenate(
        [view.site_positions(view.robot.feet), view.body_positions(view.robot.hand_bodies)], axis=1
    )
    return view.to_heading(points - view.qpos[:, view.idx.base_pos][:, None, :]).reshape(view.n, -1)


def _per_clip_frame(tracking, view: StateView, name: str, term) -> np.ndarray:
    """``term`` of every frame of the tracked clip (a view of its rows), computed once and kept on
    the tracking hook under ``name``."""
    cached = getattr(tracking, name, None)
    if cached is None:
        clip = tracking.reference.clip
        cached = term(StateView(view.layout, view.robot, view.model, clip.qpos, clip.qvel))
        setattr(tracking, name, cached)
    return cached


@observation_term("reference_diff_hands", lambda s: 3 * s.n_hands)
def reference_diff_hands(view: StateView) -> np.ndarray:
    tracking = view.published(TRACKING_STATE)
    reference = _per_clip_frame(tracking, view, "_hands_heading", hands_heading)[tracking.reference.frame]
    return (reference - hands_heading(view)).reshape(view.n, -1)


@observation_term("reference_diff_rotation_heading", lambda s: 6)
def reference_diff_rotation_heading(view: StateView) -> np.ndarray:
    tracking = view.published(TRACKING_STATE)
    reference = _per_clip_frame(tracking, view, "_rotation_heading", root_rotation_heading_6d)
    return reference[tracking.reference.frame] - root_rotation_heading_6d(view)

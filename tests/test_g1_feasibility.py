"""Inverse-dynamics feasibility of the G1 reference clips (expert_generation/biped/feasibility.py):
the shipped walks need torques within the motors' limits and forces inside the friction cones;
a floating clip and one played three times too fast are rejected, naming what they need."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mushroom_loco.environments.motion.g1_clips import clip_names, reference_clip
from mushroom_loco.expert_generation.biped.feasibility import (
    FRICTION,
    InfeasibleReference,
    dynamic_feasibility,
    require_feasible,
)


@pytest.mark.parametrize("name", clip_names())
def test_the_shipped_clips_need_torques_within_the_limits_and_friction_within_the_cones(name):
    report = dynamic_feasibility(reference_clip(name))
    assert report.max_torque_ratio < 0.9, (report.max_torque_ratio, report.worst_joint)
    assert report.frames_over_limit == 0.0
    assert report.max_friction_used <= FRICTION + 1e-9
    assert report.max_base_force < 0.01 * report.weight  # the ground carries the robot's weight
    assert report.max_base_torque < 12.0  # N·m (walk_0.8's stance foot lacks ~10 N·m of yaw friction)


def test_the_box_carry_walk_is_feasible():
    report = require_feasible(reference_clip("walk_0.5"), "walk_0.5")
    assert report.feasible and 0.3 < report.max_torque_ratio < 0.9  # the hips work, within their limits
    assert 0.1 < report.max_friction_used < 0.3


def test_a_floating_clip_is_rejected_for_the_weight_nothing_carries():
    clip = reference_clip("walk_0.5")
    qpos = clip.qpos.copy()
    qpos[:, 2] += 0.3  # the stance flags still say "on the ground", the soles are 30 cm above it
    report = dynamic_feasibility(dataclasses.replace(clip, qpos=qpos))
    assert not report.feasible and report.max_base_force > 0.95 * report.weight
    with pytest.raises(InfeasibleReference, match="no stance foot can push"):
        require_feasible(dataclasses.replace(clip, qpos=qpos), "floating walk")


def test_a_clip_played_three_times_too_fast_exceeds_the_hips_limits():
    clip = reference_clip("walk_0.5")
    fast = dataclasses.replace(clip, metadata={**clip.metadata, "frequency": 3 * clip.frequency})
    report = dynamic_feasibility(fast)
    assert not report.feasible and report.max_torque_ratio > 2.0 and "hip" in report.worst_joint
    assert report.frames_over_limit > 0.3
    np.testing.assert_array_less(-1e-12, report.torque_ratio)


def test_bad_inputs_are_refused():
    clip = reference_clip("walk_0.5")
    with pytest.raises(ValueError, match="stance flags"):
        dynamic_feasibility(dataclasses.replace(clip, contacts=None))
    with pytest.raises(ValueError, match="mu > 0"):
        dynamic_feasibility(clip, mu=0.0)

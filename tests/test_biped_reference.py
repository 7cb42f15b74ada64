"""The G1 walking-reference generator: physics checks of short generated clips, plan validation,
and the shipped clip library."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from mushroom_loco.datasets import validate
from mushroom_loco.datasets.validation import velocity_consistency
from mushroom_loco.environments.motion.g1_clips import clip_names, reference_clip
from mushroom_loco.expert_generation.biped import WalkPlan, checks, generate
from mushroom_loco.expert_generation.biped import arms as arm_poses
from mushroom_loco.expert_generation.biped.library import CLIP_PLANS
from mushroom_loco.robots.g1 import G1
from mushroom_loco.rotations import quat_to_rpy

ZMP_TOLERANCE = 0.0  # m: the multibody ZMP must stay inside the support polygon (no violation at all)
SLIDE_TOLERANCE = 0.002  # m of stance-foot drift
IK_POSITION_TOLERANCE = 1e-4  # m
IK_ORIENTATION_TOLERANCE = 1e-3  # rad

SHORT = dict(n_steps=6, stand_duration=0.8)


@pytest.fixture(scope="module")
def straight():
    return generate(WalkPlan(step_length=0.25, step_duration=0.5, pelvis_height=0.72, **SHORT))


@pytest.fixture(scope="module")
def turning():
    return generate(WalkPlan(step_length=0.0, turn_rate=0.5, pelvis_height=0.72, **SHORT))


@pytest.fixture(scope="module")
def swinging():
    return generate(WalkPlan(step_length=0.25, arms="swing", pelvis_height=0.72, **SHORT))


@pytest.mark.parametrize("name", ["straight", "turning", "swinging"])
def test_zmp_stays_in_support_polygon(name, request):
    report = checks.zmp_check(request.getfixturevalue(name).dataset)
    assert report.max_violation <= ZMP_TOLERANCE, report.max_violation


def test_zmp_of_a_static_pose_is_the_com_projection():
    model = checks.g1_model()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    data.qpos[3:7] = [math.cos(0.3), 0.0, 0.0, math.sin(0.3)]  # yawed, so frames matter
    data.qpos[7] = -0.4  # asymmetric legs move the CoM off the pelvis axis
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    zeros = np.zeros((1, model.nv))
    zmp = checks.multibody_zmp(data.qpos[None].copy(), zeros, zeros)
    np.testing.assert_allclose(zmp[0], data.subtree_com[1, :2], atol=1e-9)


def test_support_distance_is_signed():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert checks.polygon_distance(np.array([0.5, 0.25]), square) == pytest.approx(-0.25)
    assert checks.polygon_distance(np.array([2.0, 2.0]), square) == pytest.approx(math.sqrt(2.0))


@pytest.mark.parametrize("name", ["straight", "turning", "swinging"])
def test_stance_feet_do_not_slide(name, request):
    report = checks.foot_slide(request.getfixturevalue(name).dataset)
    assert report.max_displacement <= SLIDE_TOLERANCE
    assert report.max_speed <= 0.02


def test_ik_reaches_its_targets(straight):
    ds = straight.dataset
    report = checks.ik_error(ds, straight.com_target, straight.feet_target, straight.feet_yaw)
    assert report.foot_position <= IK_POSITION_TOLERANCE
    assert report.foot_orientation <= IK_ORIENTATION_TOLERANCE
    assert report.com <= IK_POSITION_TOLERANCE
    assert ds.metadata["generator"]["ik_clipped_frames"] == 0
    # the stance sole sites lie on the floor, flat
    z = ds.feet_pos[..., 2][ds.contacts]
    assert np.max(np.abs(z)) <= IK_POSITION_TOLERANCE


def test_dataset_fields_and_velocities(straight):
    ds = straight.dataset
    validate(ds, G1, frequency=30.0)  # default velocity tolerance 0.3
    assert max(velocity_consistency(ds).values()) < 0.15
    assert ds.goal_names == ("lin_vel_x", "lin_vel_y", "ang_vel_z")
    walking = np.any(ds.goals != 0.0, axis=1)
    np.testing.assert_allclose(ds.goals[walking], [[0.5, 0.0, 0.0]] * int(walking.sum()))
    assert ds.feet_pos.shape == (len(ds), 2, 3) and ds.contacts.shape == (len(ds), 2)
    assert ds.contacts[0].all() and ds.contacts[-1].all()  # start and end in double support
    assert (~ds.contacts).any(axis=0).all()  # both feet swing
    np.testing.assert_allclose(ds.qpos[:, 2], 0.72)
    rpy = quat_to_rpy(ds.qpos[:, 3:7])
    assert np.max(np.abs(rpy[:, :2])) < 1e-9  # level pelvis
    distance = ds.qpos[-1, 0] - ds.qpos[0, 0]
    assert distance == pytest.approx((SHORT["n_steps"] - 1) * 0.25, abs=1e-6)


def test_other_rates_validate():
    plan = WalkPlan(step_length=0.2, n_steps=3, stand_duration=0.6, pelvis_height=0.72)
    ds = generate(plan, rate=50.0, zmp_iterations=1).dataset
    validate(ds, G1, frequency=50.0)
    assert len(ds) == int(plan.duration * 50) + 1


def test_clip_ends_where_it_started_in_joint_space(straight):
    q, v = straight.dataset.qpos, straight.dataset.qvel
    assert np.max(np.abs(q[-1, 7:] - q[0, 7:])) < 1e-4
    assert np.max(np.abs(v[-1])) < 0.01


def test_box_pose_is_held_with_hands_in_front(straight):
    ds = straight.dataset
    columns = arm_poses.qpos_indices(checks.g1_model(), arm_poses.arm_names())
    report = checks.arm_pose_check(ds, arm_poses.box_pose(), columns)
    assert report.max_joint_deviation == 0.0
    assert 0.3 <= report.min_hand_forward <= report.max_hand_forward <= 0.4
    assert 0.1 <= report.min_hand_height <= 0.25
    assert 0.2 <= report.min_hand_separation <= 0.4
    waist = arm_poses.qpos_indices(checks.g1_model(), arm_poses.waist_names())
    assert np.all(ds.qpos[:, waist] == 0.0)


def test_no_self_collision(straight, swinging):
    for result in (straight, swinging):
        report = checks.self_collision(result.dataset)
        assert report.min_distance > 0.01, report
    # hands and forearms clear the torso and each other by a margin in the box pose
    model = checks.g1_model()
    data = mujoco.MjData(model)
    data.qpos[:] = straight.dataset.qpos[0]
    mujoco.mj_kinematics(model, data)
    hands = [model.geom(f"{s}_wrist_yaw_collision").id for s in ("left", "right")]
    torso = model.geom("torso_collision").id
    for hand in hands:
        assert mujoco.mj_geomDistance(model, data, hand, torso, 1.0, None) > 0.1
    assert mujoco.mj_geomDistance(model, data, hands[0], hands[1], 1.0, None) > 0.1


def test_self_collision_check_sees_a_penetration(straight):
    ds = straight.dataset.take_rows(np.array([0]), np.array([0, 1]))
    roll = arm_poses.qpos_indices(checks.g1_model(), ("left_shoulder_roll_joint",))
    ds.qpos[0, roll] = -1.5  # left arm swung across the chest
    assert checks.self_collision(ds).min_distance < 0.0


def test_turning_in_place_turns_by_the_asked_angle(turning):
    q = turning.dataset.qpos
    yaw = np.unwrap(quat_to_rpy(q[:, 3:7])[:, 2])
    plan = turning.plan
    asked = plan.turn_rate * (plan.n_steps - 1) * plan.step_duration
    assert yaw[-1] - yaw[0] == pytest.approx(asked, abs=1e-6)
    # in place: the feet's midpoint (where the CoM stands) stays put; the pelvis, 7 cm behind the
    # CoM because of the box arms, circles around it
    mid = turning.dataset.feet_pos.mean(axis=1)
    assert np.linalg.norm(mid[-1, :2] - mid[0, :2]) < 1e-6


def test_swing_arms_counter_swing_the_legs(swinging):
    ds = swinging.dataset
    names = list(G1.joint_names)
    walking = np.any(~ds.contacts, axis=1)
    for side in ("left", "right"):
        shoulder = ds.qpos[walking, 7 + names.index(f"{side}_shoulder_pitch_joint")]
        hip = ds.qpos[walking, 7 + names.index(f"{side}_hip_pitch_joint")]
        assert np.corrcoef(shoulder, hip)[0, 1] < -0.8
        assert np.ptp(shoulder) > 0.2
        elbow = ds.qpos[:, 7 + names.index(f"{side}_elbow_joint")]
        np.testing.assert_allclose(elbow, 1.28)


@pytest.mark.parametrize(
    "change, field",
    [
        (dict(step_duration=-0.5), "step_duration"),
        (dict(step_width=0.0), "step_width"),
        (dict(arms="carry"), "arms"),
        (dict(step_length=math.nan), "step_length"),
        (dict(turn_rate=math.inf), "turn_rate"),
        (dict(double_support_fraction=1.0), "double_support_fraction"),
        (dict(n_steps=1), "n_steps"),
        (dict(step_length=0.2, direction=math.pi / 2, step_width=0.25), "step_width"),
    ],
)
def test_bad_plans_raise_naming_the_field(change, field):
    with pytest.raises(ValueError, match=f"^{field}:"):
        WalkPlan(**change)


def test_shipped_clips_load_and_validate():
    assert set(clip_names()) == set(CLIP_PLANS)
    for name in clip_names():
        ds = reference_clip(name)
        validate(ds, G1, frequency=30.0)
        plan = dataclasses.replace(CLIP_PLANS[name])
        assert ds.metadata["generator"]["plan"] == dataclasses.asdict(plan)
        assert plan.n_steps * plan.step_duration >= 12.0
        assert ds.goals is not None and ds.feet_pos is not None and ds.contacts is not None
    with pytest.raises(ValueError, match="walk_0.5"):
        reference_clip("walk_9")

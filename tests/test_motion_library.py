"""Tests of MotionLibrary (mushroom_loco.datasets.motion_library) on analytic clips and a Go2 clip.

The synthetic clip moves its root at a constant world velocity while yawing at a constant rate
under a fixed tilt, so interpolated positions and slerped orientations have exact values to
compare with; its joints are sines with the clip's duration as period, so it loops smoothly.
"""

from __future__ import annotations

import json
import pickle
import subprocess
import sys

import numpy as np
import pytest

from mushroom_loco.datasets import FORMAT_VERSION, DatasetError, MotionLibrary, TrajectoryDataset
from mushroom_loco.rotations import quat_conjugate, quat_multiply, quat_to_rotvec

FREQUENCY = 50.0
VELOCITY = np.array([0.6, -0.2])  # m/s, world frame
YAW_RATE = 0.7  # rad/s about the world z axis
TILT = 0.15  # rad, fixed roll of the body
JOINT_AMPLITUDE = 0.4  # rad


def axis_angle_quat(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    angle = np.asarray(angle, dtype=float)[..., None]
    return np.concatenate([np.cos(angle / 2), np.sin(angle / 2) * axis], axis=-1)


def analytic_state(t: np.ndarray, duration: float, n_joints: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """Exact (qpos, qvel) of the synthetic clip at times t (the first cycle, t in [0, duration])."""
    t = np.asarray(t, dtype=float)
    qpos = np.empty(t.shape + (7 + n_joints,))
    qvel = np.empty(t.shape + (6 + n_joints,))
    qpos[..., :2] = np.array([1.0, -0.5]) + t[..., None] * VELOCITY
    qpos[..., 2] = 0.3
    yaw, tilt = axis_angle_quat([0, 0, 1], 0.2 + YAW_RATE * t), axis_angle_quat([1, 0, 0], TILT)
    qpos[..., 3:7] = quat_multiply(yaw, tilt)
    w = 2 * np.pi / duration
    phases = np.arange(n_joints)
    qpos[..., 7:] = 0.1 + JOINT_AMPLITUDE * np.sin(w * t[..., None] + phases)
    qvel[..., :2] = VELOCITY
    qvel[..., 2] = 0.0
    # Body-frame angular velocity of q_z(yaw) ⊗ q_x(tilt): R_x(tilt)^T (0, 0, yaw rate).
    qvel[..., 3:6] = np.array([0.0, np.sin(TILT), np.cos(TILT)]) * YAW_RATE
    qvel[..., 6:] = JOINT_AMPLITUDE * w * np.cos(w * t[..., None] + phases)
    return qpos, qvel


def toy_dataset(
    lengths: tuple[int, ...] = (51,),
    frequency: float = FREQUENCY,
    robot: str = "toy",
    n_joints: int = 2,
    joint_names: list[str] | None = None,
) -> TrajectoryDataset:
    pieces = [analytic_state(np.arange(n) / frequency, max(n - 1, 1) / frequency, n_joints) for n in lengths]
    return TrajectoryDataset(
        qpos=np.concatenate([q for q, _ in pieces]),
        qvel=np.concatenate([v for _, v in pieces]),
        split_points=np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64),
        metadata={
            "format_version": FORMAT_VERSION,
            "robot": robot,
            "joint_names": joint_names or [f"j{i}" for i in range(n_joints)],
            "frequency": frequency,
            "source": "synthetic",
        },
    )


def same_rotation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """|<a, b>|: 1 when the unit quaternions are one rotation (q and -q)."""
    return np.abs(np.sum(a * b, axis=-1))


# --- construction -----------------------------------------------------------------------------


def test_every_trajectory_is_a_clip_with_its_duration():
    lib = MotionLibrary([toy_dataset((51, 31)), toy_dataset((11,))])
    assert lib.n_clips == 3
    np.testing.assert_allclose(lib.durations, [1.0, 0.6, 0.2], rtol=1e-15)
    assert lib.dt == 1 / FREQUENCY and lib.robot == "toy" and lib.layout.nq == 9
    np.testing.assert_array_equal(lib.probabilities, np.full(3, 1 / 3))


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"robot": "other"}, "metadata.robot"),
        ({"frequency": 25.0}, "metadata.frequency"),
        ({"n_joints": 3}, "qpos"),
        ({"joint_names": ["j1", "j0"]}, "joint_names"),
    ],
)
def test_clips_must_share_robot_layout_and_frequency(change, field):
    with pytest.raises(DatasetError) as err:
        MotionLibrary([toy_dataset(), toy_dataset(**change)])
    assert err.value.field == field
    assert "dataset 1" in str(err.value)


def test_one_frame_clip_is_refused():
    with pytest.raises(DatasetError, match=r"\(clip 1\) has 1 frame") as err:
        MotionLibrary(toy_dataset((51, 1)))
    assert err.value.field == "split_points"


@pytest.mark.parametrize(
    ("weights", "message"),
    [
        ([1.0], "one weight per clip"),
        ([1.0, -1.0], "finite and >= 0"),
        ([1.0, np.nan], "finite and >= 0"),
        ([np.inf, 1.0], "finite and >= 0"),
        ([0.0, 0.0], "not all be 0"),
    ],
)
def test_bad_weights(weights, message):
    with pytest.raises(ValueError, match=message):
        MotionLibrary(toy_dataset((51, 31)), weights=weights)


def test_loop_needs_one_flag_per_clip():
    with pytest.raises(ValueError, match="one bool per clip"):
        MotionLibrary(toy_dataset((51, 31)), loop=[True])


# --- interpolation ----------------------------------------------------------------------------


@pytest.mark.parametrize("loop", [True, False])
def test_exact_at_frames(loop):
    ds = toy_dataset((51, 31))
    lib = MotionLibrary(ds, loop=loop)
    for clip, sl in enumerate(ds.trajectory_slices()):
        # Frame L - 1 of a looping clip is frame 0 of the next cycle, so it is left out there.
        k = np.arange(sl.stop - sl.start - (1 if loop else 0))
        qpos, qvel = lib.state(np.full(k.shape, clip), k * lib.dt)
        np.testing.assert_array_equal(qpos, ds.qpos[sl][k])  # bit for bit
        np.testing.assert_array_equal(qvel, ds.qvel[sl][k])


def test_slerp_midpoint_on_the_short_arc_and_unit_norm():
    q0 = quat_multiply(axis_angle_quat([0, 0, 1], 0.3), axis_angle_quat([1, 0, 0], 0.2))
    axis = np.array([0.3, -0.5, 0.8])
    q1 = quat_multiply(q0, axis_angle_quat(axis, 1.2))
    qpos = np.zeros((2, 7))
    qpos[:, 2] = 0.3
    # The sign flip must not send slerp the long way round; the norm (valid to 1e-5) is restored.
    qpos[0, 3:7], qpos[1, 3:7] = q0 * (1 + 3e-6), -q1
    ds = toy_dataset((2,), n_joints=0).replace(qpos=qpos, qvel=np.zeros((2, 6)))
    lib = MotionLibrary(ds, loop=False)
    mid, _ = lib.state(0, lib.dt / 2)
    expected = quat_multiply(q0, axis_angle_quat(axis, 0.6))
    assert same_rotation(mid[3:7], expected) == pytest.approx(1.0, abs=1e-12)
    quats, _ = lib.state(np.zeros(101, dtype=int), np.linspace(0, lib.dt, 101))
    np.testing.assert_allclose(np.linalg.norm(quats[:, 3:7], axis=1), 1.0, atol=1e-14)
    # Rotation angle from q0 grows linearly with time (constant rate along the short arc).
    angles = np.linalg.norm(quat_to_rotvec(quat_multiply(quat_conjugate(q0), quats[:, 3:7])), axis=1)
    np.testing.assert_allclose(angles, np.linspace(0, 1.2, 101), atol=1e-12)


def test_interpolated_states_follow_the_analytic_motion():
    ds = toy_dataset()
    lib = MotionLibrary(ds, loop=False)
    t = np.random.default_rng(0).uniform(0, lib.durations[0], 500)
    qpos, qvel = lib.state(np.zeros(t.shape, dtype=int), t)
    exact_pos, exact_vel = analytic_state(t, lib.durations[0])
    # Linear motion and a constant-rate rotation are reproduced exactly by lerp and slerp.
    np.testing.assert_allclose(qpos[:, :3], exact_pos[:, :3], atol=1e-12)
    np.testing.assert_allclose(same_rotation(qpos[:, 3:7], exact_pos[:, 3:7]), 1.0, atol=1e-12)
    np.testing.assert_allclose(qvel[:, :6], exact_vel[:, :6], atol=1e-12)
    # Sines: the linear interpolation error is at most |x''| dt^2 / 8.
    w = 2 * np.pi / lib.durations[0]
    assert np.max(np.abs(qpos[:, 7:] - exact_pos[:, 7:])) <= JOINT_AMPLITUDE * w**2 * lib.dt**2 / 8


def test_interpolated_velocities_match_finite_differences_of_positions():
    lib = MotionLibrary(toy_dataset(), loop=False)
    rng = np.random.default_rng(1)
    frames = rng.integers(0, 50, 300)
    t = (frames + rng.uniform(0.1, 0.8, 300)) * lib.dt
    h = 0.1 * lib.dt  # t and t + h lie in one segment
    ids = np.zeros(t.shape, dtype=int)
    (q_a, v_a), (q_b, _) = lib.state(ids, t), lib.state(ids, t + h)
    lin = (q_b[:, :3] - q_a[:, :3]) / h
    ang = quat_to_rotvec(quat_multiply(quat_conjugate(q_a[:, 3:7]), q_b[:, 3:7])) / h  # body frame
    np.testing.assert_allclose(lin, v_a[:, :3], atol=1e-9)
    np.testing.assert_allclose(ang, v_a[:, 3:6], atol=1e-9)
    # Joints: the segment's slope and the interpolated velocity differ by at most |x''| dt.
    w = 2 * np.pi / lib.durations[0]
    joint_fd = (q_b[:, 7:] - q_a[:, 7:]) / h
    assert np.max(np.abs(joint_fd - v_a[:, 6:])) <= JOINT_AMPLITUDE * w**2 * lib.dt


def test_looping_root_is_continuous_across_the_wrap():
    lib = MotionLibrary(toy_dataset(), loop=True)
    period, eps = lib.durations[0], 1e-4
    (before, _), (after, _) = lib.state(0, period - eps), lib.state(0, period + eps)
    np.testing.assert_allclose(after[:2] - before[:2], 2 * eps * VELOCITY, atol=1e-12)
    assert np.max(np.abs(after[7:] - before[7:])) <= JOINT_AMPLITUDE * 2 * np.pi / period * 2 * eps
    # Any cycle, negative ones included: the root keeps moving at VELOCITY from where it started.
    t = np.array([-2.3, -0.7, -eps, 0.4, 2.5, 3.0 + eps, 7.2]) * period
    qpos, qvel = lib.state(np.zeros(t.shape, dtype=int), t)
    np.testing.assert_allclose(qpos[:, :2], np.array([1.0, -0.5]) + t[:, None] * VELOCITY, atol=1e-12)
    in_cycle, _ = lib.state(np.zeros(t.shape, dtype=int), t - np.floor(t / period) * period)
    np.testing.assert_allclose(qpos[:, 2:], in_cycle[:, 2:], atol=1e-12)
    np.testing.assert_array_equal(qvel[:, :2], np.broadcast_to(VELOCITY, (len(t), 2)))


def test_clamped_clip_holds_its_end_frames():
    ds = toy_dataset((51, 31))
    lib = MotionLibrary(ds, loop=[True, False])
    end = lib.durations[1]
    qpos, qvel = lib.state(1, np.array([end + 5.0, end, -3.0, 0.0]))
    rows = [81, 81, 51, 51]  # clip 1 is rows 51..81
    np.testing.assert_allclose(qpos, ds.qpos[rows], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(qvel, ds.qvel[rows])
    # Clip 0 still loops: past its end it is in its second cycle, not held.
    assert lib.state(0, lib.durations[0] + 0.5)[0][0] > ds.qpos[50, 0]


def test_non_finite_times_and_unknown_clips_are_refused():
    lib = MotionLibrary(toy_dataset())
    with pytest.raises(ValueError, match="finite"):
        lib.state(0, np.nan)
    with pytest.raises(ValueError, match=r"\[0, 1\)"):
        lib.state(1, 0.0)


# --- sampling ---------------------------------------------------------------------------------


def test_clips_are_sampled_by_weight():
    lib = MotionLibrary(toy_dataset((51, 31, 21)), weights=[1.0, 0.0, 3.0])
    np.testing.assert_allclose(lib.probabilities, [0.25, 0.0, 0.75])
    n = 40_000
    ids = lib.sample_clips(n, np.random.default_rng(0))
    counts = np.bincount(ids, minlength=3)
    assert counts[1] == 0
    p = lib.probabilities
    bound = 5 * np.sqrt(p * (1 - p) / n)  # 5 standard deviations of a binomial frequency
    assert np.all(np.abs(counts / n - p) <= bound)


def test_sampled_times_leave_the_margin():
    lib = MotionLibrary(toy_dataset((51, 31)))
    rng = np.random.default_rng(0)
    ids = np.repeat([0, 1], 2000)
    times = lib.sample_times(ids, rng, margin=0.1)
    assert times.shape == ids.shape and times.min() >= 0.0
    assert np.all(times <= lib.durations[ids] - 0.1)
    for clip in (0, 1):  # and they reach up to the margin
        assert times[ids == clip].max() > lib.durations[clip] - 0.11
    with pytest.raises(ValueError, match="shorter than the clip's duration"):
        lib.sample_times(ids, rng, margin=0.6)
    with pytest.raises(ValueError, match=">= 0"):
        lib.sample_times(ids, rng, margin=-0.1)


# --- windows and features ---------------------------------------------------------------------


@pytest.mark.parametrize("frame_dt", [None, 0.013])
def test_window_frames_are_states_at_shifted_times(frame_dt):
    lib = MotionLibrary(toy_dataset((51, 31)), loop=[True, False])
    ids, times = np.array([0, 1, 0, 1]), np.array([0.0, 0.31, 0.97, 0.55])
    qpos, qvel = lib.window(ids, times, 4, frame_dt)
    assert qpos.shape == (4, 4, 9) and qvel.shape == (4, 4, 8)
    step = lib.dt if frame_dt is None else frame_dt
    for k in range(4):
        q, v = lib.state(ids, times + k * step)
        np.testing.assert_array_equal(qpos[:, k], q)
        np.testing.assert_array_equal(qvel[:, k], v)


def test_features_concatenate_frames_oldest_first_in_one_call():
    lib = MotionLibrary(toy_dataset((51, 31)))
    calls = []

    def feature_fn(q, v):
        calls.append(q.shape)
        return np.concatenate([q[:, :1], v[:, 6:]], axis=1)  # root x and joint velocities

    ids, times = np.array([0, 1, 1]), np.array([0.1, 0.2, 0.3])
    out = lib.features(feature_fn, ids, times, n_frames=3)
    assert calls == [(9, 9)] and out.shape == (3, 9)
    qpos, qvel = lib.window(ids, times, 3)
    np.testing.assert_array_equal(out.reshape(3, 3, 3)[:, :, 0], qpos[..., 0])
    np.testing.assert_array_equal(out.reshape(3, 3, 3)[:, :, 1:], qvel[..., 6:])
    with pytest.raises(ValueError, match="feature_fn must return"):
        lib.features(lambda q, v: q[:1], ids, times)


def test_sampled_clamped_windows_stay_inside_their_clip():
    lib = MotionLibrary(toy_dataset((51, 6)), loop=False)
    out = lib.sample_features(lambda q, v: q[:, :1], 2000, np.random.default_rng(0), n_frames=5)
    assert out.shape == (2000, 5)
    # Root x grows at VELOCITY[0] everywhere in a clip: a window held at the clip's end would not.
    np.testing.assert_allclose(np.diff(out, axis=1), VELOCITY[0] * lib.dt, atol=1e-12)
    with pytest.raises(ValueError, match="does not fit in clip 1"):
        lib.sample_features(lambda q, v: q, 10, np.random.default_rng(0), n_frames=7)


def test_demo_features_equal_the_env_observation_of_the_same_state():
    from mushroom_loco.environments import LocoEnv
    from mushroom_loco.environments.motion.go2_clips import reference_clip

    env = LocoEnv.make("UnitreeGo2.trot")
    clip = reference_clip("trot")
    lib = MotionLibrary(clip, loop=False)
    assert lib.dt == pytest.approx(env.info.dt)
    n_actions = env.info.action_space.shape[0]
    goal = clip.goals[0]  # the critic group also reads a goal, the last action and the phase

    def critic(qpos, qvel):
        extra = {"action": np.zeros((len(qpos), n_actions)), "phase": np.zeros(len(qpos))}
        return env.obs_from_state(qpos, qvel, goal=goal, group="critic", **extra)

    frames = np.array([0, 1, 137, 500, 998])
    feats = lib.features(critic, np.zeros(len(frames), dtype=int), frames * lib.dt, n_frames=2)
    rows = np.stack([frames, frames + 1], axis=1)
    expected = critic(clip.qpos[rows.ravel()], clip.qvel[rows.ravel()]).reshape(len(frames), -1)
    assert feats.shape == (5, 2 * env.core.observations["critic"].dim)
    np.testing.assert_array_equal(feats, expected)


# --- serialization and imports ----------------------------------------------------------------


def test_pickle_round_trip_gives_the_same_outputs():
    lib = MotionLibrary(toy_dataset((51, 31)), weights=[2.0, 1.0], loop=[True, False])
    copy = pickle.loads(pickle.dumps(lib))
    ids, times = np.array([0, 1, 0, 1]), np.array([0.0, 0.5, 1.7, 9.0])
    for a, b in zip(lib.window(ids, times, 3), copy.window(ids, times, 3)):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(lib.probabilities, copy.probabilities)
    fn = lambda q, v: np.concatenate([q, v], axis=1)  # noqa: E731
    np.testing.assert_array_equal(
        lib.sample_features(fn, 64, np.random.default_rng(3), n_frames=2),
        copy.sample_features(fn, 64, np.random.default_rng(3), n_frames=2),
    )


def test_datasets_import_stays_light():
    heavy = ["torch", "mushroom_rl", "mushroom_loco.environments"]
    code = (
        "import json, sys\nimport mushroom_loco.datasets\n"
        f"print(json.dumps([m for m in {heavy!r} if m in sys.modules]))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout) == []

"""Environment ↔ dataset: observations built from a dataset equal the env's, resets from
demonstration states, and a recorded rollout is a valid dataset."""

import numpy as np
import pytest

from mushroom_loco.datasets import TrajectoryDataset, load_dataset, save_dataset, to_transitions, validate
from mushroom_loco.environments import DirectionSpeedGoal, LocoEnv
from mushroom_loco.rotations import quat_to_rpy


def record(env, n_steps, rng):
    """Roll out small random actions around the stand pose and record states like an expert would."""
    stand = env.control.action_for_pose(env.robot.default_pose)
    env.reset()
    qpos, qvel, goals, obs = [env.data.qpos.copy()], [env.data.qvel.copy()], [env.goal], []
    obs.append(env.obs_from_state(env.data.qpos, env.data.qvel, env.goal))
    for _ in range(n_steps - 1):
        o, _, absorbing, _ = env.step(stand + rng.uniform(-0.05, 0.05, 12))
        assert not absorbing
        qpos.append(env.data.qpos.copy())
        qvel.append(env.data.qvel.copy())
        goals.append(env.goal)
        obs.append(o)
    return np.array(qpos), np.array(qvel), np.array(goals), np.array(obs)


@pytest.fixture(scope="module")
def recorded():
    env = LocoEnv.make("UnitreeA1.8dir.position", seed=0)
    rng = np.random.default_rng(0)
    parts = [record(env, n, rng) for n in (120, 80)]
    qpos, qvel, goals, obs = (np.concatenate([p[i] for p in parts]) for i in range(4))
    dataset = TrajectoryDataset(
        qpos=qpos,
        qvel=qvel,
        split_points=np.array([0, 120, 200]),
        goals=goals,
        metadata={
            "format_version": 1,
            "robot": "a1",
            "joint_names": list(env.robot.joint_names),
            "frequency": 100.0,
            "source": "test rollout",
            "goal_names": list(DirectionSpeedGoal.names),
        },
    )
    return env, dataset, obs


def test_recorded_rollout_is_a_valid_dataset(recorded, tmp_path):
    env, dataset, _ = recorded
    validate(dataset, robot=env.robot, frequency=100.0)
    loaded = load_dataset(save_dataset(dataset, tmp_path / "rollout.npz"), robot=env.robot)
    np.testing.assert_array_equal(loaded.qpos, dataset.qpos)


def test_obs_from_dataset_equal_env_obs(recorded):
    env, dataset, env_obs = recorded
    obs, next_obs = to_transitions(dataset, env.obs_from_state)
    keep = np.r_[0:119, 120:199]  # every row with a successor in its trajectory
    np.testing.assert_allclose(obs, env_obs[keep], atol=1e-12)
    np.testing.assert_allclose(next_obs, env_obs[keep + 1], atol=1e-12)


def test_resets_draw_from_first_45_percent_with_their_goal(recorded):
    _, dataset, _ = recorded
    env = LocoEnv.make("UnitreeA1.8dir.torque", dataset=dataset, seed=1)
    rows = []
    for _ in range(200):
        env.reset()
        same = np.all(dataset.qpos == env.data.qpos, axis=1) & np.all(dataset.goals == env.goal, axis=1)
        row = np.flatnonzero(same)
        assert len(row) >= 1, "the reset state and goal must be one row of the dataset"
        rows.append(row[0])
    rows = np.array(rows)
    first, second = rows[rows < 120], rows[rows >= 120] - 120
    assert first.max() < 0.45 * 120 and second.max() < 0.45 * 80
    assert len(np.unique(rows)) > 30


def test_any_yaw_reset_rotates_dataset_state_and_goal(recorded):
    _, dataset, _ = recorded
    env = LocoEnv.make("UnitreeA1.8dir_any_yaw.torque", dataset=dataset, seed=2)
    yaws = []
    for _ in range(20):
        env.reset()
        # joints are unchanged by a yaw rotation: find the source row by them
        row = np.flatnonzero(np.all(dataset.qpos[:, 7:] == env.data.qpos[7:], axis=1))[0]
        yaw = quat_to_rpy(env.data.qpos[3:7])[2] - quat_to_rpy(dataset.qpos[row, 3:7])[2]
        yaws.append(np.arctan2(np.sin(yaw), np.cos(yaw)))
        np.testing.assert_allclose(env.goal, DirectionSpeedGoal.rotate(dataset.goals[row], yaw), atol=1e-9)
        c, s = np.cos(yaw), np.sin(yaw)
        np.testing.assert_allclose(
            env.data.qvel[:2], np.array([[c, -s], [s, c]]) @ dataset.qvel[row, :2], atol=1e-9
        )
        np.testing.assert_array_equal(env.data.qvel[3:], dataset.qvel[row, 3:])
    assert np.std(yaws) > 1.0


def test_dataset_of_another_robot_is_refused(recorded):
    _, dataset, _ = recorded
    other = dataset.copy()
    other.metadata = dict(other.metadata, robot="go2")
    with pytest.raises(ValueError, match="go2"):
        LocoEnv.make("UnitreeA1.straight.torque", dataset=other)

"""The MPC expert: gaits, leg kinematics, PID overlay, walking in MuJoCo and PyBullet along
commanded world directions from random yaws, and the datasets it writes."""

import mujoco
import numpy as np
import pytest

from mushroom_loco.datasets import load_dataset, save_dataset, velocity_consistency
from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.mdp.goals import EIGHT_DIRECTIONS
from mushroom_loco.expert_generation.backends.registry import UnknownBackendError, make_backend
from mushroom_loco.expert_generation.gaits import GAITS, GaitScheduler, UnknownGaitError, get_gait
from mushroom_loco.expert_generation.leg_kinematics import foot_jacobian, foot_position, inverse_kinematics
from mushroom_loco.expert_generation.metrics import tracking_metrics
from mushroom_loco.expert_generation.pid_overlay import PIDGains, clip_to_ellipse, ellipse_limit
from mushroom_loco.expert_generation.pipeline import GenerationConfig, generate, run_trajectory
from mushroom_loco.robots import UnknownRobotError, get_robot

TEN_SECONDS = 5000  # samples at the 500 Hz record rate


def test_trot_pairs_diagonals_half_a_cycle_apart_with_duty_factor():
    scheduler = GaitScheduler(get_gait("trot"))
    stance = []
    for _ in range(1000):  # 1 s of planned stance flags at 1 kHz (contacts as planned)
        stance.append(scheduler.update(0.001, scheduler.desired_stance()).copy())
    stance = np.array(stance)
    np.testing.assert_array_equal(stance[:, 0], stance[:, 3])  # FR with RL
    np.testing.assert_array_equal(stance[:, 1], stance[:, 2])  # FL with RR
    assert np.mean(stance, axis=0) == pytest.approx([0.6] * 4, abs=0.01)
    assert np.mean(stance[:, 0] & stance[:, 1]) == pytest.approx(0.2, abs=0.01)  # double support
    assert set(GAITS.names()) == {"trot", "pace", "pronk", "bound", "walk"}
    with pytest.raises(UnknownGaitError, match="trot"):
        get_gait("gallop")


def test_early_touchdown_switches_to_stance():
    scheduler = GaitScheduler(get_gait("trot"))
    while scheduler.desired_stance()[0] or scheduler.swing_progress()[0] < 0.6:
        scheduler.update(0.001, scheduler.desired_stance())
    contacts = scheduler.desired_stance().copy()
    contacts[0] = True  # FR touches down at 60 % of its swing
    assert scheduler.update(0.001, contacts)[0]


@pytest.mark.parametrize("name", ["a1", "go2"])
def test_leg_kinematics_match_mujoco_and_invert(name):
    robot = get_robot(name)
    model = mujoco.MjModel.from_xml_path(str(robot.mjcf_path))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    for _ in range(10):
        q = np.tile([0.0, 0.9, -1.8], 4) + rng.uniform(-0.4, 0.4, 12)
        data.qpos[:] = 0.0
        data.qpos[3] = 1.0
        data.qpos[7:] = q
        mujoco.mj_kinematics(model, data)
        for leg in range(4):
            qi = q[3 * leg : 3 * leg + 3]
            p = foot_position(robot.legs, leg, qi)
            np.testing.assert_allclose(p, data.site(robot.feet[leg]).xpos, atol=1e-9)
            np.testing.assert_allclose(inverse_kinematics(robot.legs, leg, p), qi, atol=1e-9)
            numeric = np.stack(
                [(foot_position(robot.legs, leg, qi + 1e-6 * e) - p) / 1e-6 for e in np.eye(3)], 1
            )
            np.testing.assert_allclose(foot_jacobian(robot.legs, leg, qi), numeric, atol=1e-5)


def test_ellipse_clipping_and_limits():
    gains = PIDGains()
    assert ellipse_limit(0.0, gains) == pytest.approx(0.6) and ellipse_limit(
        np.pi / 2, gains
    ) == pytest.approx(0.4)
    clipped = clip_to_ellipse(np.array([1.0, 1.0]), 0.6, 0.4)
    assert (clipped[0] / 0.6) ** 2 + (clipped[1] / 0.4) ** 2 == pytest.approx(1.0)
    np.testing.assert_array_equal(clip_to_ellipse(np.array([0.1, 0.1]), 0.6, 0.4), [0.1, 0.1])


def test_bad_options_raise_clear_errors():
    with pytest.raises(UnknownGaitError):
        GenerationConfig(gait="moonwalk")
    with pytest.raises(UnknownRobotError):
        GenerationConfig(robot="spot")
    with pytest.raises(UnknownBackendError, match="mujoco, pybullet"):
        make_backend("isaac", get_robot("a1"))
    with pytest.raises(UnknownBackendError, match="A1 only"):
        make_backend("pybullet", get_robot("go2"))
    with pytest.raises(ValueError, match="exceeds the speed ellipse"):
        run_trajectory(GenerationConfig(speed=0.5, samples_per_trajectory=10), np.pi / 2, 0, 0.0)
    with pytest.raises(ValueError, match="record_rate"):
        GenerationConfig(record_rate=300.0)


def walk(backend, direction, start_yaw, gait="trot"):
    config = GenerationConfig(backend=backend, gait=gait, samples_per_trajectory=TEN_SECONDS, n_noise_seeds=1)
    record = run_trajectory(config, direction, 0, start_yaw)
    return tracking_metrics(
        record.qpos, record.qvel, direction, record.goals[0, 2], config.record_rate
    ), record


@pytest.mark.parametrize(
    "backend, direction, start_yaw", [("mujoco", 3 * np.pi / 4, 1.1), ("pybullet", 0.0, -0.8)]
)
def test_trots_ten_seconds_along_the_commanded_world_direction(backend, direction, start_yaw):
    metrics, record = walk(backend, direction, start_yaw)
    assert metrics["velocity_rms"] < 0.1 and metrics["drift"] < 0.15, metrics
    assert metrics["distance"] > 0.8 * record.goals[0, 2] * 9.0  # it walks, not just tracks noise


@pytest.mark.slow
@pytest.mark.parametrize("backend", ["mujoco", "pybullet"])
@pytest.mark.parametrize("direction", EIGHT_DIRECTIONS)
def test_trots_in_all_eight_directions_from_random_yaws(backend, direction):
    start_yaw = float(np.random.default_rng(int(direction * 100)).uniform(-np.pi, np.pi))
    metrics, _ = walk(backend, direction, start_yaw)
    assert metrics["velocity_rms"] < 0.1 and metrics["drift"] < 0.15, metrics


@pytest.fixture(scope="module")
def small_dataset():
    config = GenerationConfig(
        directions=(0.0, np.pi / 2), n_noise_seeds=2, samples_per_trajectory=1000, seed=3
    )
    dataset, stats = generate(config, quiet=True)
    return config, dataset, stats


def test_written_dataset_validates_and_velocities_match_positions(small_dataset, tmp_path):
    config, dataset, stats = small_dataset
    assert dataset.frequency == 100.0 and dataset.n_trajectories == 4 and dataset.robot == "a1"
    errors = velocity_consistency(dataset)
    assert max(errors.values()) < 0.1, errors
    loaded = load_dataset(
        save_dataset(dataset, tmp_path / "expert.npz"), robot=get_robot("a1"), frequency=100.0
    )
    assert (
        loaded.metadata["generator"]["gait"] == "trot" and loaded.metadata["generator"]["n_noise_seeds"] == 2
    )
    np.testing.assert_allclose(loaded.goals[0], [1.0, 0.0, 0.51])
    assert len(stats["trajectories"]) == 4


def test_raw_500hz_records_have_consistent_velocities():
    config = GenerationConfig(samples_per_trajectory=600, n_noise_seeds=1, directions=(0.0,), env_rate=None)
    dataset, _ = generate(config, quiet=True)
    assert dataset.frequency == 500.0
    assert max(velocity_consistency(dataset).values()) < 0.05


def test_kinematic_replay_in_unitree_a1_never_absorbs(small_dataset):
    _, dataset, _ = small_dataset
    env = LocoEnv.make("UnitreeA1.8dir.torque")
    assert not env.fall_check(dataset.qpos).any()
    assert dataset.qpos[:, 2].min() > env.fall_check.limits.min_base_height + 0.05


def test_same_seed_gives_identical_file(tmp_path):
    config = GenerationConfig(directions=(np.pi,), n_noise_seeds=2, samples_per_trajectory=400, seed=5)
    first = save_dataset(generate(config, quiet=True)[0], tmp_path / "a.npz").read_bytes()
    second = save_dataset(generate(config, quiet=True)[0], tmp_path / "b.npz").read_bytes()
    assert first == second

"""The MPC expert on the Unitree Go2 (MuJoCo): trot and pace along world directions, datasets that
validate against the Go2 spec, the ``--robot go2`` command line, and parallel generation that
writes the same bytes as serial."""

import numpy as np
import pytest

from mushroom_loco.datasets import load_dataset, save_dataset
from mushroom_loco.expert_generation.__main__ import main
from mushroom_loco.expert_generation.controller import ControllerConfig
from mushroom_loco.expert_generation.metrics import tracking_metrics
from mushroom_loco.expert_generation.pipeline import GenerationConfig, generate, run_trajectory
from mushroom_loco.expert_generation.robot_settings import (
    EXPERT_SETTINGS,
    UnknownExpertRobotError,
    get_expert_settings,
)
from mushroom_loco.robots import get_robot

RATE = 500.0  # record rate (Hz)


def walk(gait: str, speed: float, direction: float, seconds: float) -> dict[str, float]:
    config = GenerationConfig(
        robot="go2", gait=gait, speed=speed, samples_per_trajectory=int(seconds * RATE), n_noise_seeds=1
    )
    record = run_trajectory(config, direction, 0, 0.0)
    return tracking_metrics(record.qpos, record.qvel, direction, speed, config.record_rate)


def test_go2_settings_come_from_its_spec_and_the_table():
    robot = get_robot("go2")
    config = ControllerConfig.for_robot(robot)
    assert config.swing.foot_radius == robot.legs.foot_radius == 0.022
    assert GenerationConfig(robot="go2").physics_dt == get_expert_settings("go2").physics_dt
    assert set(EXPERT_SETTINGS.names()) >= {"a1", "go2"}
    with pytest.raises(UnknownExpertRobotError, match="a1, go2"):
        get_expert_settings("g1")


def test_go2_trots_forward_without_falling():
    # measured 0.039 m/s RMS and 5 mm drift over 3.5 s (0.038 / 5 mm over 10 s)
    metrics = walk("trot", 0.5, 0.0, 3.5)
    assert metrics["velocity_rms"] < 0.07 and metrics["drift"] < 0.05, metrics
    assert metrics["distance"] > 0.8 * 0.5 * 2.5, metrics


@pytest.mark.slow
@pytest.mark.parametrize(
    "gait, speed, direction",
    [
        ("trot", 0.3, 0.0),
        ("trot", 0.5, 0.0),
        ("trot", 0.2, np.pi / 2),
        ("trot", 0.3, np.pi / 2),
        ("pace", 0.3, 0.0),
        ("pace", 0.5, 0.0),
        ("pace", 0.2, np.pi / 2),
        ("pace", 0.3, np.pi / 2),
    ],
)
def test_go2_walks_ten_seconds_along_the_commanded_direction(gait, speed, direction):
    metrics = walk(gait, speed, direction, 10.0)
    assert metrics["velocity_rms"] < 0.1 and metrics["drift"] < 0.1, metrics
    assert metrics["distance"] > 0.8 * speed * 9.0, metrics


def test_go2_dataset_validates_against_the_go2_spec(tmp_path):
    config = GenerationConfig(
        robot="go2", directions=(0.0,), n_noise_seeds=2, samples_per_trajectory=300, seed=1
    )
    dataset, _ = generate(config, quiet=True)
    loaded = load_dataset(
        save_dataset(dataset, tmp_path / "go2.npz"), robot=get_robot("go2"), frequency=100.0
    )
    generator = loaded.metadata["generator"]
    assert loaded.robot == "go2" and loaded.n_trajectories == 2
    assert generator["physics_dt"] == 0.001 and generator["expert_settings"]["physics_dt"] == 0.001
    assert generator["gait_timing"]["stance_duration"] == 0.3


def test_two_workers_write_the_same_bytes_as_one(tmp_path):
    config = GenerationConfig(
        robot="go2",
        gait="pace",
        speed=0.3,
        directions=(0.0, np.pi / 2),
        n_noise_seeds=1,
        samples_per_trajectory=200,
        random_start_yaw=True,
        seed=4,
    )
    serial = save_dataset(generate(config, quiet=True)[0], tmp_path / "serial.npz").read_bytes()
    parallel_config = GenerationConfig(**{**config.__dict__, "n_workers": 2})
    dataset, stats = generate(parallel_config, quiet=True)
    assert [t["direction"] for t in stats["trajectories"]] == [0.0, np.pi / 2]
    assert save_dataset(dataset, tmp_path / "parallel.npz").read_bytes() == serial


def test_cli_writes_a_go2_dataset(tmp_path, capsys):
    out = tmp_path / "go2.npz"
    argv = ["--robot", "go2", "--out", str(out), "--directions", "0", "--noise-seeds", "1"]
    assert main([*argv, "--samples", "100", "--speed", "0.3", "--quiet"]) == 0
    assert load_dataset(out, robot=get_robot("go2")).robot == "go2"

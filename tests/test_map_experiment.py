"""The MAP study's experiment and launcher: AMP, ADD and steering runs end to end with a force
curriculum read from the training progress (and recorded per epoch), the test-force evaluation of a
finished run, a run killed mid-epoch that resumes to the same metrics (the curriculum included), the
launcher's grids, and options refused before anything runs."""

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from g1_clips import gliding_clip
from killing import kill_after_checkpoint, metric_cells

from mushroom_loco.datasets import save_dataset
from mushroom_loco.environments.tasks.wrist_forces import ForceCurriculum
from mushroom_loco.experiments.common.checkpoints import CheckpointDamaged
from mushroom_loco.experiments.common.runner import read_metrics
from mushroom_loco.experiments.map_g1 import TEST_FORCES, experiment

ROOT = Path(__file__).resolve().parents[1]
TINY = dict(
    n_epochs=2,
    n_iterations_per_epoch=2,
    n_envs=4,
    n_steps_per_env=16,
    n_eval_envs=2,
    n_eval_steps=20,
    ppo_actor_hidden="32,32",
    ppo_critic_hidden="32,32",
    disc_hidden="32,32",
)


@pytest.fixture(scope="module")
def clip_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("clip") / "glide.npz"
    save_dataset(gliding_clip(), path)
    return str(path)


def test_add_under_a_force_curriculum_records_the_ramp_and_tests_forces(tmp_path, clip_path):
    result = experiment(
        method="add",
        clip=clip_path,
        forces="multi",
        force_mode="random",
        force_start=1,
        force_ramp=4,
        results_dir=str(tmp_path),
        **TINY,
    )
    rows = read_metrics(tmp_path / "0")
    assert len(rows) == 2 and result["episode_length"] <= 20 / 30 + 1e-9
    # the scale during each epoch's last iteration (progress.iteration = iteration - 1)
    curriculum = ForceCurriculum(1, 4)
    for row in rows:
        expected = curriculum.scale(row["iteration"] - 1, (10.0, 10.0, -30.0))
        assert row["force_scale_z"] == pytest.approx(abs(expected[2]))
        assert row["force_scale_x"] == pytest.approx(abs(expected[0]))
    assert rows[0]["force_scale_z"] < rows[1]["force_scale_z"] <= 30.0
    for column in ("body_pos_error", "pose_error", "root_vel_error", "end_effector_error", "style_reward"):
        assert all(row[column] == row[column] for row in rows)  # finite, not NaN
    tests = json.loads((tmp_path / "0" / "test_forces.json").read_text())
    assert set(tests) == set(TEST_FORCES)
    for metrics in tests.values():
        assert 0.0 < metrics["episode_length"] <= 20 / 30 + 1e-9 and metrics["body_pos_error"] >= 0.0


@pytest.mark.parametrize("env_name, method", [("UnitreeG1.walk", "amp"), ("UnitreeG1.steering", "add")])
def test_amp_and_steering_runs(tmp_path, clip_path, env_name, method):
    experiment(env_name=env_name, method=method, clip=clip_path, results_dir=str(tmp_path), **TINY)
    rows = read_metrics(tmp_path / "0")
    assert len(rows) == 2 and "disc_loss" in rows[0]
    if env_name.endswith("steering"):
        assert "mean_reward_task" in rows[0] and 0.0 <= rows[0]["velocity_error"]
        assert 0.0 < rows[0]["mean_reward_task"] <= 1.0  # 0.7 r_vel + 0.3 r_face per step


def test_deepmimic_tracking_policy_learns_from_the_env_reward_alone(tmp_path, clip_path):
    experiment(method="deepmimic", clip=clip_path, results_dir=str(tmp_path), **TINY)
    rows = read_metrics(tmp_path / "0")
    assert len(rows) == 2 and "disc_loss" not in rows[0] and "style_reward" not in rows[0]
    assert all(0.0 < row["mean_reward_imitation"] < 1.0 for row in rows)  # DeepMimic's terms sum to 1
    config = json.loads((tmp_path / "0" / "config.json").read_text())
    assert config.get("discriminator") is None
    # the G1's lr schedule (docs/results/map_g1): KL-adaptive, desired KL 0.05, floor 1e-4, from 3e-4
    assert (config["ppo_lr"], config["ppo_desired_kl"], config["ppo_min_lr"]) == (3e-4, 0.05, 1e-4)
    assert all(row["lr"] >= 1e-4 for row in rows)


def test_a_run_checkpointed_before_n_epochs_became_resumable_is_extended(
    tmp_path, clip_path, monkeypatch, capsys
):
    import mushroom_loco.experiments.map_g1 as map_g1

    run = dict(TINY, method="amp", clip=clip_path, results_dir=str(tmp_path), checkpoint_every=1)
    monkeypatch.setattr(map_g1, "RESUMABLE_KEYS", ("checkpoint_every", "torch_threads", "results_dir"))
    experiment(**run)  # 2 epochs, its checkpoints tied to a configuration that includes n_epochs
    monkeypatch.undo()
    (tmp_path / "0" / "done").unlink()
    capsys.readouterr()
    from mushroom_loco.experiments.common.runner import ExperimentRunner

    def damaged(self):
        raise CheckpointDamaged("damaged")

    monkeypatch.setattr(ExperimentRunner, "resume", damaged)  # a resume that fails
    with pytest.raises(CheckpointDamaged):
        experiment(**{**run, "n_epochs": 3})
    assert json.loads((tmp_path / "0" / "config.json").read_text())["n_epochs"] == 2  # untouched
    monkeypatch.undo()
    experiment(**{**run, "n_epochs": 3})
    assert "resuming" in capsys.readouterr().out
    assert [row["epoch"] for row in read_metrics(tmp_path / "0")] == [1, 2, 3]
    with pytest.raises(ValueError, match="another configuration"):
        experiment(**{**run, "n_epochs": 4, "n_envs": 2})


def test_bad_options_are_refused_before_anything_runs(tmp_path, clip_path):
    with pytest.raises(ValueError, match="MAP method"):
        experiment(method="gail", clip=clip_path, results_dir=str(tmp_path), **TINY)
    with pytest.raises(ValueError, match="wrist forces"):
        experiment(forces="sideways", clip=clip_path, results_dir=str(tmp_path / "b"), **TINY)
    with pytest.raises(ValueError, match="best_metric"):
        experiment(best_metric="reward", clip=clip_path, results_dir=str(tmp_path / "c"), **TINY)


def _args(results_dir, clip):
    run = {**TINY, "n_epochs": 4, "n_iterations_per_epoch": 3, "checkpoint_every": 1}
    run.update(clip=clip, forces="multi", force_start=2, force_ramp=6)
    return [sys.executable, "-m", "mushroom_loco.experiments.map_g1", "--results_dir", str(results_dir)] + [
        f"--{key}={value}" for key, value in run.items()
    ]


@pytest.mark.learning
def test_run_killed_mid_epoch_resumes_to_the_same_metrics(tmp_path, clip_path):
    env = dict(os.environ, MUJOCO_GL="egl")
    whole = subprocess.run(_args(tmp_path / "whole", clip_path), capture_output=True, text=True, env=env)
    assert whole.returncode == 0, whole.stdout + whole.stderr
    state = tmp_path / "killed" / "0" / "state.json"
    killed_at = kill_after_checkpoint(
        _args(tmp_path / "killed", clip_path), state, epoch=1, env=env, delay=0.3
    )
    assert 1 <= killed_at < 4
    resumed = subprocess.run(_args(tmp_path / "killed", clip_path), capture_output=True, text=True, env=env)
    assert resumed.returncode == 0, resumed.stdout + resumed.stderr
    assert "resuming" in resumed.stdout
    expected, got = metric_cells(tmp_path / "whole" / "0"), metric_cells(tmp_path / "killed" / "0")
    assert len(got) == 4 and got == expected
    assert float(got[-1]["force_scale_z"]) > float(got[0]["force_scale_z"])  # the ramp went on


def load_launcher():
    path = ROOT / "launchers" / "map_g1" / "launcher.py"
    spec = importlib.util.spec_from_file_location("map_g1_launcher", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_paper_schedule_has_maps_sizes_and_curriculum(tmp_path):
    launcher = load_launcher().build_launcher(
        "forces", quick=False, base_dir=str(tmp_path), use_timestamp=False, backend="warp", paper=True
    )
    launcher.run(local=False, test=True)
    text = "\n".join(s.read_text() for s in (tmp_path / "map_g1_forces" / "slurm_files").glob("*.sh"))
    assert "--n_epochs 800 --n_iterations_per_epoch 25 --n_envs 4096 --n_steps_per_env 32" in text
    assert "--force_start 3000" in text and "--force_start 150" not in text  # the paper's curriculum wins


@pytest.mark.parametrize(
    "grid, n_configs, expected",
    [
        ("forces", 6, ["method___amp/forces___down100", "--forces multi", "--force_start 150"]),
        ("baseline", 2, ["method___add/forces___none", "--env_name UnitreeG1.walk"]),
        ("steering", 1, ["--env_name UnitreeG1.steering", "--method add"]),
        ("tracking", 7, ["method___deepmimic/clip___walk_0.5 ", "--ppo_schedule fixed --ppo_lr 0.0003"]),
        (
            "lr",
            5,
            [
                "lr___adaptive_kl0.05 ",
                "--ppo_desired_kl 0.05 --ppo_min_lr 0.0001",
                "--ppo_lr 0.0001 --ppo_desired_kl 0.01 --ppo_min_lr 1e-05",  # MAP's lr under rsl_rl's rule
                "--n_epochs 8 ",
            ],
        ),
        ("all", 21, ["grid___forces/", "grid___baseline/", "grid___steering/", "grid___tracking/"]),
    ],
)
def test_launcher_writes_a_slurm_script_per_run_and_seed(tmp_path, capsys, grid, n_configs, expected):
    launcher = load_launcher().build_launcher(grid, quick=False, base_dir=str(tmp_path), use_timestamp=False)
    launcher.run(local=False, test=True)
    printed = capsys.readouterr().out
    scripts = sorted((tmp_path / f"map_g1_{grid}" / "slurm_files").glob("slurm_*.sh"))
    assert len(scripts) == n_configs * 5 and printed.count("sbatch ") == n_configs * 5
    text = "\n".join(script.read_text() for script in scripts)
    assert "mushroom_loco/experiments/map_g1.py" in text
    if grid != "lr":
        assert "--n_epochs 40 --n_iterations_per_epoch 25 --n_envs 64 --n_steps_per_env 32" in text
    for fragment in expected:
        assert fragment in text

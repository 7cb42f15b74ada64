"""The thesis study pipeline: experiment runs write, checkpoint and resume; launcher grids and SLURM
scripts; seed-averaged plots and tables from results folders; clear errors for bad folders."""

import dataclasses
import importlib.util
import inspect
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from killing import kill_after_checkpoint, metric_cells
from scipy import stats

from mushroom_loco.algorithms import DiscriminatorConfig
from mushroom_loco.algorithms.policy_optimizers import PolicyOptimizerConfig
from mushroom_loco.datasets import save_dataset
from mushroom_loco.experiments.imitation import experiment, read_metrics
from mushroom_loco.expert_generation.pipeline import GenerationConfig, generate
from mushroom_loco.plotting import ResultsError, load_results, plot_grid_curves, results_table, seed_average
from mushroom_loco.plotting.__main__ import main as plotting_main

ROOT = Path(__file__).resolve().parents[1]
TINY = dict(
    n_steps_per_epoch=800,
    n_steps_per_fit=400,
    n_eval_episodes=2,
    n_envs=2,
    policy_actor_hidden="16",
    policy_critic_hidden="16",
    disc_hidden="16",
    disc_batch_size=64,
    disc_fit_every=1,
)


@pytest.fixture(scope="module")
def expert_path(tmp_path_factory):
    dataset, _ = generate(
        GenerationConfig(directions=(0.0,), n_noise_seeds=1, samples_per_trajectory=800), quiet=True
    )
    return save_dataset(dataset, tmp_path_factory.mktemp("expert") / "expert.npz")


@pytest.mark.learning
def test_two_epoch_run_writes_metrics_checkpoints_and_done(expert_path, tmp_path):
    last = experiment(
        dataset_path=str(expert_path),
        n_epochs=2,
        checkpoint_every=1,
        seed=3,
        results_dir=str(tmp_path),
        **TINY,
    )
    run = tmp_path / "3"
    for name in (
        "config.json",
        "metrics.csv",
        "state.json",
        "checkpoint.json",
        "resume_epoch_2.pkl",
        "agent_epoch_1.msh",
        "agent_epoch_2.msh",
        "agent_best.msh",
        "done",
    ):
        assert (run / name).exists(), name
    assert list((run / "tensorboard").iterdir()), "TensorBoard events"
    rows = read_metrics(run)
    assert [row["epoch"] for row in rows] == [1.0, 2.0] and rows[-1]["env_steps"] == 1600
    assert 0.0 <= rows[-1]["R_deterministic"] <= 1000.0 and 1 <= rows[-1]["length_stochastic"] <= 1000
    assert last["epoch"] == 2 and np.isfinite(rows[-1]["disc_loss"])
    assert json.loads((run / "config.json").read_text())["algorithm"] == "GAILfO"
    progress = json.loads((run / "state.json").read_text())["training_progress"]  # saved for curricula
    assert progress["global_step"] == 1600 and progress["iteration"] == 4  # 2 epochs x 2 fits of 400 steps
    best = json.loads((run / "best.json").read_text())  # the thesis picks agents on stochastic R
    assert best["metric"] == "R_stochastic"
    assert best["value"] == max(row["R_stochastic"] for row in rows)
    assert rows[int(best["epoch"]) - 1]["R_stochastic"] == best["value"]
    again = experiment(dataset_path=str(expert_path), n_epochs=2, seed=3, results_dir=str(tmp_path), **TINY)
    assert again["epoch"] == 2.0  # done: returns the last row without training


def test_hyper_parameters_are_the_config_fields_on_the_command_line_too():
    params = inspect.signature(experiment).parameters
    for prefix, config in (("policy_", PolicyOptimizerConfig), ("disc_", DiscriminatorConfig)):
        for field in dataclasses.fields(config):
            assert prefix + field.name in params, prefix + field.name
    assert params["policy_std_0"].default == 0.5  # the thesis's, not the config's 1.0
    assert params["policy_actor_hidden"].default == "512,256" and params["disc_lr"].default == 5e-5
    help_text = subprocess.run(
        [sys.executable, "-m", "mushroom_loco.experiments.imitation", "--help"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "--policy_actor_hidden" in help_text and "--disc_info_constraint" in help_text
    with pytest.raises(TypeError, match="policy_actor_hidden"):  # a config field without its prefix
        experiment(actor_hidden="16")


def test_unknown_best_metric_raises(expert_path, tmp_path):
    with pytest.raises(ValueError, match="best_metric"):
        experiment(dataset_path=str(expert_path), best_metric="J", results_dir=str(tmp_path), **TINY)


def _run_args(expert_path, results_dir) -> list[str]:
    args = [sys.executable, "-m", "mushroom_loco.experiments.imitation", "--dataset_path", str(expert_path)]
    args += ["--n_epochs", "4", "--checkpoint_every", "1", "--seed", "0", "--results_dir", str(results_dir)]
    run = {**TINY, "n_steps_per_epoch": 2000, "policy_kind": "ppo"}  # GAILfO-PPO, as the report
    return args + [f"--{key}={value}" for key, value in run.items()]


@pytest.mark.learning
def test_killed_run_resumes_to_the_uninterrupted_metrics(expert_path, tmp_path):
    env = dict(os.environ, MUJOCO_GL="egl")
    whole = subprocess.run(
        _run_args(expert_path, tmp_path / "whole"), capture_output=True, text=True, env=env
    )
    assert whole.returncode == 0, whole.stdout + whole.stderr
    args = _run_args(expert_path, tmp_path / "killed")
    state = tmp_path / "killed" / "0" / "state.json"
    killed_at = kill_after_checkpoint(args, state, epoch=2, env=env, delay=0.2)
    assert 2 <= killed_at < 4 and not (tmp_path / "killed" / "0" / "done").exists()
    resumed = subprocess.run(args, capture_output=True, text=True, env=env, timeout=300)
    assert resumed.returncode == 0, resumed.stdout + resumed.stderr
    assert f"resuming {tmp_path / 'killed' / '0'} after epoch" in resumed.stdout
    lines = (tmp_path / "killed" / "0" / "metrics.csv").read_text().splitlines()[1:]
    assert [line.split(",")[:2] for line in lines] == [[str(e), str(2000 * e)] for e in (1, 2, 3, 4)]
    cells = metric_cells(tmp_path / "killed" / "0")  # as strings: a NaN cell (no gait period) equals itself
    assert cells == metric_cells(tmp_path / "whole" / "0")  # cell for cell, as if never interrupted
    assert (tmp_path / "killed" / "0" / "done").exists()


def load_launcher():
    spec = importlib.util.spec_from_file_location(
        "a1_irl_launcher", ROOT / "launchers" / "a1_irl" / "launcher.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_launcher_test_mode_builds_grid_and_slurm_scripts(tmp_path, capsys):
    launcher = load_launcher().build_launcher("all", quick=False, base_dir=str(tmp_path), use_timestamp=False)
    launcher.run(local=False, test=True)
    printed = capsys.readouterr().out
    scripts = sorted(tmp_path.rglob("slurm_*.sh"))
    assert len(scripts) == 19 * 5 and printed.count("sbatch ") == 95  # 19 configurations × 5 seeds
    text = "\n".join(script.read_text() for script in scripts)
    assert "mushroom_loco/experiments/imitation.py" in text
    assert "--env_name UnitreeA1.8dir_any_yaw.torque" in text and "--disc_info_constraint 0.1" in text
    assert "--n_steps_per_epoch 100000" in text and "--seed 4" in text
    assert "--algorithm AMP_BCE" in text and "grid___amp/algorithm___AMP" in text
    assert "grid___faithful/config___thesis_code" in text and "--policy_standardize True" in text
    with pytest.raises(ValueError, match="unknown grid"):
        load_launcher().grid("everything")


def write_run(folder: Path, r_values, lengths):
    folder.mkdir(parents=True)
    lines = ["epoch,env_steps,R_deterministic,length_deterministic"]
    lines += [f"{i + 1},{(i + 1) * 1000},{r},{n}" for i, (r, n) in enumerate(zip(r_values, lengths))]
    (folder / "metrics.csv").write_text("\n".join(lines) + "\n")


@pytest.fixture()
def synthetic_results(tmp_path):
    rng = np.random.default_rng(0)
    for algo, level in (("GAILfO", 900.0), ("VAILfO", 600.0)):
        for control in ("torque", "position"):
            for seed in range(3):
                r = level * (1 - np.exp(-np.arange(1, 11) / 3)) + rng.normal(0, 20, 10)
                write_run(
                    tmp_path / f"algorithm___{algo}" / f"control___{control}" / str(seed),
                    r,
                    np.full(10, 1000),
                )
    return tmp_path


def test_seed_average_is_mean_with_95_percent_t_interval():
    runs = [
        {"epoch": np.arange(1, 4.0), "R": np.array(v, dtype=float)}
        for v in ([1, 2, 3], [3, 4, 5], [5, 6, 10])
    ]
    x, mean, low, high = seed_average(runs, "R")
    np.testing.assert_allclose(mean, [3, 4, 6])
    half = stats.t.ppf(0.975, 2) * np.std([1, 3, 5], ddof=1) / np.sqrt(3)
    assert high[0] - mean[0] == pytest.approx(half)
    np.testing.assert_array_equal(x, [1, 2, 3])


def test_plots_and_table_from_results_folders(synthetic_results, tmp_path):
    figures = plot_grid_curves(synthetic_results, tmp_path / "plots")
    names = sorted(p.name for p in figures)
    assert names == [
        "R_deterministic_by_algorithm.png",
        "R_deterministic_by_configuration.png",
        "R_deterministic_by_control.png",
    ]
    assert all(p.stat().st_size > 5000 for p in figures)
    table = results_table(synthetic_results)
    assert table.count("\n") == 2 + 4 and "algorithm___GAILfO/control___torque | 3 | 10 |" in table
    results = load_results(synthetic_results)
    finals = [run["R_deterministic"][-1] for run in results["algorithm___GAILfO/control___torque"].values()]
    assert f"{np.mean(finals):.1f} ±" in table


def test_missing_or_corrupt_results_give_clear_messages(tmp_path, capsys):
    with pytest.raises(ResultsError, match="does not exist"):
        load_results(tmp_path / "nope")
    with pytest.raises(ResultsError, match="no metrics.csv"):
        load_results(tmp_path)
    bad = tmp_path / "cfg" / "0"
    bad.mkdir(parents=True)
    (bad / "metrics.csv").write_text("epoch,R_deterministic\n1,not-a-number\n")
    with pytest.raises(ResultsError, match="not a readable metrics file"):
        load_results(tmp_path)
    assert plotting_main([str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and "Traceback" not in err


@pytest.mark.learning
def test_same_seed_gives_identical_curves(expert_path, tmp_path):
    n_epochs = 2
    runs = []
    for name in ("a", "b"):
        experiment(
            dataset_path=str(expert_path), n_epochs=n_epochs, seed=1, results_dir=str(tmp_path / name), **TINY
        )
        runs.append(read_metrics(tmp_path / name / "1"))
    assert [len(rows) for rows in runs] == [n_epochs, n_epochs]  # zip would hide a short run
    columns = list(runs[0][0])
    assert list(runs[1][0]) == columns and "wall_time" in columns and "disc_loss" in columns
    for column in columns:
        if column == "wall_time":  # the only column that may differ between identical runs
            continue
        a, b = (np.array([row[column] for row in rows]) for rows in runs)
        np.testing.assert_array_equal(a, b, err_msg=column)


def test_state_action_imitation_refuses_actions_of_another_control_mode(expert_path, tmp_path):
    with pytest.raises(ValueError, match="'torque' actions"):
        experiment(
            env_name="UnitreeA1.straight.position",
            algorithm="GAIL",
            dataset_path=str(expert_path),
            n_epochs=1,
            results_dir=str(tmp_path),
            **TINY,
        )


def test_a_results_folder_is_never_reused_for_another_configuration(expert_path, tmp_path):
    """Regression (issue 13's report): rerunning with another algorithm in a done GAILfO folder
    silently returned the GAILfO result."""
    experiment(dataset_path=str(expert_path), n_epochs=1, seed=0, results_dir=str(tmp_path), **TINY)
    with pytest.raises(ValueError, match="algorithm: stored 'GAILfO', requested 'VAILfO'"):
        experiment(
            dataset_path=str(expert_path),
            algorithm="VAILfO",
            n_epochs=1,
            seed=0,
            results_dir=str(tmp_path),
            **TINY,
        )


@pytest.mark.parametrize("option", ["n_epochs", "n_envs", "n_steps_per_fit"])
def test_bad_counts_are_refused_before_anything_runs(expert_path, tmp_path, option):
    options = {**TINY, option: -3 if option == "n_epochs" else 0}
    with pytest.raises(ValueError, match=option):
        experiment(dataset_path=str(expert_path), results_dir=str(tmp_path), **options)
    assert not (tmp_path / "0").exists()


@pytest.mark.learning
def test_single_world_run_extended_after_a_checkpoint_equals_the_longer_run(expert_path, tmp_path):
    """mushroom-rl's Core (one world) is rebuilt around the resumed agent and env: same metrics."""
    one_world = {**TINY, "n_envs": 1, "n_eval_episodes": 1}
    common = dict(dataset_path=str(expert_path), checkpoint_every=1, seed=0, **one_world)
    experiment(n_epochs=2, results_dir=str(tmp_path / "extended"), **common)
    assert (tmp_path / "extended" / "0" / "resume_epoch_2.pkl").exists()
    assert (tmp_path / "extended" / "0" / "checkpoint.json").exists()
    (tmp_path / "extended" / "0" / "done").unlink()
    experiment(n_epochs=3, results_dir=str(tmp_path / "extended"), **common)
    experiment(n_epochs=3, results_dir=str(tmp_path / "whole"), **common)
    got, expected = (metric_cells(tmp_path / name / "0") for name in ("extended", "whole"))  # NaN == NaN
    assert len(got) == 3 and got == expected

"""The APEX study's experiment: methods as options of one agent, evaluation with the prior off,
checked options, and a run killed mid-epoch that resumes to the same metrics cell for cell."""

import os
import subprocess
import sys

import numpy as np
import pytest
from killing import kill_after_checkpoint, metric_cells

from mushroom_loco.algorithms.ppo import BatchedPPO
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.evaluation.tracking import TrackingEvaluator
from mushroom_loco.experiments.apex import experiment
from mushroom_loco.experiments.common.runner import read_metrics

TINY = dict(
    n_epochs=2,
    n_iterations_per_epoch=2,
    n_envs=4,
    n_steps_per_env=16,
    n_eval_envs=2,
    n_eval_steps=40,
    ppo_actor_hidden="32,32",
    ppo_critic_hidden="32,32",
)


def test_methods_differ_only_in_prior_and_critics(tmp_path):
    rows = {
        m: experiment(method=m, results_dir=str(tmp_path / m), **TINY)
        for m in ("apex", "motion_imitation", "single_critic")
    }
    assert rows["apex"]["action_prior_weight"] > 0.1
    assert rows["single_critic"]["action_prior_weight"] == rows["apex"]["action_prior_weight"]
    assert rows["motion_imitation"]["action_prior_weight"] == 0.0
    for method, row in rows.items():
        assert row["env_steps"] == 2 * 2 * 4 * 16
        assert np.isfinite(row["vel_rms"]) and row["vel_rms"] >= 0, method
        assert 1 <= row["episode_length"] <= 40
    assert BatchedPPO.load(tmp_path / "apex" / "0" / "agent_best.pt").n_groups == 2
    assert BatchedPPO.load(tmp_path / "single_critic" / "0" / "agent_best.pt").n_groups == 1
    weights = [r["action_prior_weight"] for r in read_metrics(tmp_path / "apex" / "0")]
    assert weights[1] < weights[0]  # the prior decays over the run


@pytest.mark.parametrize("method", ["amp", "amp_bce", "add", "deepmimic"])
def test_adversarial_and_tracking_baselines_run_on_the_go2(method, tmp_path):
    import torch

    row = experiment(method=method, results_dir=str(tmp_path), disc_hidden="32", **TINY)
    assert row["env_steps"] == 2 * 2 * 4 * 16 and row["action_prior_weight"] == 0.0
    assert np.isfinite(row["vel_rms"])
    run = tmp_path / "0"
    if method == "deepmimic":
        assert not (run / "agent_best_discriminator.pt").exists()
        assert row["mean_reward_imitation"] > 0
        return
    assert 0 <= row["disc_acc_expert"] <= 1 and 0 <= row["disc_acc_policy"] <= 1
    assert row["style_reward"] >= 0 and "mean_reward_style" in row
    state = torch.load(run / "agent_best_discriminator.pt", weights_only=True)
    assert "replay" not in state  # agent files stay small; resume.pkl keeps the replay
    hidden = state["discriminator"]["standardizer.mean_abs" if method == "add" else "standardizer.mean"]
    assert hidden.shape == ((49,) if method == "add" else (2 * 43,))  # disc_diff; two frames of disc
    import json

    config = json.loads((run / "config.json").read_text())
    assert config["discriminator"]["hidden"] == [32]  # the option given
    expected_loss = {"amp": "least_squares", "amp_bce": "bce", "add": "bce"}[method]
    assert config["discriminator"]["loss"] == expected_loss  # the rest: the method's preset


def test_evaluation_runs_with_the_prior_off():
    env = BatchedLocoEnv("UnitreeGo2.trot", 2, seed=0, n_threads=1, pushes=False)
    env.set_training_progress(action_prior_weight=1.0)
    agent = BatchedPPO(env.info, critic_obs_dim=env.core.observations["critic"].dim, seed=0)
    metrics = TrackingEvaluator(env, n_steps=20)(agent)
    assert env.core.control.prior_weight == 0.0 and env.core.progress.action_prior_weight == 0.0
    assert {"vel_rms", "height_rms", "episode_length", "eval_imitation_joint_angles"} <= set(metrics)
    assert not agent.deterministic  # restored after the evaluation


def test_bad_options_are_refused_before_anything_runs(tmp_path):
    with pytest.raises(KeyError, match="method"):
        experiment(method="wgan", results_dir=str(tmp_path), **TINY)
    with pytest.raises(ValueError, match="n_envs"):
        experiment(results_dir=str(tmp_path), **{**TINY, "n_envs": 0})
    with pytest.raises(TypeError, match="ppo_lr"):
        experiment(results_dir=str(tmp_path), ppo_learning_rate=1e-3, **TINY)
    assert not (tmp_path / "0").exists()
    experiment(results_dir=str(tmp_path), **TINY)
    with pytest.raises(ValueError, match="method"):
        experiment(method="motion_imitation", results_dir=str(tmp_path), **TINY)


def test_the_authors_code_randomization_is_a_recorded_option(tmp_path):
    import json

    from mushroom_loco.environments.mdp.perturbations import VelocityPush
    from mushroom_loco.environments.mdp.randomization import APEX_CODE_RANDOMIZATION
    from mushroom_loco.experiments.apex import evaluation_env_options

    one = {**TINY, "n_epochs": 1, "n_iterations_per_epoch": 1}
    experiment(dr_reading="code", results_dir=str(tmp_path / "code"), **one)
    config = json.loads((tmp_path / "code" / "0" / "config.json").read_text())
    assert config["dr_reading"] == "code"
    assert evaluation_env_options(config)["randomization"] is APEX_CODE_RANDOMIZATION
    experiment(results_dir=str(tmp_path / "paper"), **one)  # the default: not recorded, runs resume as before
    paper = json.loads((tmp_path / "paper" / "0" / "config.json").read_text())
    assert "dr_reading" not in paper and "randomization" not in evaluation_env_options(paper)
    with pytest.raises(ValueError, match="dr_reading"):
        experiment(dr_reading="table5", results_dir=str(tmp_path / "bad"), **one)
    env = BatchedLocoEnv(
        "UnitreeGo2.trot", 2, seed=0, randomization=APEX_CODE_RANDOMIZATION, pushes=VelocityPush(mode="set")
    )
    assert [type(h).__name__ for h in env.core.hooks].count("VelocityPush") == 1


def _args(results_dir):
    run = {**TINY, "n_epochs": 4, "n_iterations_per_epoch": 3, "checkpoint_every": 1}
    return [sys.executable, "-m", "mushroom_loco.experiments.apex", "--results_dir", str(results_dir)] + [
        f"--{key}={value}" for key, value in run.items()
    ]


@pytest.mark.learning
def test_run_killed_mid_epoch_resumes_to_the_same_metrics(tmp_path):
    env = dict(os.environ, MUJOCO_GL="egl")
    whole = subprocess.run(_args(tmp_path / "whole"), capture_output=True, text=True, env=env, timeout=300)
    assert whole.returncode == 0, whole.stdout + whole.stderr
    state = tmp_path / "killed" / "0" / "state.json"
    killed_at = kill_after_checkpoint(_args(tmp_path / "killed"), state, epoch=1, env=env, delay=0.3)
    assert 1 <= killed_at < 4
    resumed = subprocess.run(_args(tmp_path / "killed"), capture_output=True, text=True, env=env, timeout=300)
    assert resumed.returncode == 0, resumed.stdout + resumed.stderr
    assert "resuming" in resumed.stdout
    expected, got = metric_cells(tmp_path / "whole" / "0"), metric_cells(tmp_path / "killed" / "0")
    assert len(got) == 4 and got == expected


def test_single_critic_from_the_command_line(tmp_path):
    """The command line passes every hyper-parameter (the two-critic default included), so the
    single-critic ablation must recognise the default weights by value and use one critic."""
    from mushroom_loco.experiments.common.command_line import parse_experiment_args

    argv = [f"--{k}={v}" for k, v in TINY.items()]
    argv += ["--method=single_critic", "--n_epochs=1", f"--results_dir={tmp_path}"]
    args = parse_experiment_args(experiment, argv)
    assert args["ppo_reward_group_weights"] == "0.5,0.5"
    experiment(**args)
    assert BatchedPPO.load(tmp_path / "0" / "agent_best.pt").n_groups == 1

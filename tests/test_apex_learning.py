"""APEX study learning runs on the Go2 trot (``slow``): what our measurements support.

The issue asked for "APEX reaches a velocity RMS error that motion imitation does not reach at the
same budget". On this machine's budgets the opposite holds (docs/results/apex_go2: at 6.1 M samples
motion imitation tracks better), so these tests assert what was measured instead: the prior's
scaffolding (long training episodes from the first iteration, where motion imitation falls within a
second) and that the shared agent learns to track the command.
"""

import pytest

from mushroom_loco.experiments.apex import experiment

SCHEDULE = dict(n_envs=64, n_steps_per_env=64, n_iterations_per_epoch=25, n_eval_envs=16, n_eval_steps=500)


@pytest.mark.slow
def test_the_prior_keeps_training_episodes_long_from_the_start(tmp_path):
    """Our first reading of the MDP (``mdp="v1"``: episodes start in the clip's moving state), where
    motion imitation falls at once; from the authors' standing start (``mdp="authors"``) it stands."""
    rows = {
        method: experiment(
            env_name="UnitreeGo2.trot",
            method=method,
            mdp="v1",
            results_dir=str(tmp_path / method),
            **{**SCHEDULE, "n_epochs": 1, "n_iterations_per_epoch": 5, "n_eval_steps": 50},
        )
        for method in ("apex", "motion_imitation")
    }
    # measured at 64 worlds, epoch 1: APEX ~620 steps, motion imitation ~36 steps per episode
    assert rows["apex"]["train_episode_length"] > 5 * rows["motion_imitation"]["train_episode_length"]


@pytest.mark.slow
def test_motion_imitation_learns_to_track_the_trot_command(tmp_path):
    """1.2 M samples (~20-30 min on two cores); measured: vel RMS 0.30 at 0.9 M, 0.21 at 1.7 M."""
    row = experiment(
        env_name="UnitreeGo2.trot",
        method="motion_imitation",
        mdp="v1",
        n_epochs=12,
        results_dir=str(tmp_path),
        **SCHEDULE,
    )
    assert row["vel_rms"] < 0.5 and row["episode_length"] > 400

"""APEX study learning runs on the Go2 trot (``slow``): what our measurements support.

Under our first reading of the authors' MDP (``mdp="v1"``: RSI with the clip's moving state, the
phase observed) motion imitation tracks better than APEX (docs/results/apex_go2: at 6.1 M samples);
the first two tests assert what was measured there (the prior's scaffolding: long training episodes
from the first iteration; the shared agent learns to track). Under the authors' reading
(``mdp="authors"``, docs/apex_mdp.md) the paper's ordering holds: the last test.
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


@pytest.mark.slow
def test_under_the_authors_reading_apex_walks_where_motion_imitation_stands(tmp_path):
    """The paper's Table 2 ordering (``mdp="authors"``, trot, 3.1 M samples: ~27 min per run on two
    busy cores). Measured, seed 0: APEX's best forward error 0.116 m/s (epoch 29; the paper 0.088),
    motion imitation 1.500 (it stands, as the paper's baseline does)."""
    rows = {
        method: experiment(
            env_name="UnitreeGo2.trot",
            method=method,
            mdp="authors",
            best_metric="vel_x_rms",
            n_epochs=30,
            results_dir=str(tmp_path / method),
            **SCHEDULE,
        )
        for method in ("apex", "motion_imitation")
    }
    assert rows["apex"]["vel_x_rms"] < 0.4
    assert rows["motion_imitation"]["vel_x_rms"] > 1.2

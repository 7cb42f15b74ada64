"""The two readings of the APEX authors' MDP (docs/apex_mdp.md): what ``mdp="authors"`` changes in
the Go2 env and the study, and that ``mdp="v1"`` (and runs of before the option) stay as they were."""

import json

import numpy as np
import pytest

from mushroom_loco.environments import BatchedLocoEnv
from mushroom_loco.evaluation.tracking import TrackingEvaluator
from mushroom_loco.experiments.apex import MDP_READINGS, evaluation_env_options, experiment

OFF = dict(pushes=False, randomization=None)


def test_the_authors_reading_starts_standing_and_hides_the_phase_from_the_actor():
    v1 = BatchedLocoEnv("UnitreeGo2.trot", 4, seed=0, **OFF)
    authors = BatchedLocoEnv("UnitreeGo2.trot", 4, seed=0, **OFF, **MDP_READINGS.get("authors"))
    v1.reset(), authors.reset()
    assert authors.observation.dim == v1.observation.dim - 1  # phase_linear gone from the policy
    assert authors.observations["critic"].dim == v1.observations["critic"].dim  # the critic keeps it
    np.testing.assert_array_equal(authors.core.qvel, 0.0)  # the default pose, at rest
    assert np.abs(v1.core.qvel[:, 0]).max() > 0.5  # RSI: the clip's moving state
    np.testing.assert_array_equal(authors.core.hooks[0].frame, 0)
    gaits = BatchedLocoEnv("UnitreeGo2.gaits", 2, seed=0, **OFF, **MDP_READINGS.get("authors"))
    assert "phase_linear" in gaits.observation.parts  # the phase selects the gait: always observed


def test_rewards_compare_with_the_frame_the_prior_pulled_towards():
    envs = {
        frame: BatchedLocoEnv(
            "UnitreeGo2.trot", 2, seed=0, **OFF, reference_state_init=False, reward_frame=frame
        )
        for frame in ("next", "prior")
    }
    for env in envs.values():
        env.reset()
    for _ in range(3):
        out = {frame: env.step(np.zeros((2, 12))) for frame, env in envs.items()}
    np.testing.assert_array_equal(envs["next"].core.qpos, envs["prior"].core.qpos)  # same dynamics
    assert (envs["prior"].reference.scored_frame == 2).all() and (
        envs["next"].reference.scored_frame == 3
    ).all()
    reward = {frame: info["reward_imitation_joint_angles"] for frame, (_, _, _, info) in out.items()}
    assert not np.allclose(reward["next"], reward["prior"])


def test_the_undamped_prior_drops_only_the_priors_damping():
    for damping, expected in ((True, 1.0 + 0.5), (False, 1.0)):
        env = BatchedLocoEnv("UnitreeGo2.trot", 1, seed=0, **OFF, prior_damping=damping)
        env.set_training_progress(action_prior_weight=0.5)
        env.reset()
        env.step(np.zeros((1, 12)))
        _, b, c, _ = env.control.linear_law()
        np.testing.assert_allclose(b, env.control.kp * 1.5)  # the prior's stiffness either way
        np.testing.assert_allclose(c, env.control.kd * expected)


def test_the_forward_metric_counts_forward_velocity_after_the_skipped_steps():
    class Still:
        deterministic = True

        def draw_action(self, obs):
            return np.zeros((len(obs), 12))

    env = BatchedLocoEnv("UnitreeGo2.trot", 2, seed=0, **OFF, reference_state_init=False)
    metrics = TrackingEvaluator(env, 30, forward_metric=True, skip_steps=10)(Still())
    assert 1.0 < metrics["vel_x_rms"] < 2.5  # a robot that does not walk: about the 1.5 m/s command
    assert "vel_x_rms" not in TrackingEvaluator(env, 30)(Still())
    with pytest.raises(ValueError, match="skip_steps"):
        TrackingEvaluator(env, 30, skip_steps=30)


def test_v1_is_not_recorded_so_runs_of_before_the_option_resume(tmp_path):
    small = dict(
        n_epochs=1, n_iterations_per_epoch=1, n_envs=2, n_steps_per_env=4, n_eval_envs=1, n_eval_steps=4
    )
    experiment(mdp="v1", results_dir=str(tmp_path / "v1"), **small)
    config = json.loads((tmp_path / "v1" / "0" / "config.json").read_text())
    assert "mdp" not in config
    assert evaluation_env_options(config)[
        "pd_law"
    ] == "python" and "policy_phase" not in evaluation_env_options(config)
    experiment(mdp="authors", best_metric="vel_x_rms", results_dir=str(tmp_path / "authors"), **small)
    config = json.loads((tmp_path / "authors" / "0" / "config.json").read_text())
    assert config["mdp"] == "authors" and evaluation_env_options(config)["policy_phase"] is False
    with pytest.raises(ValueError, match="another configuration"):  # the old folder is not silently re-read
        experiment(mdp="authors", results_dir=str(tmp_path / "v1"), **{**small, "n_epochs": 2})
    with pytest.raises(ValueError, match="vel_x_rms"):
        experiment(mdp="v1", best_metric="vel_x_rms", results_dir=str(tmp_path / "x"), **small)


def test_each_table_2_method_differs_from_apex_only_where_the_authors_code_does():
    """Motion imitation: the prior off (``control_type: position``), nothing else; the single-critic
    ablation: one critic; AMP: no prior, a discriminator's reward in the imitation group's place.
    Same env (DR, pushes, regularization, task terms) for all of them."""
    from dataclasses import replace

    from mushroom_loco.experiments.apex import METHODS, method_env_options

    apex = METHODS.get("apex")
    assert METHODS.get("motion_imitation") == replace(apex, prior=False)
    assert METHODS.get("single_critic") == replace(apex, multi_critic=False)
    assert METHODS.get("amp") == replace(apex, prior=False, adversarial="AMP")
    base = method_env_options(apex)
    assert (
        method_env_options(METHODS.get("motion_imitation"))
        == base
        == method_env_options(METHODS.get("single_critic"))
    )
    assert method_env_options(METHODS.get("amp")) == {**base, "discriminator_features": True}


def test_a_step_with_every_world_masked_out_moves_nothing():
    """The per-substep PD path once raised a broadcast error on an all-False mask."""
    env = BatchedLocoEnv("UnitreeGo2.trot", 3, seed=0, **OFF)
    env.reset()
    before = env.core.qpos.copy()
    _, _, absorbing, _ = env.step(np.zeros((3, 12)), mask=np.zeros(3, dtype=bool))
    np.testing.assert_array_equal(env.core.qpos, before)
    assert not absorbing.any()

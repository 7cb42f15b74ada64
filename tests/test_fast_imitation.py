"""The fast batched experiment (issue 16): runs, options, the absorbing-state style reward,
behaviour cloning and the A1's reference gait cycles; the slow test is the learning claim."""

from pathlib import Path

import numpy as np
import pytest
import torch

from mushroom_loco.algorithms.adversarial import AdversarialComponent, ExpertSamples, preset
from mushroom_loco.algorithms.adversarial.absorbing import AbsorbingStyleReward, absorbing_row, with_indicator
from mushroom_loco.algorithms.behavior_cloning import clone_behaviour
from mushroom_loco.algorithms.ppo import BatchedPPO, PPOConfig
from mushroom_loco.datasets import load_dataset
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.tasks.a1_reference import walking_cycles
from mushroom_loco.experiments.common.runner import read_metrics
from mushroom_loco.experiments.fast_imitation import FAST, experiment

DATA = Path(__file__).parent / "data" / "a1_expert_small.npz"
TINY = dict(
    n_epochs=2,
    n_iterations_per_epoch=2,
    n_envs=4,
    n_steps_per_env=16,
    n_eval_envs=2,
    n_eval_steps=40,
    ppo_actor_hidden="16",
    ppo_critic_hidden="16",
    disc_hidden="16",
    disc_batch_size=64,
)


@pytest.mark.parametrize(
    "options",
    [
        dict(env_name="UnitreeA1.straight.torque", algorithm="GAILfO"),
        dict(FAST, air_time_reward=0.5),
        dict(
            env_name="UnitreeA1.straight.torque",
            algorithm="VAILfO",
            absorbing=True,
            disc_reward="logit",
            bc_epochs=1,
        ),
    ],
    ids=["gailfo", "fast", "vailfo_absorbing_bc"],
)
def test_runs_write_walking_metrics_and_repeat_exactly(options, tmp_path):
    runs = []
    for folder in ("a", "b"):
        experiment(dataset_path=str(DATA), seed=2, results_dir=str(tmp_path / folder), **{**TINY, **options})
        runs.append(read_metrics(tmp_path / folder / "2"))
    rows = runs[0]
    assert len(rows) == 2 and rows[-1]["env_steps"] == 2 * 2 * 4 * 16
    for column in ("R", "R_min", "forward_speed", "touchdowns_per_s", "touchdowns_per_s_FR", "disc_loss"):
        assert column in rows[-1]
    assert 0.0 <= rows[-1]["R"] <= 40.0 and rows[-1]["R_min"] <= rows[-1]["R"]
    timing = ("wall_time", "collect_time", "learn_time", "train_steps_per_s")
    for a, b in zip(*runs):  # one seed, the same curve
        np.testing.assert_equal(  # NaN equals NaN here (no episode ended in a column's window)
            {k: v for k, v in a.items() if k not in timing}, {k: v for k, v in b.items() if k not in timing}
        )
    assert (tmp_path / "a" / "2" / "expert_gait.json").is_file()


def test_bad_options_say_what_was_expected(tmp_path):
    for bad, match in (
        (dict(algorithm="GAIL"), "GAILfO"),
        (dict(task_reward=-1.0), "task_reward"),
        (dict(air_time_reward=1.0), "needs task_reward"),
        (dict(bc_epochs=-2), "bc_epochs"),
        (dict(best_metric="J"), "best_metric"),
    ):
        with pytest.raises(ValueError, match=match):
            experiment(dataset_path=str(DATA), results_dir=str(tmp_path), **{**TINY, **bad})


def test_absorbing_state_reward_adds_its_value_at_a_fall_and_trains_on_it():
    config = preset("GAILfO", reward="logit", hidden=(8,), batch_size=32)
    rng = np.random.default_rng(0)
    positives = with_indicator(rng.normal(size=(64, 6)), 2)
    component = AdversarialComponent(positives.shape[1], config, ExpertSamples(positives))
    style = AbsorbingStyleReward(component, "disc", 2, gamma=0.9)

    class Env:
        def observe(self, group):
            return np.zeros((3, 3))

    style.start(Env())
    rows = rng.normal(size=(3, 3))
    falls = np.array([False, True, False])
    reward = style.step({"obs_disc": rows, "absorbing": falls})
    plain = component.reward(with_indicator(np.concatenate([np.zeros((3, 3)), rows], axis=1), 2))
    r_abs = component.reward(absorbing_row(3, 2))[0]
    np.testing.assert_allclose(reward, plain + falls * 9.0 * r_abs, rtol=1e-6)
    assert np.array_equal(absorbing_row(3, 2), [[0, 0, 0, 1, 0, 0, 0, 1]])
    log = style.update()
    assert style.n_falls == 1 and log["disc_steps"] >= 1
    with pytest.raises(ValueError, match="gamma"):
        AbsorbingStyleReward(component, "disc", 2, gamma=1.0)


def test_behaviour_cloning_fits_the_actions_and_checks_shapes():
    env = BatchedLocoEnv("UnitreeA1.straight.torque", 1, n_threads=1)
    agent = BatchedPPO(env.info, PPOConfig(actor_hidden=(32,), critic_hidden=(16,)), seed=0)
    dataset = load_dataset(DATA)
    obs = env.obs_from_state(dataset.qpos, dataset.qvel, dataset.goals)
    errors = clone_behaviour(agent, obs, dataset.actions, epochs=30, seed=0)
    assert errors["bc_mse_after"] < 0.3 * errors["bc_mse_before"]
    with torch.no_grad():
        mean = agent.model.actor(agent.model.obs_normalizer(torch.as_tensor(obs, dtype=torch.float32)))
    assert float(((mean.numpy() - dataset.actions) ** 2).mean()) == pytest.approx(
        errors["bc_mse_after"], rel=1e-4
    )
    with pytest.raises(ValueError, match=r"\(N, 12\)"):
        clone_behaviour(agent, obs, dataset.actions[:, :6], epochs=1)
    bad = obs.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        clone_behaviour(agent, bad, dataset.actions, epochs=1)


def test_walking_cycles_are_whole_gait_periods_of_each_trajectory():
    dataset = load_dataset(DATA)
    clips = walking_cycles(dataset, start=0.5, n_cycles=4, period=0.5)
    assert len(clips) == 2 and all(len(c.qpos) == 200 for c in clips)
    np.testing.assert_array_equal(clips[1].qpos, dataset.qpos[300 + 50 : 300 + 250])
    with pytest.raises(ValueError, match="too short"):
        walking_cycles(dataset, start=1.0, n_cycles=8, period=0.5)
    with pytest.raises(ValueError, match="gait_timing"):
        walking_cycles(dataset)


@pytest.mark.slow
def test_fast_configuration_reaches_r_900_on_the_straight_task_within_600k_steps(tmp_path):
    from mushroom_loco.datasets import save_dataset
    from mushroom_loco.expert_generation.pipeline import GenerationConfig, generate

    dataset, _ = generate(
        GenerationConfig(directions=(0.0,), n_noise_seeds=3, samples_per_trajectory=10_000, seed=0),
        quiet=True,
    )
    path = save_dataset(dataset, tmp_path / "expert.npz")
    # 30 epochs × 10 iterations × 64 worlds × 32 steps = 614 400 steps; seed 0 reached R 952 at 348 k
    experiment(dataset_path=str(path), n_epochs=30, seed=0, results_dir=str(tmp_path / "run"), **FAST)
    rows = read_metrics(tmp_path / "run" / "0")
    assert max(row["R"] for row in rows) >= 900.0

"""Off-policy adversarial imitation (algorithms/sac.py, algorithms/dac.py): DAC's absorbing state
and time-outs in a hand-built buffer, a discriminator that sees only (s, s') in the fO forms and
(s, a) with the action zeroed at the absorbing state in the others, VAIL's bottleneck, and
point-mass runs that imitate the expert without a reward."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from mushroom_rl.core import MDPInfo
from mushroom_rl.utils.spaces import Box
from point_mass_imitation import mean_return, point_mass_task

from mushroom_loco.algorithms.dac import DAC, VDAC, DACfO, VDACfO
from mushroom_loco.algorithms.demonstrations import DemonstrationError, Demonstrations
from mushroom_loco.algorithms.sac import SAC, SACConfig

# a tiny off-policy thesis run: 200 steps an epoch, SAC warm after 100
TINY_RUN = dict(
    n_steps_per_epoch=200,
    n_steps_per_fit=50,
    n_eval_episodes=1,
    expert_samples=300,
    expert_noise_seeds=1,
    checkpoint_every=1,
    sac_warmup=100,
    sac_batch_size=32,
    sac_replay_size=5_000,
)
SMALL = SACConfig(
    actor_hidden=(64, 64), critic_hidden=(64, 64), warmup=1000, batch_size=128, replay_size=100_000
)


def info(obs_dim: int = 3, act_dim: int = 2, gamma: float = 0.99) -> MDPInfo:
    return MDPInfo(
        Box(-np.ones(obs_dim), np.ones(obs_dim)), Box(-np.ones(act_dim), np.ones(act_dim)), gamma, 100
    )


def transitions(absorbing: list[bool], last: list[bool], obs_dim: int = 3):
    """A mushroom-rl dataset of len(absorbing) transitions with states 1, 2, ... in every entry."""
    out = []
    for k, (fell, ended) in enumerate(zip(absorbing, last)):
        s = np.full(obs_dim, k + 1.0)
        out.append((s, np.full(2, 0.5), float(k), s + 0.5, fell, ended))
    return out


def test_falls_lead_into_the_absorbing_state_and_time_outs_bootstrap():
    """The middle transition falls, the last times out: the fall is stored as the move into the
    absorbing state (indicator 1, zeros) plus its self-loop, both non-terminal; the time-out keeps
    its real next state and is not terminal either; real states carry the indicator 0."""
    agent = SAC(info(), SMALL, absorbing_state=True)
    agent.store(*_parsed(transitions([False, True, False], [False, True, True])))
    buffer = agent.buffer
    assert len(buffer) == 4  # three transitions and one absorbing self-loop
    np.testing.assert_array_equal(buffer.states[:3, -1], 0.0)
    np.testing.assert_array_equal(buffer.next_states[1], [0.0, 0.0, 0.0, 1.0])  # s_abs
    np.testing.assert_array_equal(buffer.states[3], [0.0, 0.0, 0.0, 1.0])
    np.testing.assert_array_equal(buffer.next_states[3], [0.0, 0.0, 0.0, 1.0])  # s_abs -> s_abs
    np.testing.assert_array_equal(buffer.dones[:4], 0.0)
    np.testing.assert_array_equal(buffer.next_states[2], [3.5, 3.5, 3.5, 0.0])  # time-out: real s'
    plain = SAC(info(), SMALL)
    plain.store(*_parsed(transitions([False, True, False], [False, True, True])))
    np.testing.assert_array_equal(plain.buffer.dones[:3], [0.0, 1.0, 0.0])  # a fall ends the bootstrap
    assert len(plain.buffer) == 3 and plain.buffer.states.shape[1] == 3


def _parsed(dataset):
    from mushroom_rl.utils.dataset import parse_dataset

    states, actions, rewards, next_states, absorbing, _ = parse_dataset(dataset)
    return states, actions, rewards, next_states, absorbing.astype(bool)


def test_the_discriminator_sees_only_state_pairs_and_scores_the_absorbing_state():
    rng = np.random.default_rng(0)
    demos = Demonstrations(states=rng.normal(size=(200, 3)), next_states=rng.normal(size=(200, 3)))
    agent = DACfO(info(), demos, SMALL)
    assert agent.features.size == 2 * (3 + 1)  # (s, s') with the indicator; no action
    s, s2 = agent.with_indicator(rng.normal(size=(5, 3))), agent.with_indicator(rng.normal(size=(5, 3)))
    np.testing.assert_array_equal(
        agent.style_reward(s, np.zeros((5, 2)), s2), agent.style_reward(s, np.ones((5, 2)), s2)
    )
    absorbed = agent.with_indicator(np.zeros((1, 3)), 1.0)
    assert np.isfinite(agent.style_reward(absorbed, np.zeros((1, 2)), absorbed)).all()
    # the rewards SAC learns from are the discriminator's, recomputed when a minibatch is drawn
    agent.store(*_parsed(transitions([False, True, False], [False, True, True])))
    assert agent.discriminator.replay is not None and len(agent.discriminator.replay) == 4
    with pytest.raises(DemonstrationError, match="3 features"):
        DACfO(info(), Demonstrations(states=np.zeros((5, 4)), next_states=np.zeros((5, 4))), SMALL)


def test_the_state_action_forms_see_actions_except_at_the_absorbing_state():
    rng = np.random.default_rng(0)
    states, next_states = rng.normal(size=(200, 3)), rng.normal(size=(200, 3))
    demos = Demonstrations(states=states, next_states=next_states, actions=rng.uniform(-1, 1, (200, 2)))
    agent = DAC(info(), demos, SMALL)
    assert agent.features.size == (3 + 1) + 2  # (s, a) with the indicator; no s'
    s, s2 = agent.with_indicator(rng.normal(size=(5, 3))), agent.with_indicator(rng.normal(size=(5, 3)))
    a = rng.uniform(-1, 1, (5, 2))
    assert not np.allclose(agent.style_reward(s, a, s2), agent.style_reward(s, -a, s2))
    np.testing.assert_array_equal(agent.style_reward(s, a, s2), agent.style_reward(s, a, s2[::-1]))
    # the absorbing state's reward is one number whatever the action (its closed-form value's premise)
    absorbed = agent.with_indicator(np.zeros((2, 3)), 1.0)
    np.testing.assert_array_equal(
        agent.style_reward(absorbed, np.array([[1.0, -1.0], [0.3, 0.2]]), absorbed),
        agent.style_reward(absorbed, np.zeros((2, 2)), absorbed),
    )
    with pytest.raises(DemonstrationError, match="needs expert actions of the env's 2"):
        DAC(info(), Demonstrations(states=states, next_states=next_states), SMALL)
    with pytest.raises(DemonstrationError, match="got 3"):
        VDAC(info(), Demonstrations(states, next_states, rng.normal(size=(200, 3))), SMALL)


def test_the_variational_forms_train_a_bottlenecked_discriminator():
    rng = np.random.default_rng(0)
    demos = Demonstrations(rng.normal(size=(200, 3)), rng.normal(size=(200, 3)), rng.uniform(-1, 1, (200, 2)))
    for cls, plain in ((VDAC, DAC), (VDACfO, DACfO)):
        agent = cls(info(), demos, SMALL)
        assert hasattr(agent.discriminator.discriminator, "encoder")  # the bottleneck's encoder
        assert not hasattr(plain(info(), demos, SMALL).discriminator.discriminator, "encoder")
        agent.store(*_parsed(transitions([False, True, False], [False, True, True])))
        log = agent.disc_log[-1]
        assert np.isfinite(log["disc_kl"]) and log["disc_kl"] > 0 and log["beta"] >= 0


def test_the_exact_absorbing_value_replaces_the_critics_on_absorbing_rows_only():
    """absorbing_value="exact": a row whose next state is absorbing bootstraps from the closed form
    (r_abs − α E log π) / (1 − γ); the others from the target critics as before."""
    from dataclasses import replace

    rng = np.random.default_rng(0)
    demos = Demonstrations(states=rng.normal(size=(200, 3)), next_states=rng.normal(size=(200, 3)))
    agent = DACfO(info(gamma=0.9), demos, replace(SMALL, absorbing_value="exact"))
    learned = DACfO(info(gamma=0.9), demos, SMALL)
    learned.actor.load_state_dict(agent.actor.state_dict())
    learned.target_critics.load_state_dict(agent.target_critics.state_dict())
    absorbed = agent.with_indicator(np.zeros((1, 3)), 1.0)
    s2 = torch.as_tensor(np.concatenate([agent.with_indicator(rng.normal(size=(3, 3))), absorbed, absorbed]))
    alpha = torch.tensor(0.2)
    torch.manual_seed(0)
    agent.generator.manual_seed(1)
    exact = agent._next_values(s2, alpha)
    learned.generator.manual_seed(1)
    bootstrapped = learned._next_values(s2, alpha)
    torch.testing.assert_close(exact[:3], bootstrapped[:3])  # live rows: the critics, same draws
    r_abs = float(agent.style_reward(absorbed, np.zeros((1, 2)), absorbed)[0])
    value = float(exact[3])
    assert value == float(exact[4])
    # the entropy term is drawn (64 actions): the value is r_abs / (1 − γ) plus α·entropy / (1 − γ)
    assert abs(value - r_abs / 0.1) < 0.2 * 10 * 5  # |α log π| of a 2-D squashed Gaussian < 5 here
    assert not torch.isclose(exact[3], bootstrapped[3])
    with pytest.raises(ValueError, match="absorbing_value"):
        SACConfig(absorbing_value="guessed")


def test_sac_needs_a_bounded_action_box_and_sane_settings():
    unbounded = MDPInfo(
        Box(-np.ones(3), np.ones(3)), Box(-np.inf * np.ones(2), np.inf * np.ones(2)), 0.99, 10
    )
    with pytest.raises(ValueError, match="bounded box"):
        SAC(unbounded)
    with pytest.raises(ValueError, match="updates_per_step"):
        SACConfig(updates_per_step=0.0)


def test_batched_actions_and_the_warm_up():
    agent = SAC(info(), SMALL, seed=1)
    assert agent.draw_action(np.zeros(3)).shape == (2,)
    assert agent.draw_action(np.zeros((7, 3))).shape == (7, 2)  # N worlds at once (VectorCore)
    agent.deterministic = True  # the deterministic policy acts with the actor, also in the warm-up
    a = agent.draw_action(np.zeros((2, 3)))
    np.testing.assert_array_equal(a[0], a[1])


def point_mass_scores(algorithm: type, n_rounds: int = 12) -> list[float]:
    """The deterministic policy's score (J − J_random)/(J_expert − J_random) after each 1000 steps
    of ``algorithm`` on the point mass's 50 expert episodes, no reward."""
    from mushroom_rl.core import Core

    torch.set_num_threads(1)
    task = point_mass_task(0)
    agent = algorithm(task.env.info, task.demonstrations, SMALL, seed=0)
    core = Core(agent, task.env)
    scores = []
    for _ in range(n_rounds):
        core.learn(n_steps=1000, n_steps_per_fit=50, quiet=True)
        agent.deterministic = True
        scores.append((mean_return(agent, task.env) - task.j_random) / (task.j_expert - task.j_random))
        agent.deterministic = False
    return scores


@pytest.mark.learning
def test_dacfo_imitates_the_point_mass_expert_without_a_reward():
    """From (s, s') only: score ≥ 0.85 within 12 k steps (measured: 0.90 at 9 k, 1.02 at 12 k; SAC on
    the true reward: 0.99 at 4 k)."""
    scores = point_mass_scores(DACfO)
    assert max(scores[8:]) >= 0.85, scores


@pytest.mark.learning
def test_dac_imitates_the_point_mass_expert_from_state_action_pairs():
    """DAC's own form, (s, a): score ≥ 0.85 within 12 k steps (measured: 0.92 at 5 k, 0.99 at 12 k)."""
    scores = point_mass_scores(DAC)
    assert max(scores[8:]) >= 0.85, scores


def test_the_off_policy_experiment_writes_a_run_whose_agent_loads(tmp_path):
    from mushroom_loco.environments import LocoEnv
    from mushroom_loco.experiments.off_policy_imitation import experiment

    row = experiment(n_epochs=2, results_dir=str(tmp_path), **TINY_RUN)
    assert {"R_deterministic", "R_gait_stochastic", "disc_acc_expert", "imitation_reward"} <= set(row)
    agent = SAC.load(tmp_path / "0" / "agent_best.pt")
    agent.deterministic = True
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=0)
    action = agent.draw_action(env.reset())
    assert action.shape == (12,) and np.all(np.abs(action) <= 1.0)
    with pytest.raises(TypeError, match="did you mean 'sac_warmup'"):
        experiment(sac_warmpu=10, results_dir=str(tmp_path / "typo"))


def test_the_state_action_form_runs_on_torque_data_and_refuses_position_control(tmp_path):
    """The MPC expert's actions are torques: DAC (s, a) runs on the torque task and is refused on
    the position-controlled one, where only the fO forms apply."""
    from mushroom_loco.experiments.off_policy_imitation import experiment

    row = experiment(algorithm="VDAC", n_epochs=1, results_dir=str(tmp_path / "vdac"), **TINY_RUN)
    assert np.isfinite(row["R_deterministic"]) and row["disc_kl"] > 0
    assert type(SAC.load(tmp_path / "vdac" / "0" / "agent_best.pt")) is SAC
    with pytest.raises(ValueError, match="DAC imitates actions.*'torque' actions"):
        experiment(
            algorithm="DAC",
            env_name="UnitreeA1.straight.position",
            n_epochs=1,
            results_dir=str(tmp_path / "position"),
            **TINY_RUN,
        )
    with pytest.raises(KeyError, match="off-policy imitation algorithm"):
        experiment(algorithm="GAIL", n_epochs=1, results_dir=str(tmp_path / "gail"), **TINY_RUN)


def test_an_off_policy_run_extended_after_a_checkpoint_equals_the_longer_run(tmp_path):
    """The replay buffer, the discriminator, SAC's optimizers and generators resume exactly."""
    import csv

    from mushroom_loco.experiments.off_policy_imitation import experiment

    common = dict(TINY_RUN, seed=0)
    experiment(n_epochs=3, results_dir=str(tmp_path / "whole"), **common)
    experiment(n_epochs=2, results_dir=str(tmp_path / "extended"), **common)
    (tmp_path / "extended" / "0" / "done").unlink()
    experiment(n_epochs=3, results_dir=str(tmp_path / "extended"), **common)

    def cells(name):
        with (tmp_path / name / "0" / "metrics.csv").open() as f:
            return [{k: v for k, v in row.items() if k != "wall_time"} for row in csv.DictReader(f)]

    assert len(cells("whole")) == 3 and cells("extended") == cells("whole")


def test_a_warm_start_takes_the_networks_and_acts_with_the_actor_from_the_first_step(tmp_path):
    trained = SAC(info(), SMALL, seed=1)
    trained.log_alpha.data.fill_(-1.5)
    trained.save(tmp_path / "agent.pt")
    agent = SAC(info(), SMALL, seed=2)
    agent.warm_start(tmp_path / "agent.pt")
    for ours, theirs in ((agent.actor, trained.actor), (agent.critics, trained.critics)):
        for a, b in zip(ours.state_dict().values(), theirs.state_dict().values()):
            assert torch.equal(a, b)
    assert float(agent.log_alpha.detach()) == -1.5 and agent.buffer.n_added == 0
    # the stochastic policy acts with the actor, not with the warm-up's uniform draws
    generator = torch.Generator().set_state(agent.generator.get_state())
    obs = np.zeros((4, 3), np.float32)
    expected = trained.actor(torch.as_tensor(obs), False, generator)[0].detach().numpy()
    np.testing.assert_array_equal(agent.draw_action(obs), expected)
    assert not SAC(info(), SMALL, seed=2).warm_started  # a fresh agent still warms up uniformly


def test_a_warm_start_refuses_deployment_files_and_other_agents(tmp_path):
    from mushroom_loco.algorithms.checkpoint import CheckpointError

    SAC(info(), SMALL).save(tmp_path / "actor.pt", policy_only=True)
    SAC(info(), SMALL).save(tmp_path / "small.pt")
    SAC(info(), SACConfig(actor_hidden=(32,), critic_hidden=(32,))).save(tmp_path / "other_sizes.pt")
    SAC(info(), SMALL, absorbing_state=True).save(tmp_path / "absorbing.pt")
    wide = MDPInfo(Box(-np.ones(3), np.ones(3)), Box(-2 * np.ones(2), 2 * np.ones(2)), 0.99, 100)
    SAC(wide, SMALL).save(tmp_path / "wide_box.pt")
    agent = SAC(info(), SMALL)
    cases = {
        "actor.pt": "deployment file",
        "other_sizes.pt": "other network sizes",
        "absorbing.pt": "absorbing_state=True",
        "wide_box.pt": "another action box",
    }
    for name, message in cases.items():
        with pytest.raises(CheckpointError, match=message):
            agent.warm_start(tmp_path / name)
    assert not agent.warm_started
    with pytest.raises(FileNotFoundError, match="no checkpoint"):
        agent.warm_start(tmp_path / "missing.pt")
    agent.warm_start(tmp_path / "small.pt")
    assert agent.warm_started


def test_an_off_policy_run_warm_started_from_another_tasks_agent(tmp_path):
    """The straight run's agent starts an 8-direction run; the file is recorded, a missing or
    deployment file is refused before any run folder is written."""
    import json

    from mushroom_loco.algorithms.checkpoint import CheckpointError
    from mushroom_loco.experiments.off_policy_imitation import experiment

    experiment(algorithm="DAC", n_epochs=1, results_dir=str(tmp_path / "straight"), **TINY_RUN)
    source = tmp_path / "straight" / "0" / "agent_best.pt"
    row = experiment(
        algorithm="DAC",
        env_name="UnitreeA1.8dir.torque",
        init_agent=str(source),
        n_epochs=1,
        results_dir=str(tmp_path / "8dir"),
        **TINY_RUN,
    )
    assert np.isfinite(row["R_deterministic"])
    config = json.loads((tmp_path / "8dir" / "0" / "config.json").read_text())
    assert config["init_agent"] == str(source.resolve())
    straight = json.loads((tmp_path / "straight" / "0" / "config.json").read_text())
    assert "init_agent" not in straight  # runs from scratch record nothing new
    with pytest.raises(FileNotFoundError, match="init_agent"):
        experiment(init_agent=str(tmp_path / "nope.pt"), results_dir=str(tmp_path / "missing"), **TINY_RUN)
    assert not (tmp_path / "missing").exists()
    SAC.load(source).save(tmp_path / "actor.pt", policy_only=True)
    with pytest.raises(CheckpointError, match="deployment file"):
        experiment(
            algorithm="DAC",
            init_agent=str(tmp_path / "actor.pt"),
            results_dir=str(tmp_path / "d"),
            **TINY_RUN,
        )
    assert not (tmp_path / "d" / "0" / "config.json").exists()


def test_an_off_policy_run_in_the_heading_frame_records_it_and_observes_36_features(tmp_path):
    import json

    from mushroom_loco.experiments.off_policy_imitation import experiment

    experiment(heading_frame=True, n_epochs=1, results_dir=str(tmp_path), **TINY_RUN)
    config = json.loads((tmp_path / "0" / "config.json").read_text())
    assert config["heading_frame"] is True
    agent = SAC.load(tmp_path / "0" / "agent_best.pt")
    assert agent.obs_dim == 36 + 1  # the heading-frame observation and DAC's absorbing indicator
    from mushroom_loco.experiments.evaluation_envs import evaluation_env_options

    assert evaluation_env_options(config) == {"heading_frame": True}  # the zoo's and play's env
    assert evaluation_env_options({"env_name": "UnitreeA1.straight.torque"}) == {}

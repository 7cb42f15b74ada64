"""One loader for every agent file (algorithms/agent_files.py): the class comes from the file, a
SAC-family deployment file holds the actor alone and acts as the agent it came from, and an
off-policy run goes into the model zoo as an APEX or fast-imitation run does."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from mushroom_rl.core import MDPInfo
from mushroom_rl.utils.spaces import Box

from mushroom_loco.algorithms import BatchedPPO, CheckpointError, PPOConfig, load_agent_file
from mushroom_loco.algorithms.checkpoint import save_checkpoint
from mushroom_loco.algorithms.sac import SAC, SACConfig


def info(obs_dim: int = 5, act_dim: int = 3) -> MDPInfo:
    return MDPInfo(
        Box(-np.ones(obs_dim), np.ones(obs_dim)), Box(-np.ones(act_dim), np.ones(act_dim)), 0.99, 100
    )


def test_a_sac_deployment_file_acts_as_its_agent_and_holds_no_critics(tmp_path):
    agent = SAC(info(), SACConfig(actor_hidden=(32, 32), critic_hidden=(32, 32)), absorbing_state=True)
    agent.buffer.n_added = agent.config.warmup  # act with the actor, not the warm-up's uniform draws
    agent.deterministic = True
    full = agent.save(tmp_path / "full.pt")
    policy = agent.save(tmp_path / "policy.pt", policy_only=True)
    payload = torch.load(policy, weights_only=True)
    assert "critics" not in payload and "target_critics" not in payload
    assert policy.stat().st_size < 0.5 * full.stat().st_size

    loaded = load_agent_file(policy)
    assert type(loaded) is SAC and loaded.absorbing_state
    loaded.deterministic = True
    obs = np.random.default_rng(0).uniform(-1, 1, size=(16, 5)).astype(np.float32)
    np.testing.assert_array_equal(loaded.draw_action(obs), agent.draw_action(obs))


def test_the_loader_reads_the_class_from_the_file(tmp_path):
    ppo = BatchedPPO(info(), PPOConfig(actor_hidden=(16,), critic_hidden=(16,)))
    assert type(load_agent_file(ppo.save(tmp_path / "ppo.pt", policy_only=True))) is BatchedPPO
    sac = SAC(info(), SACConfig(actor_hidden=(16,), critic_hidden=(16,)), absorbing_state=True)
    payload = torch.load(sac.save(tmp_path / "sac.pt"), weights_only=True)
    save_checkpoint(tmp_path / "dacfo.pt", {**payload, "agent_class": "DACfO"})  # as a DACfO run saves
    assert isinstance(load_agent_file(tmp_path / "dacfo.pt"), SAC)


@pytest.mark.parametrize(
    "name, content, message",
    [
        ("notes.txt", None, r"expected an agent file, \.pt"),
        ("other.pt", {"agent_class": "QLearning"}, "holds a QLearning agent"),
        ("broken.pt", b"not a checkpoint", "not a readable agent checkpoint"),
    ],
)
def test_a_file_of_another_kind_is_a_clear_error(tmp_path, name, content, message):
    path = tmp_path / name
    if isinstance(content, dict):
        save_checkpoint(path, content)
    else:
        path.write_bytes(content or b"x")
    with pytest.raises(CheckpointError, match=message):
        load_agent_file(path)


def test_an_off_policy_run_goes_into_the_zoo(tmp_path, monkeypatch):
    """A tiny DAC run exported as a zoo entry: the card names the algorithm and the expert's gait,
    the entry loads weights-only as a SAC agent and evaluates."""
    import mushroom_loco.zoo as zoo
    import mushroom_loco.zoo.export as zoo_export
    from mushroom_loco.experiments.off_policy_imitation import experiment

    monkeypatch.setattr(zoo, "POLICY_DIR", tmp_path / "policies")
    monkeypatch.setattr(zoo_export, "POLICY_DIR", tmp_path / "policies")
    experiment(
        algorithm="DAC",
        n_epochs=1,
        n_steps_per_epoch=200,
        n_steps_per_fit=50,
        n_eval_episodes=1,
        expert_samples=300,
        expert_noise_seeds=1,
        sac_warmup=100,
        sac_batch_size=32,
        sac_replay_size=5_000,
        results_dir=str(tmp_path / "run"),
    )
    card = zoo_export.export(tmp_path / "run" / "0", "a1_tiny_dac", n_eval_envs=2)
    assert card["training"]["experiment"] == "DAC" and card["env_name"] == "UnitreeA1.straight.torque"
    assert 1.5 < np.mean(card["expert_gait"]["touchdowns_per_s"]) < 2.5  # the MPC expert's cadence
    assert 0 < card["metrics"]["episode_length"] <= 1000
    payload = torch.load(tmp_path / "policies" / "a1_tiny_dac.pt", weights_only=True)
    assert payload["agent_class"] in ("SAC", "DAC") and "critics" not in payload  # an actor to act with
    entry = zoo.ZooEntry(**{k: v for k, v in card.items() if k in zoo.ZooEntry.__dataclass_fields__})
    policy = zoo.ZooPolicy(entry)
    assert isinstance(policy.agent, SAC) and policy.agent.deterministic

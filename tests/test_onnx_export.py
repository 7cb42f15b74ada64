"""An exported ONNX policy acts as the torch policy does (normalizer included), and a bad file is
refused with its name."""

import json

import numpy as np
import pytest
import torch

from mushroom_loco.algorithms import BatchedPPO, PPOConfig
from mushroom_loco.cli.main import main as cli
from mushroom_loco.deployment.onnx_policy import OnnxPolicy, OnnxPolicyError, export_onnx
from mushroom_loco.deployment.sources import resolve_policy


def trained_looking_agent(obs_dim=45, act_dim=12, seed=0):
    """A BatchedPPO whose normalizer has seen data far from N(0, 1), so dropping it would show."""
    from mushroom_rl.core import MDPInfo
    from mushroom_rl.utils.spaces import Box

    info = MDPInfo(
        Box(-np.inf * np.ones(obs_dim), np.inf * np.ones(obs_dim)),
        Box(-np.ones(act_dim), np.ones(act_dim)),
        0.99,
        1000,
    )
    agent = BatchedPPO(
        info, PPOConfig(actor_hidden=(64, 32), critic_hidden=(32,), activation="elu"), seed=seed
    )
    rng = np.random.default_rng(seed)
    data = torch.as_tensor(rng.normal(3.0, 5.0, size=(500, obs_dim)), dtype=torch.float32)
    agent.model.update_normalizers(data, data)
    return agent


def test_onnx_actions_equal_the_torch_policy_within_1e_5(tmp_path):
    agent = trained_looking_agent()
    agent.deterministic = True
    path = export_onnx(agent, tmp_path / "policy.onnx", {"env_name": "UnitreeGo2.trot"})
    policy = OnnxPolicy(path)
    obs = np.random.default_rng(1).normal(3.0, 8.0, size=(256, agent.obs_dim))  # some beyond the clip
    assert np.abs(policy(obs) - agent.draw_action(obs)).max() < 1e-5
    assert np.abs(policy(obs[0]) - agent.draw_action(obs[0])).max() < 1e-5  # one observation, no batch
    assert policy.metadata["env_name"] == "UnitreeGo2.trot" and policy.act_dim == agent.act_dim


def test_the_policy_refuses_wrong_shapes_and_nans(tmp_path):
    policy = OnnxPolicy(export_onnx(trained_looking_agent(obs_dim=6, act_dim=2), tmp_path / "p.onnx"))
    with pytest.raises(ValueError, match=r"\(N, 6\)"):
        policy(np.zeros((3, 5)))
    with pytest.raises(ValueError, match="NaN"):
        policy(np.full(6, np.nan))


@pytest.mark.parametrize("damage", ["truncate", "garbage", "foreign"])
def test_a_bad_onnx_file_gives_a_clear_error(tmp_path, damage):
    path = export_onnx(trained_looking_agent(obs_dim=6, act_dim=2), tmp_path / "p.onnx")
    data = path.read_bytes()
    if damage == "truncate":
        path.write_bytes(data[: len(data) // 2])
    elif damage == "garbage":
        path.write_bytes(data[:100] + bytes(range(256)) * 4 + data[1124:])
    else:  # a valid ONNX model that is not one of ours
        import onnx

        model = onnx.load(str(path))
        del model.metadata_props[:]
        onnx.save(model, str(path))
    with pytest.raises(OnnxPolicyError, match="p.onnx"):
        OnnxPolicy(path)
    with pytest.raises(FileNotFoundError, match="no ONNX policy"):
        OnnxPolicy(tmp_path / "missing.onnx")


def test_the_export_command_takes_a_zoo_name_and_an_agent_file(tmp_path, capsys):
    out = tmp_path / "go2.onnx"
    assert cli(["export", "go2_trot", "--onnx", "--out", str(out)]) == 0
    policy = OnnxPolicy(out)
    source = resolve_policy("go2_trot")
    assert policy.metadata["env_name"] == source.env_name == "UnitreeGo2.trot"
    agent = BatchedPPO.load(source.agent_path)
    agent.deterministic = True
    obs = np.random.default_rng(2).normal(size=(64, agent.obs_dim))
    assert np.abs(policy(obs) - agent.draw_action(obs)).max() < 1e-5

    agent_file = tmp_path / "run" / "agent_epoch_3.pt"
    agent.save(agent_file)
    (tmp_path / "run" / "config.json").write_text(json.dumps({"env_name": "UnitreeGo2.trot"}))
    assert (
        cli(["export", str(tmp_path / "run"), "--onnx"]) == 0
    )  # a folder without agent_best: the last epoch
    assert OnnxPolicy(agent_file.with_suffix(".onnx")).metadata["source"] == "run/agent_epoch_3"


def test_the_export_command_names_what_is_wrong(tmp_path, capsys):
    assert cli(["export", str(tmp_path / "nothing"), "--onnx"]) == 2
    assert "no run folder, agent file or zoo policy" in capsys.readouterr().err
    (tmp_path / "bad.pt").write_bytes(b"not a checkpoint")
    assert cli(["export", str(tmp_path / "bad.pt"), "--onnx"]) == 2
    assert "bad.pt is not a readable agent checkpoint" in capsys.readouterr().err
    (tmp_path / "file").write_text("")
    with pytest.raises(SystemExit) as exit_:  # refused by argparse, where --out is parsed
        cli(["export", "go2_trot", "--onnx", "--out", str(tmp_path / "file" / "p.onnx")])
    assert exit_.value.code == 2
    assert "argument --out" in capsys.readouterr().err


def test_the_shipped_trot_walks_from_its_onnx_file_in_both_engines(tmp_path):
    """The deploy loop end to end: zoo policy -> ONNX -> onnxruntime acting in MuJoCo and Bullet."""
    from mushroom_loco.deployment.sim_to_sim import evaluate_in_engines

    out = tmp_path / "go2.onnx"
    assert cli(["export", "go2_trot", "--onnx", "--out", str(out)]) == 0
    results = evaluate_in_engines(out, n_worlds=2, n_steps=100, env_options={"pushes": False})
    for engine, metrics in results.items():
        assert metrics["fall_rate"] == 0.0, engine
        assert metrics["vel_rms"] < 0.4, engine  # commands of 0-1.5 m/s are tracked, not stood still

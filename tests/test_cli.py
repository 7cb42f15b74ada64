"""The ``mushroom-loco`` command line: every subcommand's help (fast, one line per option with its
default), ``envs``, ``import``, ``bench``, ``play`` (video headless; the interactive loop against a
stand-in viewer), experiment command lines with per-option help that parse as experiment_launcher
does, a SLURM-style run, and step counts that add up (``VectorCore``, the imitation experiment)."""

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mushroom_loco.cli import bench, envs, import_motion, play, train
from mushroom_loco.cli.main import COMMANDS, main
from mushroom_loco.experiments.common.command_line import experiment_parser, parse_experiment_args
from mushroom_loco.utils.docstrings import option_texts

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("torch", "mujoco", "mushroom_rl")
OWN_PARSERS = {
    "envs": envs.build_parser,
    "play": play.build_parser,
    "import": import_motion.build_parser,
    "bench": bench.build_parser,
    "train": train.build_parser,
}


def run_cli(*args, env=None, timeout=120):
    return subprocess.run(
        [sys.executable, "-m", "mushroom_loco.cli", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        timeout=timeout,
    )


def heavy_modules_after(argv: list[str]) -> tuple[str, list[str]]:
    """(help text, heavy modules imported) of ``main(argv)`` in a fresh interpreter."""
    code = (
        "import contextlib, io, json, sys\n"
        "from mushroom_loco.cli.main import main\n"
        "out = io.StringIO()\n"
        "with contextlib.redirect_stdout(out):\n"
        "    try:\n"
        f"        main({argv!r})\n"
        "    except SystemExit:\n"
        "        pass\n"
        f"print(json.dumps([out.getvalue(), [m for m in {HEAVY!r} if m in sys.modules]]))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60
    )
    assert result.returncode == 0, result.stderr
    text, heavy = json.loads(result.stdout)
    return text, heavy


def undocumented(parser: argparse.ArgumentParser) -> list[str]:
    return [a.dest for a in parser._actions if a.dest != "help" and not (a.help and a.help.strip())]


def test_top_level_help_lists_every_command_without_heavy_imports():
    text, heavy = heavy_modules_after(["--help"])
    assert heavy == []
    for name, command in COMMANDS.items():
        assert name in text and command.summary[:30] in " ".join(text.split())
    result = run_cli("--help")  # python -m mushroom_loco.cli
    assert result.returncode == 0 and "play" in result.stdout
    assert run_cli("nonsense").returncode == 2


@pytest.mark.parametrize("name", sorted(OWN_PARSERS))
def test_own_subcommand_help_is_light_and_documents_every_option(name):
    text, heavy = heavy_modules_after([name, "--help"])
    assert heavy == [], f"{name} --help imports {heavy}"
    parser = OWN_PARSERS[name](f"mushroom-loco {name}")
    assert undocumented(parser) == []
    for action in parser._actions:
        for option in action.option_strings:
            assert option in text
    assert text.startswith(f"usage: mushroom-loco {name}")


@pytest.mark.parametrize("name, option", [("generate", "--noise-seeds"), ("plot", "--threshold")])
def test_wrapped_subcommand_help_is_the_wrapped_command_line_with_defaults(name, option, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main([name, "--help"])
    assert exit_info.value.code == 0
    text = capsys.readouterr().out
    assert text.startswith(f"usage: mushroom-loco {name}")
    line = " ".join(text.split(option)[-1].split())
    assert "(default:" in line.split("--")[0]
    if name == "generate":  # every option has a help line and its default
        assert "--record-rate RECORD_RATE Hz at which samples are recorded (default: 500.0)" in " ".join(
            text.split()
        )


def test_train_help_lists_the_experiments_and_each_experiments_options(capsys):
    with pytest.raises(SystemExit):
        main(["train", "--help"])
    assert "imitation" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["train", "imitation", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--policy_kind POLICY_KIND policy optimizer, mushroom-rl's trpo or ppo" in text
    assert "--disc_lr DISC_LR Adam learning rate (thesis 5e-5) (default: 5e-05)" in text
    assert (
        "--policy_std_0 POLICY_STD_0 initial standard deviation of the Gaussian policy (default: 0.5)" in text
    )
    assert "--algorithm ALGORITHM GAIL | GAILfO | VAIL | VAILfO | AMP | AMP_BCE (ALGORITHMS;" in text
    assert "presets, adversarial.presets) (default: GAILfO)" in text
    assert "--seed SEED seed of torch, numpy and the worlds' generators" in text
    assert "--n_steps_per_fit N_STEPS_PER_FIT steps per agent fit" in text
    with pytest.raises(SystemExit):
        main(["train", "apex", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert (
        "--ppo_actor_hidden PPO_ACTOR_HIDDEN hidden layer sizes of the policy mean MLP (comma-separated)"
        in text
    )
    assert "--method METHOD apex | motion_imitation | single_critic" in text


@pytest.mark.parametrize("module", ["imitation", "apex", "off_policy_imitation"])
def test_every_experiment_option_has_a_help_line(module):
    import importlib

    function = importlib.import_module(f"mushroom_loco.experiments.{module}").experiment
    parser = experiment_parser(function)
    assert undocumented(parser) == []
    hyper = function.hyper_parameter_help
    assert hyper and all(hyper.values())  # every config field carries metadata["help"]


def test_experiment_command_line_parses_exactly_as_experiment_launcher(monkeypatch):
    from experiment_launcher.launcher import parse_args

    from mushroom_loco.experiments.imitation import experiment

    argv = ["--env_name", "UnitreeA1.8dir.torque", "--n_envs", "4", "--policy_actor_hidden", "64,64"]
    argv += ["--disc_lr", "1e-4", "--seed", "3", "--results_dir", "/tmp/x", "--grid", "control", "--k", "2"]
    monkeypatch.setattr(sys, "argv", ["imitation.py", *argv])
    assert parse_experiment_args(experiment, argv) == parse_args(experiment)


def test_a_bare_bool_flag_means_true_and_explicit_values_parse_as_before():
    """experiment_launcher's parser gives a bare ``--flag`` the option's default: ``--sampled_commands``
    alone ran with False. Ours: True; ``--flag True|False`` (its SLURM scripts') unchanged."""
    from mushroom_loco.experiments.apex import experiment

    def parsed(*argv):
        args = parse_experiment_args(experiment, list(argv))
        return args["sampled_commands"], args["randomization"]

    assert parsed() == (False, True)
    assert parsed("--sampled_commands") == (True, True)
    assert parsed("--sampled_commands", "False", "--randomization", "False") == (False, False)
    assert parsed("--sampled_commands", "True", "--randomization") == (True, True)


def test_docstring_texts_of_both_styles():
    def compact(a=1, b=2, c=3, **options):
        """Summary; not an entry.

        a: first (with; a semicolon); b, c: shared; more about them; a > 1 is rare. ``options``: rest.
        """

    def google(a=1, b=2):
        """Summary.

        Args:
            a (int, 1): first
                continued;
            b: second.
        """

    assert option_texts(compact) == {
        "a": "first (with; a semicolon); a > 1 is rare",
        "b": "shared; more about them",
        "c": "shared; more about them",
        "options": "rest",
    }
    assert option_texts(google) == {"a": "first continued", "b": "second"}


def test_experiment_module_help_has_per_option_text():
    result = subprocess.run(
        [sys.executable, "-m", "mushroom_loco.experiments.apex", "--help"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    text = " ".join(result.stdout.split())
    assert "--ppo_lr PPO_LR Adam learning rate (the starting value under the adaptive schedule)" in text
    assert "--prior_kind PRIOR_KIND exponential | cosine | discrete" in text


def test_slurm_style_command_line_still_runs_a_tiny_experiment(tmp_path):
    """As the launchers' SLURM scripts call it: the file path, --results_dir, options, --seed, labels."""
    command = [sys.executable, str(ROOT / "mushroom_loco" / "experiments" / "imitation.py")]
    command += [
        "--results_dir",
        str(tmp_path),
        "--dataset_path",
        str(ROOT / "tests/data/a1_expert_small.npz"),
    ]
    command += ["--n_epochs", "1", "--n_steps_per_epoch", "200", "--n_steps_per_fit", "100", "--n_envs", "2"]
    command += ["--n_eval_episodes", "1", "--checkpoint_every", "1", "--policy_actor_hidden", "8"]
    command += ["--policy_critic_hidden", "8", "--disc_hidden", "8", "--disc_batch_size", "64"]
    command += ["--seed", "1", "--grid", "cli", "--control", "torque"]
    result = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    run = tmp_path / "1"
    assert (run / "done").exists() and (run / "metrics.csv").exists()
    config = json.loads((run / "config.json").read_text())
    assert config["labels"] == {"grid": "cli", "control": "torque"}
    assert config["n_steps_per_fit"] == 100 and config["policy_actor_hidden"] == "8" and config["seed"] == 1


def test_envs_lists_names_and_shows_a_layout(capsys):
    assert main(["envs"]) == 0
    names = capsys.readouterr().out.split()
    assert "UnitreeA1.straight.torque" in names and "UnitreeGo2.trot" in names
    assert main(["envs", "UnitreeGo2.trot", "--json"]) == 0
    layout = json.loads(capsys.readouterr().out)
    for group in layout["observation_groups"].values():
        bounds = list(group["terms"].values())
        assert bounds[0][0] == 0 and bounds[-1][1] == group["dim"]
        assert all(a[1] == b[0] for a, b in zip(bounds, bounds[1:]))  # contiguous slices
    assert layout["observation_groups"]["policy"]["dim"] == 43
    assert layout["actions"]["names"][:3] == ["FR_hip_joint", "FR_thigh_joint", "FR_calf_joint"]
    assert layout["dt"] == pytest.approx(0.02) and layout["horizon"] == 1000
    assert "clip" in layout["goal"]["set_by"]
    assert main(["envs", "UnitreeA1.8dir.torque"]) == 0
    text = capsys.readouterr().out
    assert "37:" not in text and "34:37 goal" in " ".join(text.split())
    assert main(["envs", "NoSuchRobot"]) == 2


def test_import_converts_an_apex_csv_into_a_validated_dataset(tmp_path, capsys):
    from mushroom_loco.datasets import load_dataset

    csv = ROOT / "tests" / "data" / "apex" / "go2_retarget_trot_rows801-1000.csv"
    out = tmp_path / "trot.npz"
    assert main(["import", str(csv), "--out", str(out)]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["importer"] == "apex" and report["robot"] == "go2"
    dataset = load_dataset(out)
    assert len(dataset) == report["samples"] and dataset.frequency == 50.0
    assert main(["import", str(csv), "--out", str(tmp_path / "f.npz"), "--option", "frequency=100"]) == 0
    assert json.loads(capsys.readouterr().out)["frequency"] == 100.0
    assert main(["import", "--list"]) == 0 and "apex" in capsys.readouterr().out
    assert main(["import", str(csv), "--out", str(tmp_path / "x.npz"), "--format", "nope"]) == 2
    assert "unknown importer 'nope'" in capsys.readouterr().err


def test_import_says_clearly_when_there_is_no_importers_registry(monkeypatch, capsys):
    monkeypatch.setattr(import_motion, "REGISTRY_MODULE", "mushroom_loco.datasets.importers.not_there")
    assert main(["import", "--list"]) == 2
    assert "no importers registry" in capsys.readouterr().err


def test_bench_lists_the_scripts_and_says_when_the_folder_is_missing(tmp_path, capsys):
    assert main(["bench"]) == 0
    assert "rollout" in capsys.readouterr().out
    assert main(["bench", "--dir", str(tmp_path / "none"), "rollout"]) == 2
    assert "not with an installed package" in capsys.readouterr().err
    assert main(["bench", "no_such_benchmark"]) == 2


@pytest.fixture(scope="module")
def a1_checkpoints(tmp_path_factory):
    """Untrained agents of the A1: a BatchedPPO .pt, and a GAILfO .msh in a run folder with config.json."""
    from mushroom_loco.algorithms import BatchedPPO, Demonstrations, DiscriminatorConfig, GAILfO, PPOConfig
    from mushroom_loco.algorithms.policy_optimizers import PolicyOptimizerConfig
    from mushroom_loco.environments import LocoEnv

    folder = tmp_path_factory.mktemp("checkpoints")
    env = LocoEnv.make("UnitreeA1.straight.torque")
    ppo = BatchedPPO(env.info, PPOConfig(actor_hidden=(8,), critic_hidden=(8,)), seed=0).save(
        folder / "a1.pt"
    )
    rng = np.random.default_rng(0)
    dim = env.info.observation_space.shape[0]
    demos = Demonstrations(rng.normal(size=(8, dim)), rng.normal(size=(8, dim)))
    gail = GAILfO(
        env.info,
        demos,
        PolicyOptimizerConfig(actor_hidden=(8,), critic_hidden=(8,)),
        DiscriminatorConfig(hidden=(8,)),
        seed=0,
    )
    run = folder / "run"
    run.mkdir()
    (run / "config.json").write_text(json.dumps({"env_name": "UnitreeA1.8dir.torque"}))
    return ppo, gail.save(run / "agent_best.msh")


def test_play_writes_a_video_headless(a1_checkpoints, tmp_path, monkeypatch, capsys):
    import imageio.v2 as imageio

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    ppo, gail = a1_checkpoints
    out = tmp_path / "ppo.mp4"
    args = ["--steps", "6", "--width", "64", "--height", "48"]
    assert main(["play", str(ppo), "--env", "UnitreeA1.straight.torque", "--video", str(out), *args]) == 0
    reader = imageio.get_reader(out)
    assert reader.count_frames() == 3 and reader.get_meta_data()["fps"] == pytest.approx(50.0)  # 100 Hz / 2
    monkeypatch.chdir(tmp_path)  # no display, no --video: play.mp4 here; the env from config.json
    assert main(["play", str(gail), *args, "--goal", "0,1,0.3"]) == 0
    assert (tmp_path / "play.mp4").exists() and "wrote play.mp4" in capsys.readouterr().out
    assert main(["play", str(ppo), "--env", "UnitreeGo2.trot", "--video", str(out), *args]) == 2
    assert "observes 37" in capsys.readouterr().err


class StandInViewer:
    """``mujoco.viewer.launch_passive``'s handle, without a window: presses ``keys[step]`` through the
    key callback and closes after ``n_syncs`` frames."""

    def __init__(self, model, data, key_callback, keys: dict[int, int], n_syncs: int) -> None:
        import mujoco

        self.user_scn = mujoco.MjvScene(model, maxgeom=10)
        self.key_callback, self.keys, self.n_syncs, self.syncs, self.texts = (
            key_callback,
            keys,
            n_syncs,
            0,
            [],
        )

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def is_running(self) -> bool:
        return self.syncs < self.n_syncs

    def lock(self):
        import contextlib

        return contextlib.nullcontext()

    def set_texts(self, texts):
        self.texts.append(texts[2])

    def sync(self) -> None:
        self.syncs += 1
        if self.syncs in self.keys:
            self.key_callback(self.keys[self.syncs])


def test_interactive_viewer_steers_the_a1s_walking_direction(a1_checkpoints, monkeypatch, capsys):
    import mujoco.viewer

    from mushroom_loco import viewer

    opened = []

    def launch_passive(model, data, key_callback=None):
        opened.append(StandInViewer(model, data, key_callback, {2: viewer.KEY_LEFT, 3: viewer.KEY_UP}, 6))
        return opened[0]

    monkeypatch.setattr(mujoco.viewer, "launch_passive", launch_passive)
    monkeypatch.setattr(viewer.time, "sleep", lambda s: None)
    monkeypatch.setenv("DISPLAY", ":0")
    agent = viewer.load_agent(a1_checkpoints[0])
    assert viewer.play(agent, "UnitreeA1.straight.torque") is None
    stand_in = opened[0]
    assert stand_in.syncs == 6 and stand_in.user_scn.ngeom == 1  # the command arrow
    assert "direction 22.5 deg, speed 0.56 m/s" in stand_in.texts[-1] and "(keys)" in stand_in.texts[-1]
    assert "left / right   walking direction" in capsys.readouterr().out


def test_goal_keys_on_velocity_commands_and_gaits():
    from mushroom_loco import viewer

    env = viewer.make_env("UnitreeGo2.gaits", pushes=False, randomization=None)
    keys = viewer.GoalKeys(env)
    obs = env.reset()
    assert keys.apply(obs) is obs and "goal (clip)" in keys.status()
    for key in (viewer.KEY_UP, viewer.KEY_COMMA, viewer.KEY_RIGHT):
        keys.press(key)
    command = env.core.goal[0] + np.array([0.1, 0.1, -0.1])
    np.testing.assert_allclose(keys.manual, command, atol=1e-9)
    obs = keys.apply(env.step(np.zeros(12))[0])
    goal = env.core.observation.slices["goal"]
    np.testing.assert_allclose(obs[goal], command * np.array([2.0, 2.0, 0.25]))  # the obs scales
    keys.press(viewer.KEY_PAGE_DOWN)
    assert env.reference.held == pytest.approx(env.reference.midpoint(keys.gaits[env.reference.gait[0]]))
    keys.press(viewer.KEY_END)
    keys.press(viewer.KEY_HOME)
    assert env.reference.held is None and keys.manual is None
    env.core.close()


def test_vector_core_refuses_step_counts_that_do_not_add_up():
    from mushroom_loco.algorithms.vector_core import VectorCore
    from mushroom_loco.environments.core.batched import BatchedLocoEnv

    core = VectorCore(None, BatchedLocoEnv("UnitreeA1.straight.torque", 2, seed=0))
    with pytest.raises(ValueError, match="n_steps=250 is not a multiple of n_steps_per_fit=100.*200 or 300"):
        core.learn(n_steps=250, n_steps_per_fit=100)
    with pytest.raises(ValueError, match="n_steps_per_fit=101 is not a multiple of the 2 worlds"):
        core.learn(n_steps=303, n_steps_per_fit=101)
    assert core.global_step == 0


def test_imitation_experiment_refuses_uneven_epochs_before_anything_runs(tmp_path):
    from mushroom_loco.experiments.imitation import experiment

    with pytest.raises(ValueError, match="n_steps_per_epoch=1000 is not a multiple of n_steps_per_fit=300"):
        experiment(n_steps_per_epoch=1000, n_steps_per_fit=300, results_dir=str(tmp_path))
    with pytest.raises(ValueError, match="not a multiple of the 3 worlds"):
        experiment(n_steps_per_epoch=1000, n_steps_per_fit=500, n_envs=3, results_dir=str(tmp_path))
    assert not any(tmp_path.iterdir())


def test_help_times_are_printed_for_the_report():
    """Not a limit (a loaded machine would fail it): the wall time of each --help, for the record."""
    import time

    for argv in (["--help"], *([name, "--help"] for name in COMMANDS)):
        start = time.perf_counter()
        result = run_cli(*argv, env=dict(os.environ))
        print(f"{' '.join(argv):<16} {time.perf_counter() - start:5.2f} s")
        assert result.returncode == 0, result.stderr


def test_play_builds_the_env_each_apex_method_trained_in():
    from mushroom_loco.cli.play import env_options_of_run

    base = {"pd_law": "python", "randomization": True, "eval_pushes": False}
    assert env_options_of_run({**base, "method": "apex"}) == {"pd_law": "python", "pushes": False}
    assert env_options_of_run({**base, "method": "add"})["tracking"] is True
    assert env_options_of_run({**base, "method": "amp"})["discriminator_features"] is True
    deepmimic = env_options_of_run({**base, "method": "deepmimic"})
    assert deepmimic["tracking"] is True and deepmimic["reward_weights"] == "deepmimic"
    assert env_options_of_run({"env_name": "UnitreeA1.straight.torque"}) == {}

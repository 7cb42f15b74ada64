"""A run folder survives kills and damage (issue 30): a kill at any write of a checkpoint resumes to
the uninterrupted run's metrics; a damaged, cut, foreign or missing file is named, never used, and
the run falls back to the previous checkpoint or refuses."""

import errno
import json
import shutil

import numpy as np
import pytest
import torch
from killing import metric_cells as cells

import mushroom_loco.utils.files as files
from mushroom_loco.experiments.apex import experiment
from mushroom_loco.experiments.common.checkpoints import CheckpointDamaged

TINY = dict(
    env_name="UnitreeGo2.trot",
    n_epochs=4,
    checkpoint_every=2,
    n_iterations_per_epoch=1,
    n_envs=2,
    n_steps_per_env=4,
    n_eval_envs=1,
    n_eval_steps=4,
)


class Killed(BaseException):
    """A kill, as the process sees it: nothing after this point runs."""


@pytest.fixture(scope="module")
def whole(tmp_path_factory):
    """The uninterrupted run, and the names its renames wrote, in order."""
    root = tmp_path_factory.mktemp("whole")
    written = []
    replace = files.os.replace

    def recording(src, dst):
        written.append(str(dst))
        return replace(src, dst)

    files.os.replace = recording
    try:
        experiment(results_dir=str(root), seed=0, **TINY)
    finally:
        files.os.replace = replace
    return root / "0", written


def run_killed_at(tmp_path, k: int):
    calls = {"n": 0}
    replace = files.os.replace

    def dying(src, dst):
        calls["n"] += 1
        if calls["n"] == k:
            raise Killed(dst)
        return replace(src, dst)

    files.os.replace = dying
    try:
        experiment(results_dir=str(tmp_path), seed=0, **TINY)
    except Killed:
        pass
    finally:
        files.os.replace = replace
    experiment(results_dir=str(tmp_path), seed=0, **TINY)  # started again: resumes
    return tmp_path / "0"


def test_a_kill_at_every_write_after_the_first_checkpoint_resumes_to_the_same_metrics(whole, tmp_path):
    run_dir, written = whole
    first_commit = next(i for i, name in enumerate(written) if name.endswith("checkpoint.json"))
    later = range(first_commit + 1, len(written) + 1)  # every rename of epochs 3-4 and their checkpoint
    assert len(later) >= 6
    for k in later:
        killed = run_killed_at(tmp_path / f"kill_{k}", k)
        assert cells(killed) == cells(run_dir), f"killed at rename {k} ({written[k - 1]})"


def damaged_copy(whole_dir, tmp_path):
    run = tmp_path / "0"
    shutil.copytree(whole_dir, run)
    (run / "done").unlink()
    return run


def test_a_damaged_newest_checkpoint_falls_back_to_the_previous_one(whole, tmp_path, capsys):
    run = damaged_copy(whole[0], tmp_path)
    data = bytearray((run / "resume_epoch_4.pkl").read_bytes())
    data[len(data) // 100 : len(data) // 100 + 256] = bytes(range(256))  # garbage at 1 %
    (run / "resume_epoch_4.pkl").write_bytes(bytes(data))
    experiment(results_dir=str(tmp_path), seed=0, **TINY)
    out = capsys.readouterr().out
    assert (
        "passing over a damaged checkpoint" in out and "resume_epoch_4.pkl" in out and "after epoch 2" in out
    )
    assert cells(run) == cells(whole[0])


@pytest.mark.parametrize("damage", ["metrics_deleted", "metrics_last_row_cut", "metrics_garbage"])
def test_metrics_csv_is_rebuilt_from_the_checkpoint(whole, tmp_path, damage):
    run = damaged_copy(whole[0], tmp_path)
    path = run / "metrics.csv"
    if damage == "metrics_deleted":
        path.unlink()
    elif damage == "metrics_last_row_cut":
        path.write_text("".join(path.read_text().splitlines(keepends=True)[:-1]))
    else:
        path.write_bytes(b"\x00\xff garbage")
    (run / "resume_epoch_4.pkl").unlink()  # so that epochs 3-4 are trained again from epoch 2
    experiment(results_dir=str(tmp_path), seed=0, **TINY)
    assert cells(run) == cells(whole[0])


def test_a_resume_file_from_another_seed_is_never_used(whole, tmp_path):
    other = tmp_path / "other"
    experiment(results_dir=str(other), seed=1, **TINY)
    run = damaged_copy(whole[0], tmp_path / "mine")
    for name in ("resume_epoch_2.pkl", "resume_epoch_4.pkl"):
        shutil.copy(other / "1" / name, run / name)
    with pytest.raises(CheckpointDamaged, match="resume_epoch_4.pkl (has .* bytes|is not the file)"):
        experiment(results_dir=str(tmp_path / "mine"), seed=0, **TINY)
    shutil.copy(other / "1" / "checkpoint.json", run / "checkpoint.json")  # its manifest too
    with pytest.raises(CheckpointDamaged, match="belongs to another run"):
        experiment(results_dir=str(tmp_path / "mine"), seed=0, **TINY)


@pytest.mark.parametrize("name", ["checkpoint.json", "resume_epoch_2.pkl"])
def test_cut_files_are_named(whole, tmp_path, name):
    run = damaged_copy(whole[0], tmp_path)
    (run / "resume_epoch_4.pkl").write_bytes(b"")
    path = run / name
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    with pytest.raises(CheckpointDamaged, match=name.replace(".", r"\.")):
        experiment(results_dir=str(tmp_path), seed=0, **TINY)


def test_stale_temporary_files_are_removed_and_best_json_names_its_agent(whole, tmp_path):
    run = damaged_copy(whole[0], tmp_path)
    stale = run / ".resume_epoch_6.tmp4242.pkl"
    stale.write_bytes(b"x" * 1000)
    experiment(results_dir=str(tmp_path), seed=0, **TINY)
    assert not stale.exists()
    best = json.loads((run / "best.json").read_text())
    assert best["size"] == (run / "agent_best.pt").stat().st_size and len(best["sha256"]) == 64


def test_a_damaged_agent_file_is_named_where_it_is_loaded(whole, tmp_path, capsys):
    from mushroom_loco.cli.main import main as cli
    from mushroom_loco.viewer import load_agent

    run = damaged_copy(whole[0], tmp_path)
    assert load_agent(run / "agent_best.pt").obs_dim > 0  # intact: loads
    data = bytearray((run / "agent_best.pt").read_bytes())
    data[200:210] = b"0123456789"
    (run / "agent_best.pt").write_bytes(bytes(data))
    with pytest.raises(CheckpointDamaged, match="agent_best.pt is not the file"):
        load_agent(run / "agent_best.pt")
    assert cli(["export", str(run), "--onnx"]) == 2
    assert "agent_best.pt is not the file" in capsys.readouterr().err
    (run / "agent_epoch_4.pt").write_bytes((run / "agent_epoch_4.pt").read_bytes()[:-10])
    with pytest.raises(CheckpointDamaged, match="agent_epoch_4.pt has"):
        load_agent(run / "agent_epoch_4.pt")


def test_a_refused_run_leaves_nothing_its_corrected_command_trips_on(tmp_path):
    with pytest.raises(ValueError):
        experiment(results_dir=str(tmp_path), seed=0, **{**TINY, "env_name": "UnitreeGo2.lava"})
    assert not (tmp_path / "0").exists()
    experiment(results_dir=str(tmp_path), seed=0, **{**TINY, "n_epochs": 1})  # the corrected command runs
    assert (tmp_path / "0" / "done").exists()


@pytest.mark.parametrize("typo, meant", [("n_epocs", "n_epochs"), ("seeed", "seed"), ("ppo_lrr", "ppo_lr")])
def test_typos_of_options_are_refused_with_the_name_meant(tmp_path, typo, meant):
    with pytest.raises(TypeError, match=f"did you mean '{meant}'"):
        experiment(results_dir=str(tmp_path), **{**TINY, typo: 1})
    assert not (tmp_path / "0").exists()


def test_labels_of_the_launchers_still_pass(tmp_path):
    row = experiment(results_dir=str(tmp_path), **{**TINY, "n_epochs": 1, "gait": "trot", "grid": "table2"})
    assert "vel_rms" in row


@pytest.mark.parametrize(
    "argv, option",
    [
        (["play", "go2_trot", "--steps", "0"], "--steps"),
        (["play", "go2_trot", "--steps", "-5"], "--steps"),
        (["play", "go2_trot", "--width", "0"], "--width"),
        (["generate", "--out", "x.npz", "--speed", "-1"], "--speed"),
        (["generate", "--out", "x.npz", "--samples", "1000000000000"], "--samples"),
        (["generate", "--out", "x.npz", "--record-rate", "0"], "--record-rate"),
        (["generate", "--out", "x.npz", "--workers", "nan"], "--workers"),
    ],
)
def test_bad_cli_numbers_are_refused_where_they_are_parsed(argv, option, capsys):
    from mushroom_loco.cli.main import main as cli

    with pytest.raises(SystemExit) as exit_:
        cli(argv)
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert f"argument {option}" in err and "expected" in err and "Traceback" not in err


@pytest.mark.parametrize(
    "argv, option",
    [
        (["generate", "--out", "{file}/x.npz"], "--out"),
        (["generate", "--out", "{folder}"], "--out"),
        (["import", "motion.csv", "--out", "{file}/o.npz"], "--out"),
        (["play", "go2_trot", "--video", "{folder}"], "--video"),
        (["export", "go2_trot", "--onnx", "--out", "{file}/p.onnx"], "--out"),
    ],
)
def test_output_paths_that_cannot_be_written_are_refused_where_they_are_parsed(
    tmp_path, argv, option, capsys
):
    from mushroom_loco.cli.main import main as cli

    (tmp_path / "a_file").write_text("x")
    argv = [a.format(file=tmp_path / "a_file", folder=tmp_path) for a in argv]
    with pytest.raises(SystemExit) as exit_:
        cli(argv)
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert f"argument {option}" in err and "Traceback" not in err
    assert "is a file, not a folder" in err or "is a folder" in err


def test_a_full_disk_names_the_file_and_the_bytes_and_keeps_the_previous_file(tmp_path, monkeypatch):
    from mushroom_loco.algorithms.checkpoint import save_checkpoint

    agent = tmp_path / "agent_best.pt"
    save_checkpoint(agent, {"agent_class": "X", "weights": torch.zeros(1000)})
    before = agent.read_bytes()
    usage = shutil.disk_usage(tmp_path)
    monkeypatch.setattr(files.shutil, "disk_usage", lambda _: usage._replace(free=1234))
    with pytest.raises(
        files.DiskFullError, match=r"agent_best.pt: it needs \d+ bytes.* 1234 bytes free"
    ) as err:
        save_checkpoint(agent, {"agent_class": "X", "weights": torch.ones(1000)})
    assert err.value.needed > 4000 and err.value.free == 1234
    assert agent.read_bytes() == before and sorted(p.name for p in tmp_path.iterdir()) == ["agent_best.pt"]
    monkeypatch.undo()

    def fills_up(*_):  # the space goes while the file is written (another process took it)
        raise OSError(errno.ENOSPC, "No space left on device")

    with pytest.raises(files.DiskFullError, match="no space left to write .*metrics.csv"):
        with files.atomic_path(tmp_path / "metrics.csv") as tmp:
            tmp.write_text("epoch\n")
            fills_up()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["agent_best.pt"]


@pytest.mark.parametrize("env_name", ["UnitreeA1.straight", "UnitreeGo2.trot", "UnitreeG1.walk"])
def test_more_worlds_than_the_machine_holds_are_refused_before_allocation(env_name):
    from mushroom_loco.environments import BatchedLocoEnv
    from mushroom_loco.utils.memory import MemoryBoundError

    with pytest.raises(
        MemoryBoundError, match=r"100000000 worlds need about .* TiB .* at most about \d+ here"
    ):
        BatchedLocoEnv(env_name, 10**8)


def test_rollouts_and_counts_that_cannot_fit_are_refused_with_the_numbers(tmp_path, capsys):
    from mushroom_loco.algorithms.rollout_storage import RolloutStorage
    from mushroom_loco.cli.main import main as cli
    from mushroom_loco.utils.memory import MemoryBoundError

    with pytest.raises(MemoryBoundError, match=r"n_worlds × n_steps: 6400000000 samples"):
        RolloutStorage(10**8, 64, 45, 60, 12, 2)
    with pytest.raises(ValueError, match=r"beyond any run .*'n_steps_per_env': 1000000000000000"):
        experiment(results_dir=str(tmp_path), **{**TINY, "n_steps_per_env": 10**15})
    assert not (tmp_path / "0").exists()
    # the command line says it in one line, without a traceback
    assert cli(["train", "apex", "--n_epocs", "1", "--results_dir", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'n_epochs'" in err and "Traceback" not in err


def test_rows_of_a_version_with_fewer_columns_are_kept_when_new_columns_arrive(tmp_path):
    """A run resumed by a version that logs more metrics (the gait's numbers) keeps its earlier rows:
    their new cells are empty on disk and NaN when read."""
    from mushroom_loco.experiments.common.runner import read_metrics, write_metrics

    rows = [
        {"epoch": 1, "env_steps": 10, "R": 5.0},
        {"epoch": 2, "env_steps": 20, "R": 6.0, "periodicity": 0.9},
    ]
    write_metrics(tmp_path, rows)
    back = read_metrics(tmp_path)
    assert [r["epoch"] for r in back] == [1, 2] and back[1]["periodicity"] == 0.9
    assert np.isnan(back[0]["periodicity"])
    assert (tmp_path / "metrics.csv").read_text().splitlines()[1] == "1,10,5.0,"

"""The APEX Go2 study's launcher (grids, SLURM scripts, a quick run end to end) and its report:
Table 2-style tables and panel curves from results folders with known values."""

import importlib.util
import json
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from mushroom_loco.plotting import (
    ResultsError,
    config_labels,
    load_results,
    pivot_table,
    plot_panel_curves,
    threshold_table,
    tracking_report,
)
from mushroom_loco.plotting.__main__ import main as plotting_main

ROOT = Path(__file__).resolve().parents[1]


def load_launcher():
    path = ROOT / "launchers" / "apex_go2" / "launcher.py"
    spec = importlib.util.spec_from_file_location("apex_go2_launcher", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(
    "grid, n_configs, expected",
    [
        (
            "table2",
            16,
            [
                "--env_name UnitreeGo2.canter",
                "gait___pace/method___single_critic",
                "--gait pronk",
                "--best_metric vel_x_rms",
                "gait___canter/method___amp",
                "--n_epochs 30",
            ],
        ),
        ("table2_v1", 12, ["--mdp v1", "gait___trot/method___motion_imitation"]),
        ("schedules", 3, ["gait___trot/prior_kind___discrete/method___apex", "--prior_kind cosine"]),
        ("multi_gait", 2, ["--env_name UnitreeGo2.gaits", "gait___gaits/method___motion_imitation"]),
        ("multi_gait_commands", 2, ["--env_name UnitreeGo2.gaits", "--sampled_commands True"]),
        ("adversarial", 10, ["gait___pace/method___amp_bce", "--method add", "--method deepmimic"]),
        ("dr_code", 4, ["--dr_reading code", "gait___pace/method___apex", "--n_epochs 30"]),
        ("all", 49, ["grid___schedules/", "grid___table2/", "grid___table2_v1/", "grid___dr_code/"]),
    ],
)
def test_test_mode_writes_a_slurm_script_per_run_and_submits_nothing(
    tmp_path, capsys, grid, n_configs, expected
):
    launcher = load_launcher().build_launcher(grid, quick=False, base_dir=str(tmp_path), use_timestamp=False)
    launcher.run(local=False, test=True)
    printed = capsys.readouterr().out
    scripts = sorted((tmp_path / f"apex_go2_{grid}" / "slurm_files").glob("slurm_*.sh"))
    assert len(scripts) == n_configs * 5 and printed.count("sbatch ") == n_configs * 5
    text = "\n".join(script.read_text() for script in scripts)
    assert "mushroom_loco/experiments/apex.py" in text and "--cpus-per-task 1" in text
    # the FULL schedule: 60 × 25 × 64 × 64 = 6.1 M samples per run; table2 at its results' 30 epochs
    epochs = {"table2": 30, "dr_code": 30, "multi_gait_commands": 40}.get(grid, 60)
    assert f"--n_epochs {epochs} --n_iterations_per_epoch 25 --n_envs 64 --n_steps_per_env 64" in text
    assert all(f"--seed {s}" in text for s in range(5))
    for piece in expected:
        assert piece in text, piece
    # the scripts call the interpreter that built the grid, not the node's python3
    calls = [line for line in text.splitlines() if "mushroom_loco/experiments/apex.py" in line]
    assert calls and all(line.startswith(f"{sys.executable} ") for line in calls)
    assert "python3 " not in text


def test_a_chosen_interpreter_goes_into_the_scripts(tmp_path, capsys):
    launcher = load_launcher().build_launcher(
        "multi_gait", quick=True, base_dir=str(tmp_path), use_timestamp=False, python="/opt/env/bin/python"
    )
    launcher.run(local=False, test=True)
    text = "\n".join(p.read_text() for p in (tmp_path / "apex_go2_multi_gait" / "slurm_files").glob("*.sh"))
    assert text.count("/opt/env/bin/python /") == 2 * 5


def test_parallel_jobs_ask_for_a_core_per_run_and_only_selects_a_slice(tmp_path, capsys):
    launcher_module = load_launcher()
    launcher = launcher_module.build_launcher(
        "table2",
        quick=True,
        base_dir=str(tmp_path),
        n_exps_in_parallel=5,
        use_timestamp=False,
        only={"gait": "trot"},
    )
    launcher.run(local=False, test=True)
    scripts = sorted((tmp_path / "apex_go2_table2" / "slurm_files").glob("*.sh"))
    assert len(scripts) == 4  # 4 methods × 5 seeds, 5 per job
    text = "\n".join(s.read_text() for s in scripts)
    assert "--cpus-per-task 5" in text and "UnitreeGo2.pace" not in text
    assert "--n_epochs 2 --n_iterations_per_epoch 2 --n_envs 8 --n_steps_per_env 16 --n_eval_envs 4" in text
    # a second launch into the same (untimestamped) folder is allowed (it resumes); --local --test
    # lists the runs without running them
    again = launcher_module.build_launcher("table2", quick=True, base_dir=str(tmp_path), use_timestamp=False)
    capsys.readouterr()
    again.run(local=True, test=True)
    assert capsys.readouterr().out.count("experiment(") == 16 * 5
    assert not (tmp_path / "apex_go2_table2" / "grid___table2").exists()
    with pytest.raises(ValueError, match="no such key"):
        launcher_module.build_launcher(
            "table2", False, str(tmp_path), use_timestamp=False, only={"robot": "a1"}
        )
    with pytest.raises(ValueError, match="matches no configuration"):
        launcher_module.build_launcher(
            "table2", False, str(tmp_path), use_timestamp=False, only={"gait": "walk"}
        )
    with pytest.raises(ValueError, match="unknown grid"):
        launcher_module.grid("table3")


@pytest.mark.learning
def test_a_quick_entry_runs_locally_end_to_end_and_reports(tmp_path, capsys):
    launcher = load_launcher().build_launcher(
        "table2",
        quick=True,
        base_dir=str(tmp_path),
        n_seeds=1,
        use_timestamp=False,
        only={"gait": "trot", "method": "apex"},
    )
    launcher.run(local=True)
    folder = tmp_path / "apex_go2_table2" / "grid___table2"
    run = folder / "gait___trot" / "method___apex" / "0"
    assert (run / "done").exists(), capsys.readouterr().out
    metrics = load_results(folder)["gait___trot/method___apex"][0]
    np.testing.assert_array_equal(metrics["env_steps"], [2 * 8 * 16, 4 * 8 * 16])
    config = json.loads((run / "config.json").read_text())
    assert config["env_name"] == "UnitreeGo2.trot" and config["n_eval_steps"] == 50
    assert config["labels"] == {"grid": "table2", "gait": "trot"}
    assert plotting_main([str(folder), "--threshold", "100"]) == 0
    table = (folder / "plots" / "results.md").read_text()
    assert "| method | gait trot |" in table and "| apex | " in table
    assert (folder / "plots" / "vel_rms_by_gait.png").stat().st_size > 5000


# gait, method -> per seed (vel_rms per epoch, height_rms per epoch); 4 epochs of 1000 samples, 1 min
RUNS = {
    ("trot", "apex"): [
        ([1.0, 0.5, 0.15, 0.10], [0.01] * 4),
        ([1.0, 0.3, 0.25, 0.18], [0.02] * 4),
        ([0.9, 0.19, 0.12, 0.13], [0.03, 0.03, 0.05, 0.03]),
    ],
    ("trot", "motion_imitation"): [
        ([1.5] * 4, [0.01] * 4),
        ([1.51] * 4, [0.01] * 4),
        ([1.52] * 4, [0.01] * 4),
    ],
    ("pace", "apex"): [([0.8, 0.1, 0.1, 0.05], [0.02] * 4)] * 3,
    ("pace", "motion_imitation"): [
        ([1.0] * 4, [0.04] * 4),
        ([1.0] * 4, [0.04] * 4),
        ([1.0, 0.5, 0.1, 0.1], [0.04] * 4),
    ],
}


def write_run(folder: Path, vel, height) -> None:
    folder.mkdir(parents=True)
    lines = ["epoch,env_steps,wall_time,vel_rms,height_rms,episode_length,action_prior_weight"]
    for i, (v, h) in enumerate(zip(vel, height)):
        lines.append(f"{i + 1},{(i + 1) * 1000},{(i + 1) * 60.0},{v},{h},{100 * (i + 1)},{0.5**i}")
    (folder / "metrics.csv").write_text("\n".join(lines) + "\n")


@pytest.fixture()
def study_results(tmp_path):
    root = tmp_path / "apex_go2_table2" / "grid___table2"
    for (gait, method), seeds in RUNS.items():
        for seed, (vel, height) in enumerate(seeds):
            write_run(root / f"gait___{gait}" / f"method___{method}" / str(seed), vel, height)
    return root


def ci(values, digits=3):
    values = np.asarray(values, dtype=float)
    half = stats.t.ppf(0.975, len(values) - 1) * values.std(ddof=1) / np.sqrt(len(values))
    return f"{values.mean():.{digits}f} ± {half:.{digits}f}"


def row(table: str, label: str) -> list[str]:
    line = next(line for line in table.splitlines() if line.startswith(f"| {label} |"))
    return [cell.strip() for cell in line.strip("|").split("|")][1:]


def test_config_folders_name_their_axes_even_with_underscores_in_values():
    assert config_labels("grid___table2/gait___trot/method___motion_imitation") == {
        "grid": "table2",
        "gait": "trot",
        "method": "motion_imitation",
    }
    assert config_labels("prior_kind___cosine/control_torque/plain") == {
        "prior_kind": "cosine",
        "control": "torque",
    }


def test_table2_cells_are_final_and_best_epoch_means_over_seeds(study_results):
    final = pivot_table(study_results, order=("pace", "trot"))
    assert final.splitlines()[0] == "| method | gait pace | gait trot |"
    assert row(final, "apex") == [
        f"{ci([0.05] * 3)} / {ci([0.02] * 3)}",
        f"{ci([0.10, 0.18, 0.13])} / {ci([0.01, 0.02, 0.03])}",
    ]
    assert row(final, "motion_imitation")[1] == f"{ci([1.5, 1.51, 1.52])} / {ci([0.01] * 3)}"
    assert "seeds per cell 3, epochs run 4" in final
    best = pivot_table(study_results, at="best")  # seed 2 of trot/apex is best at epoch 3
    assert row(best, "apex")[1] == f"{ci([0.10, 0.18, 0.12])} / {ci([0.01, 0.02, 0.05])}"
    with pytest.raises(ValueError, match="at must be"):
        pivot_table(study_results, at="last")


def test_samples_and_minutes_to_the_threshold(study_results):
    table = threshold_table(study_results, threshold=0.2)
    # pace/apex first below 0.2 at epoch 2; trot/apex at epochs 3, 4, 2: 3000 samples, 3 min on average
    assert row(table, "apex") == ["2.0 k / 2.0 min", "3.0 k / 3.0 min"]
    assert row(table, "motion_imitation") == ["3.0 k / 3.0 min (1/3)", "—"]
    report = tracking_report(study_results, threshold=0.2)
    assert report.count("| method |") == 3 and "## To vel_rms < 0.2" in report


def test_panel_curves_draw_a_figure_per_column(study_results, tmp_path):
    columns = ("vel_rms", "height_rms", "episode_length", "action_prior_weight")
    figures = plot_panel_curves(study_results, tmp_path / "plots", columns)
    assert sorted(p.name for p in figures) == sorted(f"{c}_by_gait.png" for c in columns)
    assert all(p.stat().st_size > 5000 for p in figures)
    assert plotting_main([str(study_results), "--out", str(tmp_path / "cli")]) == 0
    assert "| apex |" in (tmp_path / "cli" / "results.md").read_text()


def test_other_varying_axes_join_the_row_label_and_same_labels_are_refused(tmp_path):
    for kind in ("cosine", "discrete"):
        write_run(
            tmp_path / "s" / "gait___trot" / f"prior_kind___{kind}" / "method___apex" / "0",
            [0.5] * 2,
            [0.1] * 2,
        )
    table = pivot_table(tmp_path / "s")
    assert row(table, "method=apex, prior_kind=cosine") == ["0.500 / 0.100"]
    for name in ("a", "b"):
        write_run(tmp_path / "u" / name / "gait___trot" / "0", [0.5], [0.1])
    with pytest.raises(ResultsError, match="same labels"):
        pivot_table(tmp_path / "u")


def test_missing_or_empty_folders_give_results_errors(tmp_path, capsys):
    with pytest.raises(ResultsError, match="does not exist"):
        tracking_report(tmp_path / "nope")
    with pytest.raises(ResultsError, match="no metrics.csv"):
        plot_panel_curves(tmp_path, tmp_path / "plots", ("vel_rms",))
    assert plotting_main([str(tmp_path), "--study", "apex"]) == 2
    assert capsys.readouterr().err.startswith("error:")


def test_two_configurations_sharing_a_folder_are_refused_and_bad_options_exit(tmp_path, capsys):
    from experiment_launcher.exceptions import ResultsDirException

    from mushroom_loco.registry import Registry

    module = load_launcher()  # launchers.common through the launcher, as a script would import it
    grids = Registry("grid")
    grids.register("twice", [dict(gait__="trot", n_envs=4), dict(gait__="trot", n_envs=8)])
    study = module.Study("clash", "mushroom_loco.experiments.apex", grids, full={}, quick={})
    launcher = module.build_study_launcher(study, "twice", False, str(tmp_path), use_timestamp=False)
    with pytest.raises(ResultsDirException):
        launcher.run(local=False, test=True)
    with pytest.raises(SystemExit):
        module.main(["--only", "gait", "--test", "--base-dir", str(tmp_path)])
    assert "--only expects key=value" in capsys.readouterr().err


def test_a_warp_grid_asks_slurm_for_a_gpu_and_passes_the_backend(tmp_path, capsys):
    launcher = load_launcher().build_launcher(
        "multi_gait", quick=True, base_dir=str(tmp_path), use_timestamp=False, backend="warp", device="cuda"
    )
    launcher.run(local=False, test=True)
    text = "\n".join(p.read_text() for p in (tmp_path / "apex_go2_multi_gait" / "slurm_files").glob("*.sh"))
    assert "--gres=gpu:1" in text and "--backend warp" in text and "--device cuda" in text
    plain = load_launcher().build_launcher("multi_gait", quick=True, base_dir=str(tmp_path / "c"))
    plain.run(local=False, test=True)
    text = "\n".join(p.read_text() for p in (tmp_path / "c").rglob("slurm_*.sh"))
    assert "gres" not in text and "--backend" not in text
    import types

    sys.path.insert(0, str(ROOT))
    from launchers.common import Study, physics_of
    from mushroom_loco.registry import Registry

    fake = types.ModuleType("experiment_without_backend")
    fake.experiment = lambda seed=0, results_dir="": None
    sys.modules[fake.__name__] = fake
    study = Study(name="fake", module=fake.__name__, grids=Registry("grid"), full={}, quick={})
    assert physics_of(study, "mujoco", "") == {}
    with pytest.raises(ValueError, match="C MuJoCo only"):
        physics_of(study, "warp", "cuda")


def test_a_grid_budget_for_a_grid_the_study_lacks_is_refused():
    from dataclasses import replace

    study = load_launcher().STUDY
    with pytest.raises(ValueError, match=r"\['table3'\]"):
        replace(study, full_by_grid={"table3": dict(n_epochs=1)})


def test_the_paper_schedule_runs_the_papers_sizes_on_the_warp_backend(tmp_path, capsys):
    launcher = load_launcher().build_launcher(
        "table2",
        quick=False,
        base_dir=str(tmp_path),
        use_timestamp=False,
        only={"gait": "trot", "method": "apex"},
        backend="warp",
        device="cuda",
        paper=True,
    )
    launcher.run(local=False, test=True)
    text = "\n".join(s.read_text() for s in (tmp_path / "apex_go2_table2" / "slurm_files").glob("*.sh"))
    assert "--n_envs 4096 --n_steps_per_env 24" in text and "--n_epochs 40" in text
    assert "--backend warp" in text and "--gres=gpu:1" in text
    with pytest.raises(ValueError, match="not both"):
        load_launcher().build_launcher("table2", quick=True, base_dir=str(tmp_path), paper=True)

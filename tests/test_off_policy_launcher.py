"""The off-policy thesis launcher (launchers/a1_off_policy): its grids write one script per run and
seed with DACfO's schedule and the absorbing state's exact value where the grid says so."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def load_launcher():
    spec = importlib.util.spec_from_file_location(
        "a1_off_policy_launcher", ROOT / "launchers" / "a1_off_policy" / "launcher.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(
    "grid, n_configs, expected",
    [
        ("control", 2, ["--env_name UnitreeA1.straight.position", "control___torque"]),
        ("algorithms", 4, ["--algorithm VDAC", "algorithm___VDACfO", "UnitreeA1.straight.torque"]),
        ("tasks", 3, ["--env_name UnitreeA1.8dir_any_yaw.torque", "task___8dir_any_yaw"]),
        ("absorbing", 2, ["--sac_absorbing_value learned", "absorbing___exact"]),
        ("heading", 2, ["--heading_frame True", "observation___world", "--algorithm DAC"]),
        ("all", 13, ["grid___control/", "grid___algorithms/", "grid___tasks/", "grid___heading/"]),
    ],
)
def test_each_grid_writes_a_script_per_run_and_seed(tmp_path, capsys, grid, n_configs, expected):
    launcher = load_launcher().build_launcher(
        grid, quick=False, base_dir=str(tmp_path), n_seeds=3, use_timestamp=False
    )
    launcher.run(local=False, test=True)
    scripts = sorted((tmp_path / f"a1_off_policy_{grid}" / "slurm_files").glob("*.sh"))
    assert len(scripts) == n_configs * 3 and capsys.readouterr().out.count("sbatch ") == n_configs * 3
    text = "\n".join(s.read_text() for s in scripts)
    assert "mushroom_loco/experiments/off_policy_imitation.py" in text
    assert "--n_epochs 50 --n_steps_per_epoch 20000 --n_steps_per_fit 50" in text
    for piece in expected:
        assert piece in text, piece

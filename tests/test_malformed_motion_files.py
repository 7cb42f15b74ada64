"""Malformed motion files of issue 30: each one a DatasetError naming the field, never a numpy or codec
error from deep inside, and never loaded silently."""

from __future__ import annotations

import csv
import io
import os
import zipfile
from pathlib import Path

import numpy as np
import pytest

from mushroom_loco.cli.main import main as cli_main
from mushroom_loco.datasets import DatasetError, load_dataset, save_dataset
from mushroom_loco.datasets.importers import IMPORTERS
from mushroom_loco.datasets.importers.locomujoco import read_locomujoco_npz

DATA = Path(__file__).parent / "data"
EXPERT = DATA / "a1_expert_small.npz"
APEX_TROT = DATA / "apex" / "go2_retarget_trot_rows801-1000.csv"


def test_a_binary_file_given_to_each_text_importer(tmp_path):
    binary = tmp_path / "motion.csv"
    binary.write_bytes(bytes(range(128, 256)) * 8)
    for name, options in (("apex", {}), ("lafan1", {"robot": "g1"}), ("amp_for_hardware", {})):
        with pytest.raises(DatasetError, match="not a UTF-8 text file") as err:
            IMPORTERS.get(name)(binary, **options)
        assert err.value.field == "file"


def test_a_zero_norm_quaternion_names_the_quaternion_and_its_row(tmp_path):
    rows = list(csv.reader(APEX_TROT.open()))
    for column in ("quat_x", "quat_y", "quat_z", "quat_w"):
        rows[6][rows[0].index(column)] = "0"
    path = tmp_path / "zero_quat.csv"
    with path.open("w", newline="") as f:
        csv.writer(f).writerows(rows)
    with pytest.raises(DatasetError, match="row 5 has a quaternion of norm 0") as err:
        IMPORTERS.get("apex")(path)
    assert err.value.field == "quat_x..quat_w"


def _with_claimed_rows(src: Path, dst: Path, key: str, rows: int) -> Path:
    """Copy of an .npz whose member ``key`` keeps its data but whose header claims ``rows`` rows."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w") as zout:
        for info in zin.infolist():
            data = zin.read(info)
            if info.filename == f"{key}.npy":
                array = np.load(io.BytesIO(data))
                header = io.BytesIO()
                np.lib.format.write_array_header_1_0(
                    header,
                    {"descr": array.dtype.str, "fortran_order": False, "shape": (rows, *array.shape[1:])},
                )
                data = header.getvalue() + array.tobytes()
            zout.writestr(info.filename, data)
    return dst


def test_a_header_claiming_more_rows_than_the_file_holds_is_refused_before_allocation(tmp_path):
    claimed = _with_claimed_rows(EXPERT, tmp_path / "claims.npz", "qpos", 10**12)
    for read in (load_dataset, read_locomujoco_npz):
        with pytest.raises(DatasetError, match=r"claims shape \(1000000000000, 19\)") as err:
            read(claimed)
        assert err.value.field == "qpos"
    # An honest header still loads.
    assert (
        len(
            load_dataset(_with_claimed_rows(EXPERT, tmp_path / "same.npz", "qpos", len(load_dataset(EXPERT))))
        )
        > 0
    )


def test_without_a_robot_given_the_file_is_checked_against_the_robot_it_names(tmp_path):
    dataset = load_dataset(EXPERT)
    reversed_joints = dataset.replace(
        metadata={**dataset.metadata, "joint_names": dataset.metadata["joint_names"][::-1]}
    )
    with pytest.raises(DatasetError, match="joint names differ from robot 'a1'") as err:
        load_dataset(save_dataset(reversed_joints, tmp_path / "reversed.npz"))
    assert err.value.field == "joint_names"
    unknown = dataset.replace(metadata={**dataset.metadata, "robot": "spot"})
    with pytest.raises(DatasetError, match="not a robot of mushroom_loco.*RobotSpec") as err:
        load_dataset(save_dataset(unknown, tmp_path / "spot.npz"))
    assert err.value.field == "metadata.robot"


def test_a_headerless_lafan1_csv_given_to_the_apex_importer_points_to_its_format(tmp_path, capsys):
    path = tmp_path / "walk1_subject1.csv"
    path.write_text("\n".join(",".join(["0.1"] * 36) for _ in range(5)) + "\n")
    with pytest.raises(DatasetError, match="LAFAN1 G1 motion: use --format lafan1") as err:
        IMPORTERS.get("apex")(path)
    assert err.value.field == "header"
    # Any failure of an importer guessed from the suffix says how to pick another.
    other = tmp_path / "other.csv"
    other.write_text("a,b,c\n1,2,3\n")
    assert cli_main(["import", str(other), "--out", str(tmp_path / "o.npz")]) != 0
    assert "guessed from the suffix .csv" in capsys.readouterr().err


def test_an_option_of_the_wrong_type_names_the_option(tmp_path, capsys):
    with pytest.raises(DatasetError, match="expected a number of Hz.*'fast'") as err:
        IMPORTERS.get("apex")(APEX_TROT, frequency="fast")
    assert err.value.field == "frequency"
    with pytest.raises(DatasetError, match="> 0 Hz"):
        IMPORTERS.get("apex")(APEX_TROT, frequency=-50)
    assert cli_main(
        ["import", str(APEX_TROT), "--out", str(tmp_path / "o.npz"), "--option", "frequency=fast"]
    )
    assert "frequency" in capsys.readouterr().err
    assert not os.listdir(tmp_path)

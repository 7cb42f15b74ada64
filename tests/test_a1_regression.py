"""The A1 environment replays its recorded behaviour bit for bit (tests/regression/a1_cases.py,
recorded after the issue-10 fall-check fix): observations, rewards, absorbing flags and info of
the single env and of every batched world, for fixed seeds and actions."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent / "regression"))
from a1_cases import CASES, RECORD, run_batched, run_single  # noqa: E402
from record_tolerance import assert_matches_record  # noqa: E402


@pytest.fixture(scope="module")
def record():
    with np.load(RECORD, allow_pickle=False) as data:
        return {key: data[key] for key in data.files}


def recorded(record, prefix):
    return {key[len(prefix) :]: value for key, value in record.items() if key.startswith(prefix)}


@pytest.mark.parametrize("case", list(CASES))
def test_single_env_replays_the_record(case, record):
    expected = recorded(record, f"{case}/")
    expected = {key: value for key, value in expected.items() if not key.startswith("batched/")}
    got = run_single(case, expected.pop("actions"))
    assert set(expected) <= set(got)  # later info keys (timeout, reward groups) are new, not changed
    for key in expected:
        np.testing.assert_array_equal(got[key], expected[key], err_msg=f"{case}: {key}")


@pytest.mark.parametrize("case", list(CASES))
def test_every_batched_world_replays_the_record(case, record):
    expected = recorded(record, f"{case}/batched/")
    got = run_batched(case, expected.pop("actions"))
    assert set(expected) <= set(got)
    for key in expected:
        np.testing.assert_array_equal(got[key], expected[key], err_msg=f"{case}: batched {key}")


@pytest.mark.learning
@pytest.mark.parametrize("batched", [False, True])
def test_thesis_experiment_gives_the_recorded_curve(tmp_path, batched):
    """The one-world run (mushroom-rl's Core) and the batched path with N = 1 (BatchedLocoEnv and
    VectorCore, what runs the thesis's configuration on N worlds) both give the recorded curve."""
    import csv

    from a1_cases import CURVE, run_experiment

    with CURVE.open() as f:
        expected = [{key: float(value) for key, value in row.items()} for row in csv.DictReader(f)]
    got = run_experiment(str(tmp_path), **({"batched": True} if batched else {}))
    assert len(got) == len(expected) == 3
    for got_row, expected_row in zip(got, expected):
        assert set(expected_row) <= set(got_row)  # later columns (the gait's numbers) are new, not changed
        # the physics is bit-exact (above); the networks' float32 rounding differs by machine
        assert_matches_record([got_row[k] for k in expected_row], list(expected_row.values()))

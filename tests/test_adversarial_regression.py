"""The adversarial redesign keeps the GAIL family: with the ``LEGACY`` options the same seed gives
the same discriminator outputs, rewards and losses as the code of before it (recorded in
``tests/data/adversarial_regression.npz`` by ``tests/regression/adversarial_cases.py``), and the
checkpoints written then load and score the same, up to the float32 rounding by which torch's CPU
kernels differ between machines (``record_tolerance``)."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent / "regression"))
from adversarial_cases import ALGORITHMS, CHECKPOINTS, RECORD, point_mass_data, run_case  # noqa: E402
from record_tolerance import RELATIVE, assert_matches_record  # noqa: E402

from mushroom_loco.algorithms import AdversarialImitation  # noqa: E402
from mushroom_loco.algorithms.adversarial import LEGACY  # noqa: E402


@pytest.fixture(scope="module")
def record():
    return dict(np.load(RECORD))


@pytest.mark.parametrize("name", ALGORITHMS)
def test_legacy_options_reproduce_the_recorded_outputs(name, record):
    case = run_case(name, **LEGACY)
    for key in ("D", "reward", "disc_loss"):
        assert_matches_record(case[key], record[f"{name}/{key}"], err_msg=f"{name} {key}")


@pytest.mark.parametrize("name", ALGORITHMS)
def test_checkpoints_of_before_the_redesign_load_and_score_the_same(name, record):
    from mushroom_rl.utils.dataset import parse_dataset

    agent = AdversarialImitation.load(CHECKPOINTS / f"{name}.msh")
    assert type(agent).__name__ == name
    for key, value in LEGACY.items():  # a stated conversion: new fields take their old behaviour
        assert getattr(agent.discriminator_config, key) == value
    s, a, _, s2, _, _ = parse_dataset(point_mass_data(2, 1))
    assert_matches_record(agent.discriminator_output(s, a, s2), record[f"{name}/D"][-1])


def test_the_new_defaults_differ_from_the_legacy_behaviour(record):
    """The fixes are real: clipped actions and once-counted statistics change GAIL's outputs."""
    case = run_case("GAIL")
    assert np.max(np.abs(case["D"] - record["GAIL/D"])) > 1e3 * RELATIVE


def test_one_machine_gives_the_same_outputs_bit_for_bit():
    """Across machines the record holds up to rounding; on one machine a seed repeats exactly."""
    first, second = run_case("VAILfO", **LEGACY), run_case("VAILfO", **LEGACY)
    for key in ("D", "reward", "disc_loss"):
        np.testing.assert_array_equal(first[key], second[key], err_msg=key)

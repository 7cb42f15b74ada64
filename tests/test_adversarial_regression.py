"""The adversarial redesign keeps the GAIL family: with the ``LEGACY`` options the same seed gives
the same discriminator outputs, rewards and losses as the code of before it (recorded in
``tests/data/adversarial_regression.npz`` by ``tests/regression/adversarial_cases.py``), and the
checkpoints written then load and score the same."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent / "regression"))
from adversarial_cases import ALGORITHMS, CHECKPOINTS, RECORD, point_mass_data, run_case  # noqa: E402

from mushroom_loco.algorithms import AdversarialImitation  # noqa: E402
from mushroom_loco.algorithms.adversarial import LEGACY  # noqa: E402


@pytest.fixture(scope="module")
def record():
    return dict(np.load(RECORD))


@pytest.mark.parametrize("name", ALGORITHMS)
def test_legacy_options_reproduce_the_recorded_outputs_bit_for_bit(name, record):
    case = run_case(name, **LEGACY)
    for key in ("D", "reward", "disc_loss"):
        np.testing.assert_array_equal(case[key], record[f"{name}/{key}"], err_msg=f"{name} {key}")


@pytest.mark.parametrize("name", ALGORITHMS)
def test_checkpoints_of_before_the_redesign_load_and_score_the_same(name, record):
    from mushroom_rl.utils.dataset import parse_dataset

    agent = AdversarialImitation.load(CHECKPOINTS / f"{name}.msh")
    assert type(agent).__name__ == name
    for key, value in LEGACY.items():  # a stated conversion: new fields take their old behaviour
        assert getattr(agent.discriminator_config, key) == value
    s, a, _, s2, _, _ = parse_dataset(point_mass_data(2, 1))
    np.testing.assert_array_equal(agent.discriminator_output(s, a, s2), record[f"{name}/D"][-1])


def test_the_new_defaults_differ_from_the_legacy_behaviour(record):
    """The fixes are real: clipped actions and once-counted statistics change GAIL's outputs."""
    case = run_case("GAIL")
    assert not np.array_equal(case["D"], record["GAIL/D"])

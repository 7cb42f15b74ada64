"""The gait by numbers (evaluation/gait.py): double steps and periodicity on synthetic foot-height
traces with known bounces and periods, and on the MPC expert's data; logged by the evaluations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mushroom_loco.datasets import load_dataset
from mushroom_loco.evaluation.gait import (
    double_step_fraction,
    gait_metrics,
    gait_score,
    periodicity,
    swings,
)

DT = 0.01
EXPERT = Path(__file__).parent / "data" / "a1_expert_small.npz"


def swing_trace(n_swings: int, period: float = 0.5, peak: float = 0.08, bounce_every: int = 0, seed: int = 0):
    """(heights, contacts) of one foot: a swing of ``peak`` m in the first 40 % of every period, on
    the ground (0 m) the rest; every ``bounce_every``-th swing only lifts 6 mm (a mini step)."""
    rng = np.random.default_rng(seed)
    steps = int(round(period / DT))
    swing = int(0.4 * steps)
    heights = [0.0] * 10  # on the ground first: every swing is a complete one
    for k in range(n_swings):
        height = 0.006 if bounce_every and k % bounce_every == bounce_every - 1 else peak
        lift = height * np.sin(np.pi * np.arange(1, swing + 1) / (swing + 1))
        heights += [*lift, *np.zeros(steps - swing)]
    heights = np.array(heights) + rng.normal(0.0, 1e-4, len(heights)).clip(0.0)  # sensor noise, >= 0
    return heights, heights < 0.002


def test_swings_skip_contact_chatter_and_incomplete_air_phases():
    contacts = np.array([1, 1, 0, 1, 1, 0, 0, 0, 0, 0, 1, 1, 0, 0], dtype=bool)  # 10 ms chatter, a swing
    assert swings(contacts, DT) == [(5, 10)]  # the chatter (1 step < 30 ms) and the open end are none


@pytest.mark.parametrize("bounce_every, expected", [(0, 0.0), (4, 0.25), (2, 0.5)])
def test_double_steps_are_the_bouncing_fraction_of_the_swings(bounce_every, expected):
    heights, contacts = swing_trace(16, bounce_every=bounce_every)
    got = double_step_fraction(contacts[:, None], heights[:, None], DT)
    assert got[0] == pytest.approx(expected, abs=1e-9)


def test_periodicity_finds_the_period_and_drops_for_an_irregular_gait():
    heights, contacts = swing_trace(12, period=0.6)
    strength, period = periodicity(heights[:, None], DT)
    assert period[0] == pytest.approx(0.6, abs=DT) and strength[0] > 0.95
    rng = np.random.default_rng(1)
    irregular = np.concatenate(
        [swing_trace(1, period=p, seed=i)[0] for i, p in enumerate(rng.uniform(0.25, 1.2, 12))]
    )
    assert periodicity(irregular[:, None], DT)[0][0] < 0.6
    noise = rng.uniform(0.0, 0.05, 600)
    assert periodicity(noise[:, None], DT)[0][0] < 0.3
    assert np.isnan(periodicity(np.zeros((100, 1)), DT)[0][0])  # a foot that never moves


def test_the_mpc_experts_gait_has_no_double_steps_its_cadence_and_a_period():
    dataset = load_dataset(EXPERT)
    for part in dataset.trajectory_slices():
        metrics = gait_metrics(dataset.contacts[part], dataset.feet_pos[part][..., 2], dataset.dt)
        assert metrics["double_step_fraction"] == 0.0
        assert metrics["periodicity"] > 0.95
        assert 1.6 < metrics["touchdowns_per_s"] < 2.3  # the expert's ≈ 2 touchdowns per foot and second
        assert metrics["gait_period_s"] == pytest.approx(1.0 / 2.0, abs=0.05)
        assert 0.45 < metrics["duty_factor"] < 0.65
        assert metrics["steps_per_stride"] == pytest.approx(1.0, abs=0.1)  # one touchdown per stride
        assert gait_score(1000.0, metrics) == pytest.approx(1000.0 * metrics["periodicity"])


def test_a_foot_stepping_twice_a_stride_is_counted_and_scored_down():
    """A 0.6 s stride with a full swing (8 cm) and a second, lower step (4 cm, clear of the ground:
    no bounce) against the same stride with one swing: the period stays the stride's, steps per
    stride 2 against 1, and the gait score halves."""

    def lift(height: float, n: int) -> np.ndarray:
        return height * np.sin(np.pi * np.arange(1, n + 1) / (n + 1))

    one = np.concatenate([lift(0.08, 20), np.zeros(40)])
    two = np.concatenate([lift(0.08, 20), np.zeros(10), lift(0.04, 10), np.zeros(20)])
    metrics = {}
    for name, stride in (("one", one), ("two", two)):
        heights = np.concatenate([np.zeros(10), np.tile(stride, 10)])
        metrics[name] = gait_metrics((heights < 0.002)[:, None], heights[:, None], DT)
    assert metrics["one"]["gait_period_s"] == pytest.approx(0.6, abs=DT)
    assert metrics["two"]["gait_period_s"] == pytest.approx(0.6, abs=DT)
    assert metrics["one"]["steps_per_stride"] == pytest.approx(1.0, abs=0.1)
    assert metrics["two"]["steps_per_stride"] == pytest.approx(2.0, abs=0.2)
    assert metrics["two"]["double_step_fraction"] == 0.0  # a real second step, not a bounce
    score = {name: gait_score(1000.0, m) for name, m in metrics.items()}
    assert score["two"] == pytest.approx(score["one"] / 2, rel=0.1)


def test_shapes_are_checked():
    with pytest.raises(ValueError, match="one \\(T, n_feet\\) shape"):
        double_step_fraction(np.zeros((10, 4), bool), np.zeros((10, 3)), DT)
    with pytest.raises(ValueError, match="\\(T, n_feet\\) foot heights"):
        periodicity(np.zeros(10), DT)


def test_the_evaluations_log_the_gait(tmp_path):
    """WalkingEvaluator (fast_imitation, zoo) and the thesis experiment's evaluation rows carry the
    gait's numbers and R_gait, a best-agent choice."""
    from mushroom_loco.experiments.imitation import BEST_METRICS, experiment
    from mushroom_loco.zoo import load_policy

    metrics = load_policy("a1_straight").evaluate(n_worlds=2, n_steps=200)
    for key in ("duty_factor", "double_step_fraction", "periodicity", "gait_period_s", "R_gait"):
        assert key in metrics, key
    assert 0.0 <= metrics["R_gait"] <= metrics["R"]
    assert "R_gait_stochastic" in BEST_METRICS
    row = experiment(
        n_epochs=1,
        n_steps_per_epoch=200,
        n_steps_per_fit=200,
        n_eval_episodes=1,
        expert_samples=300,
        expert_noise_seeds=1,
        checkpoint_every=1,
        best_metric="R_gait_deterministic",
        results_dir=str(tmp_path),
    )
    for mode in ("stochastic", "deterministic"):
        assert {f"periodicity_{mode}", f"double_step_fraction_{mode}", f"R_gait_{mode}"} <= set(row)
        assert row[f"R_gait_{mode}"] <= row[f"R_{mode}"] + 1e-9
        # the expert (MPC data of 300 samples) steps: the cadence is judged against it
        assert row[f"R_cadence_{mode}"] <= row[f"R_gait_{mode}"] + 1e-9 and f"cadence_ratio_{mode}" in row


def test_the_cadence_score_halves_a_gait_twice_or_half_as_fast_as_the_experts():
    from mushroom_loco.evaluation.gait import cadence_score

    assert cadence_score(900.0, 4.0, 2.0) == (2.0, 450.0)
    assert cadence_score(900.0, 1.0, 2.0) == (0.5, 450.0)
    assert cadence_score(900.0, 2.0, 2.0) == (1.0, 900.0)
    assert cadence_score(900.0, 0.0, 2.0) == (0.0, 0.0)  # never steps
    assert cadence_score(900.0, float("nan"), 2.0)[1] == 0.0
    with pytest.raises(ValueError, match="expert's touchdowns"):
        cadence_score(900.0, 2.0, 0.0)

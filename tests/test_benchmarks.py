"""Smoke run of the env-step benchmark: it runs and reports consistent numbers (no timing asserted)."""

import importlib.util
from pathlib import Path

import numpy as np


def load_benchmark(name):
    path = Path(__file__).resolve().parents[1] / "benchmarks" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_env_step_benchmark_smoke():
    row = load_benchmark("env_step").bench("UnitreeA1.straight.position", n_steps=50, repeats=1)
    assert row["control_steps"] == 50
    assert row["env_steps_per_s"] > 0 and row["floor_steps_per_s"] > 0
    expected = (row["env_us_per_step"] - row["floor_us_per_step"]) / row["floor_us_per_step"]
    assert np.isclose(row["python_overhead_fraction"], expected)


def test_rollout_benchmark_smoke():
    bench = load_benchmark("rollout")
    assert bench.vector_steps_per_s(n_envs=4, n_steps=40) > 0
    assert bench.floor_steps_per_s(n_envs=4, n_control_steps=5, n_threads=2) > 0
    assert bench.core_steps_per_s(n_steps=20) > 0


def test_gymnasium_overhead_benchmark_smoke():
    import pytest

    pytest.importorskip("gymnasium")
    row = load_benchmark("gymnasium_overhead").bench(n_steps=30, rounds=1, n_envs=2)
    assert row["ratio_LocoGymEnv"] > 0 and row["ratio_LocoVectorEnv"] > 0


def test_train_throughput_benchmark_smoke():
    bench = load_benchmark("train_throughput")
    runner = bench.make_runner(n_envs=2, steps_per_env=4, threads=1)
    assert bench.env_only_rate(runner, 8) > 0
    assert bench.rollout_rate(runner, 1) > 0
    rate, share = bench.training_rate(runner, 1)
    assert rate > 0 and 0 < share < 1


def test_discriminator_fit_benchmark_smoke():
    rows = load_benchmark("discriminator_fit").bench(repeats=1, n_samples=64, hidden=(8,), batch_size=32)
    assert [r["preset"] for r in rows] == ["GAIL", "GAILfO", "VAIL", "VAILfO", "AMP", "AMP_BCE", "ADD"]
    assert all(r["s_per_1000_samples"] > 0 and r["steps_per_update"] >= 1 for r in rows)
    assert next(r for r in rows if r["preset"] == "GAIL")["ratio_to_GAIL"] == 1.0
    assert next(r for r in rows if r["preset"] == "AMP")["inputs"] == 86


def test_biped_generator_benchmark_smoke():
    row = load_benchmark("biped_generator").bench("walk_0.5", repeats=1, n_steps=4)
    assert row["rows"] == int(round(row["motion_s"] * 30)) + 1 and row["s_per_motion_s"] > 0


def test_checkpoint_write_benchmark_smoke():
    result = load_benchmark("checkpoint_write").main(
        ["--repeats", "1", "--resume-mb", "0.5", "--agent-mb", "0.2"]
    )
    assert result["seconds"]["plain"] > 0 and result["seconds"]["manifest"] > 0
    assert result["manifest_over_plain"] > 0 and 0 < result["share_of_a_60s_epoch"] < 1


def test_sac_update_benchmark_smoke():
    rows = load_benchmark("sac_update").bench(n_updates=2, repeats=1)
    assert [r["agent"] for r in rows] == ["SAC (no reward model)", "DAC (s, a)", "DACfO (s, s')"]
    assert all(r["updates_per_s"] > 0 for r in rows) and rows[0]["ratio_to_sac"] == 1.0

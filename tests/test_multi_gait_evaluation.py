"""The multi-gait policy's evaluations (evaluation/multi_gait.py: Figure 4's held gaits, gait
switches, Figure 14's velocity sweep) and the Go2's sampled commands on reference tasks, run with a
policy that holds the PD centre (no trained multi-gait policy is shipped)."""

from __future__ import annotations

import numpy as np
import pytest

from mushroom_loco.environments import BatchedLocoEnv
from mushroom_loco.evaluation.multi_gait import gait_switching, held_gait_footfalls, velocity_sweep

OFF = dict(pushes=False, randomization=None, reference_state_init=False)


class Still:
    deterministic = True

    def draw_action(self, obs):
        return np.zeros((len(obs), 12))


def test_held_gaits_give_one_footfall_summary_per_gait():
    env = BatchedLocoEnv("UnitreeGo2.gaits", 1, seed=0, **OFF)
    patterns = held_gait_footfalls(Still(), env, n_steps=40)
    assert list(patterns) == ["pace", "pronk", "trot", "canter"]  # APEX's Figure 4 order
    for summary in patterns.values():
        assert summary["steps"] >= 1 and set(summary["duty"]) == {"FR", "FL", "RR", "RL"}
    reference = next(h for h in env.core.hooks if hasattr(h, "hold_phase"))
    assert reference.held is None  # released afterwards


def test_gait_switching_counts_the_switches():
    env = BatchedLocoEnv("UnitreeGo2.gaits", 4, seed=0, gait_switch_interval=0.2, **OFF)
    result = gait_switching(Still(), env, n_steps=30)
    assert result["switches_per_world"] > 0 and 0.0 <= result["fall_rate"] <= 1.0
    with pytest.raises(ValueError, match="gait_switch_interval"):
        gait_switching(Still(), BatchedLocoEnv("UnitreeGo2.gaits", 1, seed=0, **OFF))


def test_the_velocity_sweep_holds_each_command_for_its_episode():
    env = BatchedLocoEnv("UnitreeGo2.gaits", 4, seed=0, sampled_commands=True, command_interval=None, **OFF)
    rows = velocity_sweep(Still(), env, "trot", forward=(0.0, 1.5), yaw=(-1.5, 1.5), n_steps=30, skip_steps=5)
    assert [(r["command_vx"], r["command_yaw"]) for r in rows] == [
        (0.0, -1.5),
        (0.0, 1.5),
        (1.5, -1.5),
        (1.5, 1.5),
    ]
    np.testing.assert_allclose(env.core.goal[:, [0, 2]], [[0.0, -1.5], [0.0, 1.5], [1.5, -1.5], [1.5, 1.5]])
    standing = [r for r in rows if r["command_vx"] == 1.5 and not r["fell"]]
    for row in standing:  # a policy that holds the PD centre does not walk at 1.5 m/s
        assert row["vel_x_rms"] > 0.5
    with pytest.raises(ValueError, match="4 commands"):
        velocity_sweep(
            Still(),
            BatchedLocoEnv("UnitreeGo2.gaits", 2, seed=0, sampled_commands=True, **OFF),
            "trot",
            (0.0, 1.0),
            (0.0, 1.0),
        )
    with pytest.raises(ValueError, match="sampled_commands=True"):
        velocity_sweep(Still(), BatchedLocoEnv("UnitreeGo2.gaits", 1, seed=0, **OFF), "trot", (1.0,), (0.0,))


def test_sampled_commands_on_a_reference_task():
    """The clip's style, the commands' velocity: commands drawn from the ranges at reset and every
    command_interval; the clip's own command without the option (as before)."""
    sampled = BatchedLocoEnv("UnitreeGo2.trot", 8, seed=0, sampled_commands=True, command_interval=0.1, **OFF)
    sampled.reset()
    first = sampled.core.goal.copy()
    assert first[:, 0].std() > 0.1 and np.all((first[:, 0] >= 0.2) & (first[:, 0] <= 2.0))
    for _ in range(6):  # 0.12 s: one redraw
        sampled.step(np.zeros((8, 12)))
    assert not np.allclose(sampled.core.goal, first)
    clip = BatchedLocoEnv("UnitreeGo2.trot", 2, seed=0, **OFF)
    clip.reset()
    np.testing.assert_allclose(clip.core.goal[:, 0], 1.5)
    with pytest.raises(ValueError, match="for reference tasks"):
        BatchedLocoEnv("UnitreeGo2.velocity", 1, sampled_commands=True)


def test_the_sweep_figure_is_written_and_bad_rows_refused(tmp_path):
    from mushroom_loco.plotting.velocity_sweep import plot_velocity_sweep

    rows = [
        dict(gait=g, command_vx=vx, command_yaw=wz, vel_x_rms=0.1 * vx, yaw_rms=0.2, fell=vx > 1)
        for g in ("trot", "pace")
        for vx in (0.0, 1.0, 2.0)
        for wz in (-1.5, 1.5)
    ]
    path = plot_velocity_sweep(rows, tmp_path / "sweep.png")
    assert path.stat().st_size > 10_000
    assert not list(tmp_path.glob(".*tmp*"))  # written through a temporary name
    with pytest.raises(ValueError, match="yaw_rms"):
        plot_velocity_sweep([{k: v for k, v in rows[0].items() if k != "yaw_rms"}], tmp_path / "x.png")
    with pytest.raises(ValueError, match="at least one"):
        plot_velocity_sweep([], tmp_path / "x.png")

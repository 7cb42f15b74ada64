"""Env options through ``LocoEnv.make`` and ``BatchedLocoEnv`` for every robot (issue 30's API
frictions): a goal of the caller's, hooks of the caller's (a one-off push), a fixed friction."""

from __future__ import annotations

import numpy as np
import pytest

from mushroom_loco.environments import BatchedLocoEnv, LocoEnv
from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal
from mushroom_loco.environments.mdp.perturbations import Push

ENVS = ["UnitreeA1.8dir.position", "UnitreeGo2.trot", "UnitreeG1.walk"]


def _zero_action(env) -> np.ndarray:
    return np.zeros(env.info.action_space.shape[0])


@pytest.mark.parametrize("env_name", ENVS)
def test_a_one_off_push_changes_the_base_velocity_once_at_its_time(env_name):
    """Two envs of one seed, one with the push: identical until the push step, then the pushed base
    moves 1.5 m/s faster sideways (the push adds it to the velocity it had)."""
    plain = LocoEnv.make(env_name, seed=3)
    pushed = LocoEnv.make(env_name, seed=3, hooks=(Push(0.1, velocity=(0.0, 1.5)),))
    step = pushed.core.hooks[-1].step
    assert step == round(0.1 / pushed.core.dt)
    lateral = pushed.core.layout.base_lin_vel[1]
    plain.reset(), pushed.reset()
    for k in range(1, step + 1):
        plain.step(_zero_action(plain)), pushed.step(_zero_action(pushed))
        difference = pushed.core.datas[0].qvel[lateral] - plain.core.datas[0].qvel[lateral]
        assert difference == pytest.approx(1.5 if k == step else 0.0, abs=1e-12), k
    # one push per episode: the next steps add nothing
    pushed.step(_zero_action(pushed))
    plain.step(_zero_action(plain))
    assert pushed.core.datas[0].qvel[lateral] - plain.core.datas[0].qvel[lateral] < 2.25  # not a 2nd 1.5


@pytest.mark.parametrize("env_name", ENVS)
def test_friction_option_sets_every_contact_and_is_checked(env_name):
    env = BatchedLocoEnv(env_name, 2, friction=0.3)
    assert np.all(env.core.model.geom_friction[:, 0] == 0.3)
    default = LocoEnv.make(env_name)
    assert not np.all(default.core.model.geom_friction[:, 0] == 0.3)
    for bad in (0.0, -1.0, float("nan"), "slippery", True):
        with pytest.raises(ValueError, match="friction must be"):
            LocoEnv.make(env_name, friction=bad)


def test_a_goal_of_the_callers_own_through_make_single_and_batched():
    """The 8-direction task asked for one direction: every reset of every world walks forward
    (goal = cos, sin of the direction, speed), where the task's own goal draws all eight."""
    default = BatchedLocoEnv("UnitreeA1.8dir.position", 16, seed=0)
    default.reset()
    assert np.abs(default.core.goal[:, 1]).max() > 0.5
    for env in (
        LocoEnv.make("UnitreeA1.8dir.position", goal=DirectionSpeedGoal((0.0,)), seed=0),
        BatchedLocoEnv("UnitreeA1.8dir.position", 16, goal=DirectionSpeedGoal((0.0,)), seed=0),
    ):
        for _ in range(3):
            env.reset()
            np.testing.assert_allclose(env.core.goal[:, :2], [[1.0, 0.0]] * env.core.n_worlds, atol=1e-12)


def test_push_refuses_bad_values():
    for args in ((0.0,), (-1.0,), (1.0, (0.0, float("inf"))), (1.0, (1.0, 2.0, 3.0))):
        with pytest.raises(ValueError, match="Push needs"):
            Push(*args)

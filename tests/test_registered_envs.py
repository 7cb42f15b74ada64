"""Smoke test over every registered environment name: it builds, resets and steps (single and batched)
with finite observations of the declared shape, and refuses NaN and wrong-shape actions."""

import numpy as np
import pytest

from mushroom_loco.environments import ENVIRONMENTS, ActionError, LocoEnv, environment_names
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.mdp.control import CONTROL_MODES
from mushroom_loco.environments.tasks.unitree_a1 import A1_TASKS

NAMES = environment_names()


def test_every_registered_class_and_every_a1_task_and_control_is_listed():
    assert {name.split(".")[0] for name in NAMES} == set(ENVIRONMENTS.names())
    assert len(NAMES) == len(set(NAMES))
    for task in A1_TASKS:
        for control in CONTROL_MODES:
            assert f"UnitreeA1.{task}.{control}" in NAMES


@pytest.mark.parametrize("name", NAMES)
def test_registered_env_resets_and_steps_with_finite_values(name):
    env = LocoEnv.make(name, seed=0)
    obs_shape, act_shape = env.info.observation_space.shape, env.info.action_space.shape
    rng = np.random.default_rng(0)
    obs = env.reset()
    assert obs.shape == obs_shape and np.isfinite(obs).all()
    for _ in range(50):
        obs, reward, absorbing, _ = env.step(rng.uniform(-1, 1, act_shape))
        assert obs.shape == obs_shape and np.isfinite(obs).all(), name
        assert np.isfinite(reward), name
        if absorbing:  # random actions make the robot fall; start again as Core would
            obs = env.reset()
            assert np.isfinite(obs).all()
    with pytest.raises(ActionError):
        env.step(np.full(act_shape, np.nan))
    with pytest.raises(ActionError):
        env.step(np.zeros(act_shape[0] + 1))

    batched = BatchedLocoEnv(name, 2, seed=0)
    try:
        obs, _ = batched.reset()
        assert obs.shape == (2,) + obs_shape and np.isfinite(obs).all()
        for _ in range(5):
            obs, reward, _, _ = batched.step(rng.uniform(-1, 1, (2,) + act_shape))
            assert obs.shape == (2,) + obs_shape and np.isfinite(obs).all(), name
            assert reward.shape == (2,) and np.isfinite(reward).all(), name
    finally:
        batched.close()

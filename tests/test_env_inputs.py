"""What an env does with the inputs a careless caller gives it (issue 30), for the A1, Go2 and G1,
single and batched: a start state is used exactly or refused with the reason, NaN states and
actions are refused naming the entry, huge finite actions are clipped before they reach physics."""

import numpy as np
import pytest

from mushroom_loco.environments import BatchedLocoEnv, LocoEnv
from mushroom_loco.environments.core.worlds import ActionError
from mushroom_loco.environments.mdp.initial_state import InitialState

ENVS = ["UnitreeA1.straight", "UnitreeGo2.trot", "UnitreeG1.walk"]


def asked_state(env):
    core = env.core
    qpos = core.robot.default_qpos.copy()
    qpos[0] = 5.0
    qpos[7] += 0.1  # the first joint, off its default
    return InitialState(qpos, np.zeros(core.model.nv))


@pytest.mark.parametrize("name", ENVS)
def test_a_given_start_state_is_used_exactly(name):
    single = LocoEnv.make(name, seed=0)
    state = asked_state(single)
    single.reset(state)
    np.testing.assert_array_equal(single.core.qpos[0], state.qpos)
    batched = BatchedLocoEnv(name, 2, seed=0)
    batched.reset(np.array([False, True]), [state])
    np.testing.assert_array_equal(batched.core.qpos[1], state.qpos)
    assert batched.core.qpos[0, 0] != 5.0  # the other world drew its own start


@pytest.mark.parametrize("name", ENVS)
def test_bad_start_states_are_refused_naming_the_entry(name):
    env = BatchedLocoEnv(name, 1, seed=0)
    state = asked_state(env)
    state.qpos[9] = np.nan
    with pytest.raises(ValueError, match=r"qpos\[9\] is not finite"):
        env.reset(None, [state])
    short = InitialState(state.qpos[:-1], state.qvel)
    with pytest.raises(ValueError, match="expected qpos"):
        env.reset(None, [short])
    zero = asked_state(env)
    zero.qpos[3:7] = 0.0
    with pytest.raises(ValueError, match="quaternion"):
        env.reset(None, [zero])


@pytest.mark.parametrize("name", ENVS)
def test_huge_actions_are_clipped_and_bad_ones_refused(name):
    env = BatchedLocoEnv(name, 2, seed=0)
    env.reset()
    n = env.core.robot.n_joints
    obs, reward, _, _ = env.step(np.full((2, n), -1e308))
    assert np.isfinite(obs).all() and np.isfinite(reward).all()
    with pytest.raises(ActionError, match="NaN or inf entries \\(first at index \\(1, 3\\)\\)"):
        bad = np.zeros((2, n))
        bad[1, 3] = np.nan
        env.step(bad)
    with pytest.raises(ActionError, match="numbers"):
        env.step(np.full((2, n), "fast"))


@pytest.mark.parametrize("name", ENVS)
def test_stepping_a_finished_world_warns_once_or_raises(name):
    env = BatchedLocoEnv(name, 2, seed=0)
    env.reset()
    env.core.horizon = 1  # every episode ends after one step
    n = env.core.robot.n_joints
    env.step(np.zeros((2, n)))
    with pytest.warns(RuntimeWarning, match=r"worlds \[0, 1\] were stepped after their episode ended"):
        env.step(np.zeros((2, n)))
    env.reset(np.array([True, False]))
    env.core.on_finished_step = "raise"
    with pytest.raises(RuntimeError, match=r"worlds \[1\]"):
        env.step(np.zeros((2, n)))
    env.reset()
    env.step(np.zeros((2, n)), mask=np.array([True, True]))  # reset worlds step without a word

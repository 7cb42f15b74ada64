"""Gymnasium adapters: our envs pass Gymnasium's checker and are made by id, seeds reproduce episodes,
falls are terminations and the horizon a truncation, the vector env autoresets as Gymnasium's own
SyncVectorEnv does and equals BatchedLocoEnv; the reverse adapter runs mushroom-rl's Core and our
GAILfO on Gymnasium tasks; expert rollouts become Demonstrations; bad inputs raise clear errors."""

import subprocess
import sys

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402
from gymnasium.vector import AutoresetMode, SyncVectorEnv  # noqa: E402
from mushroom_rl.core import Agent, Core  # noqa: E402
from mushroom_rl.policy import Policy  # noqa: E402
from mushroom_rl.utils.spaces import Discrete  # noqa: E402

from mushroom_loco.adapters import (  # noqa: E402
    GymnasiumEnvironment,
    LocoGymEnv,
    LocoVectorEnv,
    env_id,
    env_name,
    register_envs,
    registered_env_names,
    rollout,
)
from mushroom_loco.algorithms import Demonstrations  # noqa: E402
from mushroom_loco.environments import ActionError, LocoEnv, UnknownEnvironmentError  # noqa: E402
from mushroom_loco.environments.core.batched import BatchedLocoEnv  # noqa: E402

A1 = "UnitreeA1.straight.torque"
GO2 = "UnitreeGo2.trot"
# Gymnasium's advice on unbounded observations and on the Go2's ±100 action box (legged_gym's clip)
CHECKER_ADVICE = ["ignore:.*infinity.*:UserWarning", "ignore:.*symmetric and normalized.*:UserWarning"]
# the Go2's clip commands have a fixed lateral speed: equal bounds in that observation entry
pytestmark = pytest.mark.filterwarnings("ignore:.*maximum and minimum values are equal.*:UserWarning")


def one_name_per_robot() -> list[str]:
    """The first registered name of each env class (A1, Go2, and the G1 once it is registered)."""
    first = {}
    for name in registered_env_names():
        first.setdefault(name.split(".")[0], name)
    return [A1 if cls == "UnitreeA1" else name for cls, name in first.items()]


@pytest.fixture
def one_torch_thread():
    torch = pytest.importorskip("torch")
    before = torch.get_num_threads()
    torch.set_num_threads(1)  # the machine is shared; these nets are tiny
    yield
    torch.set_num_threads(before)


def test_core_package_does_not_import_gymnasium_and_a_missing_extra_is_named():
    code = (
        "import sys\n"
        "import mushroom_loco, mushroom_loco.environments, mushroom_loco.algorithms\n"
        "import mushroom_loco.environments.core.batched, mushroom_loco.datasets\n"
        "assert 'gymnasium' not in sys.modules, 'the core package imported gymnasium'\n"
        "sys.modules['gymnasium'] = None  # as if the extra were not installed\n"
        "try:\n"
        "    import mushroom_loco.adapters\n"
        "except ImportError as error:\n"
        "    print(error)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "pip install 'mushroom_loco[gymnasium]'" in out.stdout


@pytest.mark.filterwarnings(*CHECKER_ADVICE)
@pytest.mark.parametrize("name", one_name_per_robot())
def test_gymnasium_env_checker_passes(name):
    env = gym.make(env_id(name))
    check_env(env.unwrapped)  # spaces, seeded resets, determinism, fresh data, render modes, close
    env.close()
    if name == A1:
        env = gym.make(env_id(name), render_mode="rgb_array")
        env.reset(seed=0)
        frame = env.render()
        assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
        env.close()


def test_every_name_has_an_id_both_ways_and_make_passes_kwargs():
    names = registered_env_names()
    assert register_envs() == [env_id(name) for name in names]  # idempotent: no re-registration
    for name in names:
        assert env_name(env_id(name)) == name and env_id(name) in gym.registry
    assert env_id(A1) == "mushroom_loco/UnitreeA1-straight-torque-v0"
    env = gym.make("mushroom_loco/UnitreeA1-straight-torque-v0", horizon=7)
    assert env.unwrapped.loco_env.info.horizon == 7 and env.spec.kwargs["horizon"] == 7
    assert env.unwrapped.metadata["render_fps"] == 100
    assert env.observation_space.dtype == env.action_space.dtype == np.float64
    env.close()
    # the module:id form imports the package (and so registers) before looking the id up
    gym.make("mushroom_loco.adapters:mushroom_loco/UnitreeGo2-pace-v0").close()
    vec = gym.make_vec(env_id(A1), num_envs=2, n_threads=1)
    assert isinstance(vec, LocoVectorEnv) and vec.metadata["autoreset_mode"] is AutoresetMode.NEXT_STEP
    assert vec.observation_space.shape == (2, 37) and vec.single_action_space.shape == (12,)
    vec.close()


def test_a_seed_reproduces_the_episode_and_matches_the_native_env():
    actions = np.random.default_rng(0).uniform(-1, 1, (10, 12))

    def episode(env, seed):
        obs, _ = env.reset(seed=seed)
        return np.stack([obs] + [env.step(a)[0] for a in actions])

    env = gym.make(env_id(GO2))  # random reference frame and domain randomization at every reset
    first, again, other = episode(env, 3), episode(env, 3), episode(env, 4)
    np.testing.assert_array_equal(first, again)
    assert not np.allclose(first[0], other[0])
    native = LocoEnv.make(GO2, seed=3)
    np.testing.assert_array_equal(first, np.stack([native.reset()] + [native.step(a)[0] for a in actions]))
    env.close()


def test_a_fall_terminates_and_the_horizon_truncates():
    env = gym.make(env_id(A1), horizon=3)
    env.reset(seed=0)
    flags = [env.step(np.zeros(12))[2:4] for _ in range(3)]
    assert flags == [(False, False), (False, False), (False, True)]
    loco = env.unwrapped.loco_env
    qpos = loco.robot.default_qpos.copy()
    qpos[loco.layout.base_pos[2]] = 0.1  # trunk below the fall limit (0.19 m)
    env.reset(options={"state": np.concatenate([qpos, np.zeros(loco.layout.nv)])})
    _, _, terminated, truncated, info = env.step(np.zeros(12))
    assert terminated and not truncated and not info["timeout"]
    env.close()


def same_info(ours: dict, theirs: dict) -> None:
    """Equal masks and equal values where the masks are set (unmasked rows carry no meaning)."""
    assert set(ours) == set(theirs)
    for key, value in theirs.items():
        if key.startswith("_"):
            np.testing.assert_array_equal(ours[key], value, err_msg=key)
        elif isinstance(value, dict):
            same_info(ours[key], value)
        else:
            for i in np.flatnonzero(theirs[f"_{key}"]):
                np.testing.assert_array_equal(ours[key][i], value[i], err_msg=key)


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
@pytest.mark.parametrize("name", [A1, GO2])
def test_vector_env_autoresets_as_gymnasium_sync_vector_env(name, mode):
    n, horizon = 3, 8
    ours = LocoVectorEnv(name, n, autoreset_mode=mode, n_threads=1, horizon=horizon)
    theirs = SyncVectorEnv([lambda: LocoGymEnv(name, horizon=horizon) for _ in range(n)], autoreset_mode=mode)
    assert ours.metadata["autoreset_mode"] is mode
    assert ours.single_observation_space == theirs.single_observation_space
    assert ours.action_space == theirs.action_space
    rng = np.random.default_rng(1)
    obs, _ = ours.reset(seed=5)
    np.testing.assert_array_equal(obs, theirs.reset(seed=5)[0])  # world i ≡ LocoEnv(seed=5 + i)
    ended = []
    for _ in range(30):
        actions = rng.uniform(-1, 1, (n, 12)) * ours.single_action_space.high  # Go2: ±100
        got, want = ours.step(actions), theirs.step(actions)
        for a, b in zip(got[:4], want[:4]):
            np.testing.assert_array_equal(a, b)
        same_info(got[4], want[4])
        ended.append((got[2], got[3]))
    terminated, truncated = np.array(ended).transpose(1, 0, 2)
    assert terminated.any() and truncated.any()  # falls and time-outs both happened
    assert ((terminated | truncated).sum(axis=1) == 1).any()  # and worlds ended at different steps
    ours.close()
    theirs.close()


def test_vector_env_steps_as_the_batched_env_with_masked_resets():
    n = 4
    ours = LocoVectorEnv(A1, n, autoreset_mode="Disabled", n_threads=1, horizon=6)
    batched = BatchedLocoEnv(A1, n, seed=2, n_threads=1, horizon=6)
    rng = np.random.default_rng(0)
    np.testing.assert_array_equal(ours.reset(seed=2)[0], batched.reset()[0])
    n_resets = 0
    for _ in range(20):
        actions = rng.uniform(-1, 1, (n, 12))
        obs, reward, terminated, truncated, info = ours.step(actions)
        want_obs, want_reward, absorbing, want_info = batched.step(actions)
        np.testing.assert_array_equal(obs, want_obs)
        np.testing.assert_array_equal(reward, want_reward)
        np.testing.assert_array_equal(terminated, absorbing)
        np.testing.assert_array_equal(truncated, want_info["timeout"])
        np.testing.assert_array_equal(info["tracking_reward"], want_info["tracking_reward"])
        assert info["_tracking_reward"].all()
        done = terminated | truncated
        if done.any():
            n_resets += 1
            np.testing.assert_array_equal(ours.reset(options={"reset_mask": done})[0], batched.reset(done)[0])
    assert n_resets > 0
    with pytest.raises(ValueError, match="reset_mask"):
        ours.reset(options={"reset_mask": np.ones(n + 1, dtype=bool)})
    ours.close()
    batched.close()


def test_stable_baselines3_ppo_learns_on_the_adapter(one_torch_thread):
    sb3 = pytest.importorskip("stable_baselines3")
    env = gym.make(env_id(A1), horizon=50)
    model = sb3.PPO(
        "MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, policy_kwargs={"net_arch": [16]}, seed=0
    )
    model.learn(total_timesteps=256)
    assert model.num_timesteps >= 256
    action, _ = model.predict(env.reset(seed=0)[0], deterministic=True)
    assert action.shape == (12,)
    env.close()


class Countdown(gym.Env):
    """Terminates after ``end`` steps; truncates by itself after ``truncate_at`` steps if given."""

    def __init__(self, end=3, truncate_at=None, observation_space=None, action_space=None):
        self.end, self.truncate_at = end, truncate_at
        self.observation_space = observation_space or gym.spaces.Box(-10.0, 10.0, (2,))
        self.action_space = action_space or gym.spaces.Box(-1.0, 1.0, (1,))
        self.t = 0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return self.observation_space.sample() * 0, {}

    def step(self, action):
        assert np.all(np.abs(action) <= 1.0), "actions arrive clipped"
        self.t += 1
        obs = self.observation_space.sample() * 0
        truncated = self.truncate_at is not None and self.t >= self.truncate_at
        return obs, 1.0, self.t >= self.end, truncated, {"t": self.t}


def test_reverse_adapter_maps_terminated_to_absorbing_and_truncated_to_timeout():
    env = GymnasiumEnvironment(Countdown(end=3), horizon=10)
    env.reset()
    steps = [env.step(np.array([5.0])) for _ in range(3)]  # 5.0: clipped to the action space
    assert [(absorbing, info["timeout"]) for _, _, absorbing, info in steps] == [
        (False, False),
        (False, False),
        (True, False),
    ]
    assert steps[0][3]["t"] == 1  # the env's own info is kept

    pendulum = GymnasiumEnvironment("Pendulum-v1", horizon=5)
    assert pendulum.info.horizon == 5 and pendulum.info.dt == pytest.approx(0.05)
    assert pendulum.info.observation_space.shape == (3,) and pendulum.info.action_space.shape == (1,)
    pendulum.reset()
    flags = [pendulum.step(np.zeros(1))[2:] for _ in range(5)]
    assert [(absorbing, info["timeout"]) for absorbing, info in flags] == [(False, False)] * 4 + [
        (False, True)
    ]
    assert GymnasiumEnvironment("Pendulum-v1").info.horizon == 200  # from spec.max_episode_steps

    early = GymnasiumEnvironment(Countdown(end=100, truncate_at=2), horizon=10)
    early.reset()
    early.step(np.zeros(1))
    assert early.step(np.zeros(1))[3]["timeout"]
    with pytest.raises(RuntimeError, match="before the horizon"):
        early.step(np.zeros(1))
    early.reset()
    early.step(np.zeros(1))  # a reset clears it

    discrete = GymnasiumEnvironment(Countdown(observation_space=gym.spaces.Discrete(4)), horizon=5)
    assert isinstance(discrete.info.observation_space, Discrete) and discrete.reset().shape == (1,)


def test_reverse_adapter_seeds_and_runs_mushroom_core():
    env = GymnasiumEnvironment("Pendulum-v1", horizon=20)
    env.seed(3)
    first = env.reset()
    env.seed(3)
    np.testing.assert_array_equal(env.reset(), first)
    assert not np.array_equal(env.reset(), first)  # later resets continue from the seeded generator

    class Zero(Policy):
        def draw_action(self, state):
            return np.zeros(1)

    dataset = Core(Agent(env.info, Zero()), env).evaluate(n_episodes=2, quiet=True)
    assert len(dataset) == 40 and [step[-1] for step in dataset].count(True) == 2
    assert dataset[19][-1] and not dataset[19][4]  # the horizon: last, not absorbing


def swing_up(obs: np.ndarray) -> np.ndarray:
    """An energy-pumping pendulum controller: a stand-in expert."""
    cos, _, velocity = obs
    return np.clip([2.0 * velocity * (1.0 - cos)], -2.0, 2.0)


def test_gymnasium_rollouts_become_demonstrations_and_gailfo_trains_on_pendulum(one_torch_thread):
    from mushroom_loco.algorithms import DiscriminatorConfig, GAILfO, PolicyOptimizerConfig

    rows = rollout("Pendulum-v1", swing_up, n_episodes=2, seed=0, max_episode_steps=40)
    assert len(rows) == 80 and rows.n_episodes == 2 and rows.truncated[[39, 79]].all()
    assert rows.states.shape == rows.next_states.shape == (80, 3) and rows.actions.shape == (80, 1)
    np.testing.assert_array_equal(rows.states[1:40], rows.next_states[:39])  # pairs within an episode
    demos = rows.demonstrations()
    # the same from plain arrays: Demonstrations(states, next_states[, actions]) is the constructor
    plain = Demonstrations(rows.states, rows.next_states, rows.actions)
    np.testing.assert_array_equal(demos.states, plain.states)
    assert len(demos) == 80 and demos.actions.shape == (80, 1)

    env = GymnasiumEnvironment("Pendulum-v1", horizon=40)
    env.seed(0)
    agent = GAILfO(
        env.info,
        demos,
        PolicyOptimizerConfig(
            kind="ppo", actor_hidden=(16,), critic_hidden=(16,), critic_epochs=1, ppo_epochs=1
        ),
        DiscriminatorConfig(hidden=(16,), batch_size=32, fit_every=1),
        seed=0,
    )
    Core(agent, env).learn(n_steps=80, n_steps_per_fit=80, quiet=True)
    assert len(agent.fit_log) == 1 and np.isfinite(agent.fit_log[0]["disc_acc_expert"])


def test_bad_inputs_raise_clear_errors():
    with pytest.raises(gym.error.Error):
        gym.make("mushroom_loco/UnitreeA1-nope-torque-v0")
    with pytest.raises(UnknownEnvironmentError, match="valid ids"):
        env_name("mushroom_loco/UnitreeA1-nope-torque-v0")
    with pytest.raises(UnknownEnvironmentError):
        LocoGymEnv("UnitreeA1.nope.torque")
    with pytest.raises(ValueError, match="render_mode"):
        LocoGymEnv(A1, render_mode="human")
    with pytest.raises(TypeError, match="name"):
        LocoGymEnv(LocoEnv.make(A1), horizon=5)
    with pytest.raises(ValueError, match="LocoVectorEnv"):
        LocoGymEnv(BatchedLocoEnv(A1, 2, n_threads=1))
    with pytest.raises(TypeError, match="num_envs"):
        LocoVectorEnv(A1)
    with pytest.raises(ValueError, match="seed"):
        LocoVectorEnv(A1, 2, n_threads=1).reset(seed=[1, 2, 3])
    with pytest.raises(TypeError, match="Box action"):
        GymnasiumEnvironment("CartPole-v1")
    with pytest.raises(TypeError, match="Box or Discrete observation"):
        GymnasiumEnvironment(
            Countdown(observation_space=gym.spaces.Dict({"x": gym.spaces.Discrete(2)})), horizon=5
        )
    with pytest.raises(ValueError, match="horizon="):
        GymnasiumEnvironment(Countdown())
    with pytest.raises(ValueError, match="TimeLimit"):
        GymnasiumEnvironment(gym.make("Pendulum-v1"), horizon=500)
    assert GymnasiumEnvironment("Pendulum-v1", horizon=500).info.horizon == 500  # an id gets the limit
    with pytest.raises(ValueError, match="state="):
        GymnasiumEnvironment(Countdown(), horizon=5).reset(np.zeros(2))
    with pytest.raises(ValueError, match="exactly one"):
        rollout("Pendulum-v1", swing_up)
    env = LocoGymEnv(A1)
    env.reset(seed=0)
    with pytest.raises(ActionError):  # a wrong action shape is refused, not broadcast
        env.step(np.zeros(13))

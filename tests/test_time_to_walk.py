"""Issue 16's pieces: the thesis's foot-force observation, the shared policy/critic standardizer,
the walking metrics, the fast batched experiment, and curves that stay inside a metric's range."""

import mujoco
import numpy as np
import pytest
import torch

from mushroom_loco.algorithms import VAILfO
from mushroom_loco.algorithms.demonstrations import Demonstrations
from mushroom_loco.algorithms.policy_optimizers import (
    PolicyOptimizerConfig,
    build_policy_optimizer,
    shared_standardizer,
)
from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.mdp.foot_forces import THESIS_FOOT_ORDER, ContactForceWindow
from mushroom_loco.environments.mdp.observation import DEFAULT_PARTS
from mushroom_loco.evaluation.walking import touchdowns_per_second
from mushroom_loco.plotting.curves import _draw, metric_range

ENV = "UnitreeA1.straight.torque"


def test_foot_force_observation_is_the_thesis_49_with_the_weight_on_the_feet():
    env = LocoEnv.make(ENV, foot_forces=True, seed=0)
    obs = env.reset()
    assert obs.shape == (49,) and env.core.observations["disc"].dim == 37
    for _ in range(100):  # zero torque: the robot sinks, but its weight stays on the feet
        obs, _, absorbing, _ = env.step(np.zeros(12))
        if absorbing:
            break
    normal = obs[37:].reshape(4, 3)[:, 0] * 1000.0  # contact frame: normal first, ÷ 1000 undone
    weight = env.model.body_subtreemass[env.model.body("trunk").id] * 9.81
    assert np.all(normal >= 0) and normal.sum() == pytest.approx(weight, rel=0.15)


def test_foot_force_window_averages_the_last_ten_control_steps():
    env = LocoEnv.make(ENV, foot_forces=True, seed=1)
    env.reset()
    hook = next(h for h in env.core.hooks if isinstance(h, ContactForceWindow))
    rows = [hook.first_contact_forces(env.model, env.data) * 1e-3]
    for _ in range(14):
        env.step(np.zeros(12))
        rows.append(hook.first_contact_forces(env.model, env.data) * 1e-3)
    np.testing.assert_allclose(hook.mean()[0], np.mean(rows[-10:], axis=0), atol=1e-12)
    env.reset()  # a new episode starts a new window
    np.testing.assert_allclose(hook.mean()[0], hook.first_contact_forces(env.model, env.data) * 1e-3)


def test_foot_forces_follow_the_thesis_order_and_first_contact_only():
    env = LocoEnv.make(ENV, foot_forces=True, seed=2)
    env.reset()
    hook = next(h for h in env.core.hooks if isinstance(h, ContactForceWindow))
    names = [env.model.geom(int(g)).name for g in hook._feet]
    assert [n.split("_")[0] for n in names] == list(THESIS_FOOT_ORDER)
    forces = hook.first_contact_forces(env.model, env.data).reshape(4, 3)
    expected = np.zeros((4, 3))
    wrench = np.zeros(6)
    for c in range(env.data.ncon):
        contact = env.data.contact[c]
        for k, geom in enumerate(hook._feet):
            if geom in (contact.geom1, contact.geom2) and not expected[k].any():
                mujoco.mj_contactForce(env.model, env.data, c, wrench)
                expected[k] = wrench[:3]
    np.testing.assert_allclose(forces, expected)


def test_foot_forces_refuse_observation_parts_beside_them():
    with pytest.raises(ValueError, match="foot_forces"):
        LocoEnv.make(ENV, foot_forces=True, observation_parts=DEFAULT_PARTS)
    with pytest.raises(ValueError, match="window"):
        ContactForceWindow(window=0)


def test_standardizer_is_one_module_in_policy_and_critic_and_fits_update_it(tmp_path):
    env = LocoEnv.make(ENV, foot_forces=True, seed=0)
    config = PolicyOptimizerConfig(standardize=True, activation="relu")
    optimizer = build_policy_optimizer(env.info, config)
    shared = shared_standardizer(optimizer)
    assert shared is optimizer._V.model.network.standardizer
    assert shared_standardizer(build_policy_optimizer(env.info, PolicyOptimizerConfig())) is None
    # the thesis's discriminator sees the 37-D part; expert rows of that size are accepted
    rng = np.random.default_rng(0)
    demos = Demonstrations(rng.normal(size=(64, 37)), rng.normal(size=(64, 37)))
    mask = env.observation.mask(DEFAULT_PARTS)
    agent = VAILfO(env.info, demos, config, obs_mask=mask, seed=0)
    dataset = []
    obs = env.reset()
    for _ in range(200):
        action = agent.draw_action(obs)
        next_obs, reward, absorbing, _ = env.step(action)
        dataset.append((obs, action, reward, next_obs, absorbing, absorbing))
        obs = env.reset() if absorbing else next_obs
    agent.fit(dataset)
    statistics = shared_standardizer(agent.optimizer)
    assert float(statistics.count) == 200
    states = np.array([d[0] for d in dataset])
    np.testing.assert_allclose(statistics.mean.numpy(), states.mean(0), atol=1e-9)

    # saved and loaded, both networks still share one set of statistics, and act the same
    path = agent.save(tmp_path / "agent.msh")
    loaded = VAILfO.load(path)
    assert shared_standardizer(loaded.optimizer) is loaded.optimizer._V.model.network.standardizer
    assert float(shared_standardizer(loaded.optimizer).count) == 200
    with torch.no_grad():
        x = torch.as_tensor(states[:3], dtype=torch.float32)
        np.testing.assert_array_equal(
            agent.optimizer.policy._mu.model.network(x), loaded.optimizer.policy._mu.model.network(x)
        )


def test_wrong_sized_demonstrations_name_both_sizes():
    env = LocoEnv.make(ENV, foot_forces=True, seed=0)
    mask = env.observation.mask(DEFAULT_PARTS)
    demos = Demonstrations(np.zeros((8, 40)), np.zeros((8, 40)))
    with pytest.raises(ValueError, match="49.*37"):
        VAILfO(env.info, demos, obs_mask=mask)


def test_touchdowns_count_contacts_after_time_in_the_air_per_second():
    contacts = np.zeros((100, 2), dtype=bool)
    contacts[10:20, 0] = contacts[50:60, 0] = contacts[70:80, 0] = True  # 3 touchdowns in 1 s
    contacts[:, 1] = True
    contacts[30, 1] = contacts[60:62, 1] = False  # chatter: 1 and 2 steps (< 30 ms) off the ground
    contacts[80:85, 1] = False  # a real step: 50 ms in the air
    np.testing.assert_allclose(touchdowns_per_second(contacts, 0.01), [3.0, 1.0])
    np.testing.assert_allclose(touchdowns_per_second(contacts, 0.01, min_air_time=0.01), [3.0, 3.0])
    with pytest.raises(ValueError, match="T >= 2"):
        touchdowns_per_second(np.zeros((1, 4)), 0.01)


def test_curves_show_two_seeds_themselves_and_clip_bands_to_the_metric_range():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    assert metric_range("R_deterministic") == (0.0, 1000.0) and metric_range("policy_loss") is None
    x = np.arange(1, 6.0)
    two = {
        "a": [
            {"epoch": x, "R": np.array([0, 1, 5, 900, 990.0])},
            {"epoch": x, "R": np.array([0, 700, 2, 1, 995.0])},
        ]
    }
    fig, ax = plt.subplots()
    _draw(ax, two, "R", "epoch")
    assert not ax.collections  # no band for two seeds
    assert len(ax.lines) == 3 and "the seeds" in ax.get_legend().get_texts()[0].get_text()
    three = {"b": [*two["a"], {"epoch": x, "R": np.array([0, 0, 0, 0, 1000.0])}]}
    fig, ax = plt.subplots()
    _draw(ax, three, "R", "epoch")
    (band,) = ax.collections
    ys = np.concatenate([p.vertices[:, 1] for p in band.get_paths()])
    assert ys.min() >= 0.0 and ys.max() <= 1000.0
    assert "clipped to [0, 1000]" in ax.get_legend().get_texts()[0].get_text()
    plt.close("all")


def test_walking_evaluator_samples_when_asked_and_restores_the_agent_flag():
    from mushroom_loco.environments.core.batched import BatchedLocoEnv
    from mushroom_loco.evaluation.walking import WalkingEvaluator

    class FlagRecorder:
        """Zero actions; remembers the deterministic flag at each call."""

        deterministic = "untouched"

        def __init__(self):
            self.seen = []

        def draw_action(self, obs):
            self.seen.append(self.deterministic)
            return np.zeros((len(obs), 12))

    env = BatchedLocoEnv("UnitreeA1.straight.torque", 2, seed=0)
    for deterministic in (True, False):
        agent = FlagRecorder()
        metrics = WalkingEvaluator(env, n_steps=3, deterministic=deterministic)(agent)
        assert set(agent.seen) == {deterministic} and len(agent.seen) == 3
        assert agent.deterministic == "untouched"
        assert metrics["episode_length"] == 3.0

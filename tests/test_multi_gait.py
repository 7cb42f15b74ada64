"""Several gaits in one policy (APEX section 2.3, Figure 4): the phase partition of
``MultiGaitReference``, the ``UnitreeGo2.gaits`` task and the gait-pattern plot and statistics."""

import numpy as np
import pytest

from mushroom_loco.algorithms.ppo import BatchedPPO, PPOConfig
from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.motion.go2_clips import reference_clip
from mushroom_loco.environments.motion.multi_gait import MultiGaitReference
from mushroom_loco.environments.motion.reference import ReferenceMotion
from mushroom_loco.plotting.gait_pattern import (
    contact_statistics,
    gait_pattern,
    main,
    plot_gait_pattern,
    reference_contacts,
)

GAITS = ("pace", "pronk", "trot", "canter")
QUIET = dict(n_threads=1, pushes=False, randomization=None)
FEET = ("FR_foot", "FL_foot", "RR_foot", "RL_foot")


@pytest.fixture(scope="module")
def clips():
    return {name: reference_clip(name) for name in GAITS}


def short(clip, start, length):
    """A piece of a clip, so that loops and wraps take few steps."""
    return clip.take_rows(np.arange(start, start + length), np.array([0, length]))


def phase_column(env: BatchedLocoEnv) -> slice:
    return env.core.observation.slices["phase_linear"]


def bound_short_reference(n_worlds=6, seed=0, **kwargs):
    """A three-gait reference of clips of 7, 11 and 13 frames bound to real Go2 worlds."""
    env = BatchedLocoEnv("UnitreeGo2.gaits", n_worlds, seed=seed, **QUIET)
    trot, pace, pronk = (reference_clip(name) for name in ("trot", "pace", "pronk"))
    hook = MultiGaitReference(
        [("a", short(trot, 5, 7)), ("b", short(pace, 100, 11)), ("c", short(pronk, 3, 13))], **kwargs
    )
    hook.bind(env.core)
    hook.on_reset(env.core, np.arange(n_worlds))
    return env, hook


def test_phase_stays_in_the_worlds_interval_and_wraps_within_its_own_clip():
    env, hook = bound_short_reference()
    core, ids = env.core, np.arange(env.n_worlds)
    gait, local0 = hook.gait.copy(), hook.local.copy()
    lengths = np.array([7, 11, 13])
    for t in range(1, 60):
        hook.after_step(core, ids)
        assert np.array_equal(hook.gait, gait)  # no switch without switch_interval
        np.testing.assert_array_equal(hook.local, (local0 + t) % lengths[gait])
        np.testing.assert_array_equal(hook.frame, hook.starts[gait] + hook.local)
        assert np.all(core.phase >= gait / 3) and np.all(core.phase < (gait + 1) / 3)
        np.testing.assert_allclose(core.phase, (gait + hook.local / lengths[gait]) / 3)
    assert hook.starts.tolist() == [0, 7, 18] and hook.length == 31


def test_gait_is_drawn_per_world_and_reproducible_with_the_seed():
    def draw(seed):
        env = BatchedLocoEnv("UnitreeGo2.gaits", 16, seed=seed, **QUIET)
        obs, _ = env.reset()
        reference = env.reference
        return reference.gait.copy(), reference.local.copy(), obs[:, phase_column(env)].ravel(), env

    gait, local, phase, env = draw(3)
    assert isinstance(env.reference, MultiGaitReference)
    assert len(set(gait.tolist())) >= 3  # 16 uniform draws from 4 gaits
    np.testing.assert_allclose(phase, (gait + 0.5) / 4)  # the task observes one phase per gait
    again = draw(3)
    np.testing.assert_array_equal(again[0], gait)
    np.testing.assert_array_equal(again[1], local)
    other = draw(4)
    assert not (np.array_equal(other[0], gait) and np.array_equal(other[1], local))
    # the state is the clip's at the world's frame (RSI), xy zeroed
    reference = env.reference
    for i in range(3):
        expected = reference_clip(GAITS[gait[i]]).qpos[local[i]].copy()
        expected[:2] = 0.0
        np.testing.assert_allclose(env.qpos[i], expected)
    # later resets draw again, from the same generators
    seen = set()
    for _ in range(5):
        env.reset()
        seen |= set(reference.gait.tolist())
    assert seen == {0, 1, 2, 3}


def test_without_rsi_a_world_starts_at_the_first_frame_of_its_drawn_gait():
    env = BatchedLocoEnv("UnitreeGo2.gaits", 8, seed=0, reference_state_init=False, **QUIET)
    env.reset()
    reference = env.reference
    assert np.all(reference.local == 0)
    np.testing.assert_array_equal(reference.frame, reference.starts[reference.gait])
    np.testing.assert_allclose(env.core.phase, (reference.gait + 0.5) / 4)


def test_switch_interval_switches_gaits_at_the_same_relative_position():
    env = BatchedLocoEnv("UnitreeGo2.gaits", 8, seed=1, gait_switch_interval=0.1, **QUIET)  # every 5 steps
    obs, _ = env.reset()
    reference = env.reference
    assert reference.switch_interval == 0.1
    for _ in range(3):
        gait, local = reference.gait.copy(), reference.local.copy()
        for _ in range(5):
            obs, *_ = env.step(np.zeros((8, 12)))
        assert np.all(reference.gait != gait)  # each switch goes to another gait
        np.testing.assert_array_equal(reference.local, (local + 5) % 1000)  # clips of equal length
        np.testing.assert_allclose(obs[:, phase_column(env)].ravel(), (reference.gait + 0.5) / 4)
        np.testing.assert_allclose(env.core.goal, reference.clip.goals[reference.frame])
    # clips of other lengths: the same fraction of the new clip
    short_env, hook = bound_short_reference(switch_interval=1.0)
    before_gait, before_local = hook.gait.copy(), hook.local.copy()
    hook.on_interval(short_env.core, np.arange(short_env.n_worlds))
    lengths = np.array([7, 11, 13])
    assert np.all(hook.gait != before_gait)
    np.testing.assert_array_equal(hook.local, before_local * lengths[hook.gait] // lengths[before_gait])
    np.testing.assert_allclose(short_env.core.phase, (hook.gait + hook.local / lengths[hook.gait]) / 3)


def test_hold_phase_makes_every_phase_observation_constant_and_picks_the_gait():
    env = BatchedLocoEnv("UnitreeGo2.gaits", 6, seed=2, **QUIET)
    reference = env.reference
    column = phase_column(env)
    for value, gait in ((0.1, 0), (0.25, 1), (0.6, 2), (0.99, 3)):
        reference.hold_phase(value)
        obs, _ = env.reset()
        frames = [reference.local.copy()]
        for _ in range(8):
            np.testing.assert_array_equal(obs[:, column].ravel(), value)
            np.testing.assert_array_equal(env.core.phase, value)
            assert np.all(reference.gait == gait)
            obs, _, _, info = env.step(np.zeros((6, 12)))
            np.testing.assert_array_equal(
                info["obs_critic"][:, env.core.observations["critic"].slices["phase_linear"]], value
            )
            frames.append(reference.local.copy())
        assert np.all(np.diff(np.array(frames), axis=0) == 1)  # the reference still advances
        np.testing.assert_allclose(env.core.control.prior_targets, reference.joint_pos[reference.frame])
    # holding mid-episode moves every world into the gait now, seen from the next step on
    reference.hold_phase(None)
    env.reset()
    reference.hold_phase(0.375)
    assert np.all(reference.gait == 1)
    obs, *_ = env.step(np.zeros((6, 12)))
    np.testing.assert_array_equal(obs[:, column].ravel(), 0.375)
    # released: φ is the held gait's own again (the task observes one phase per gait)
    reference.hold_phase(None)
    obs, *_ = env.step(np.zeros((6, 12)))
    np.testing.assert_allclose(obs[:, column].ravel(), (1 + 0.5) / 4)
    assert (
        reference.gait_of(0.0) == 0 and reference.gait_of(0.5) == 2 and reference.midpoint("canter") == 0.875
    )


def test_midpoint_observation_is_constant_per_gait():
    env, hook = bound_short_reference(observed_phase="midpoint")
    for _ in range(5):
        hook.after_step(env.core, np.arange(env.n_worlds))
        np.testing.assert_allclose(env.core.phase, (hook.gait + 0.5) / 3)


def test_imitation_targets_at_a_worlds_frame_are_the_single_clips_at_its_local_frame(clips):
    env = BatchedLocoEnv("UnitreeGo2.gaits", 12, seed=5, **QUIET)
    env.reset()
    for _ in range(3):
        env.step(np.zeros((12, 12)))
    multi = env.reference
    singles = []
    for name in GAITS:
        single = ReferenceMotion(clips[name])
        single.bind(env.core)
        singles.append(single)
    for i in range(12):
        single, frame, local = singles[multi.gait[i]], multi.frame[i], multi.local[i]
        for field in ("joint_pos", "feet_heading", "base_quat", "base_height"):
            np.testing.assert_allclose(getattr(multi, field)[frame], getattr(single, field)[local])
        np.testing.assert_allclose(multi.clip.goals[frame], single.clip.goals[local])
        np.testing.assert_allclose(env.core.goal[i], single.clip.goals[local])
    # the reward terms read this reference (at its global frames)
    terms = env.core.reward.terms
    assert all(
        terms[name].reference is multi for name in ("imitation_joint_angles", "imitation_foot_positions")
    )


def test_the_gaits_task_builds_and_steps_batched_and_single():
    env = BatchedLocoEnv("UnitreeGo2.gaits", 3, seed=0, **QUIET)
    assert "phase_linear" in env.core.observation.parts
    assert "phase_linear" in env.core.observations["critic"].parts
    obs, _ = env.reset()
    assert obs.shape == (3, env.info.observation_space.shape[0])
    for _ in range(5):
        obs, reward, absorbing, info = env.step(np.random.default_rng(0).uniform(-1, 1, (3, 12)))
    assert np.isfinite(obs).all() and np.isfinite(reward).all()
    assert {"reward_group_task", "reward_group_imitation"} <= set(info)
    assert env.reference.names == GAITS
    single = LocoEnv.make("UnitreeGo2.gaits", seed=0, randomization=None, pushes=False)
    single.reset()
    assert single.step(np.zeros(12))[0].shape == (env.info.observation_space.shape[0],)


@pytest.mark.parametrize("gait,pairing", [("trot", "diagonal"), ("pace", "lateral"), ("pronk", "all")])
def test_reference_clips_show_their_gaits_footfall_pairing(clips, gait, pairing):
    contacts = reference_contacts(clips[gait])
    assert contacts.shape == (1000, 4)
    stats = contact_statistics(contacts, FEET)
    assert stats.pairing == pairing, stats
    assert all(0.3 < d < 0.8 for d in stats.duty.values()), stats.duty


def test_contact_statistics_of_ideal_patterns():
    t = np.arange(40) % 10 < 5
    trot = np.stack([t, ~t, ~t, t], axis=1)  # FR with RL, FL with RR
    stats = contact_statistics(trot, FEET)
    assert stats.pairing == "diagonal" and stats.duty == {"FR": 0.5, "FL": 0.5, "RR": 0.5, "RL": 0.5}
    assert stats.correlation[("FR", "RL")] == pytest.approx(1.0)
    assert stats.correlation[("FR", "FL")] == pytest.approx(-1.0)
    assert contact_statistics(np.stack([t, ~t, t, ~t], axis=1), FEET).pairing == "lateral"
    assert contact_statistics(np.stack([t, t, ~t, ~t], axis=1), FEET).pairing == "front-rear"
    assert contact_statistics(np.stack([t] * 4, axis=1), FEET).pairing == "all"
    standing = contact_statistics(np.ones((10, 4), bool), FEET)
    assert standing.pairing == "none" and np.isnan(standing.correlation[("FR", "FL")])
    with pytest.raises(ValueError, match="contacts"):
        contact_statistics(np.ones((10, 3), bool), FEET)


def test_footfall_summary_counts_no_chatter_as_steps():
    """A trot at 2 strides/s (dt 0.02: 25 steps a stride) whose FL foot chatters off the ground for one
    control step in every stance: the chatter is counted apart, not as a step."""
    from mushroom_loco.evaluation.footfalls import footfall_summary

    t = np.arange(200) % 25 < 13
    trot = np.stack([t, ~t, ~t, t], axis=1)
    summary = footfall_summary(trot, FEET, dt=0.02)
    assert summary["pairing"] == "diagonal" and summary["touchdowns_per_s"] == pytest.approx(1.88, abs=0.01)
    assert summary["chatter_per_s"] == 0.0
    chattering = trot.copy()
    chattering[np.arange(200) % 25 == 18, 1] = False  # FL lifts for one step mid-stance
    summary = footfall_summary(chattering, FEET, dt=0.02)
    assert summary["touchdowns_per_s"] == pytest.approx(1.88, abs=0.01)
    assert summary["chatter_per_s"] == pytest.approx(8 / 4 / 4.0, abs=0.01)  # 8 chatters of one foot in 4 s


def test_gait_pattern_of_an_untrained_agent_is_plotted(tmp_path):
    env = BatchedLocoEnv("UnitreeGo2.gaits", 1, seed=0, **QUIET)
    config = PPOConfig(actor_hidden=(16,), critic_hidden=(16,), reward_group_weights=(0.5, 0.5))
    agent = BatchedPPO(env.info, config, critic_obs_dim=env.core.observations["critic"].dim, seed=0)
    env.set_training_progress(action_prior_weight=0.7)
    patterns = gait_pattern(agent, env, n_steps=15)
    assert list(patterns) == list(GAITS)
    for contacts in patterns.values():
        assert (
            contacts.dtype == bool and contacts.ndim == 2 and contacts.shape[1] == 4 and len(contacts) <= 15
        )
    assert env.core.progress.action_prior_weight == 0.7 and not agent.deterministic
    assert env.reference.held is None
    again = gait_pattern(agent, env, n_steps=15)
    path = plot_gait_pattern(patterns, FEET, env.info.dt, tmp_path / "gaits.png", {g: 0.1 for g in GAITS})
    assert path.stat().st_size > 1000
    assert set(again) == set(patterns)
    one = gait_pattern(agent, env, n_steps=5, phases=[0.6])
    assert list(one) == ["trot"]
    # the CLI, on a saved agent
    agent.save(tmp_path / "agent.pt")
    out = tmp_path / "cli.png"
    assert main(["--agent", str(tmp_path / "agent.pt"), "--out", str(out), "--n_steps", "5"]) == 0
    assert out.exists()


def test_invalid_inputs_raise(clips):
    trot = clips["trot"]
    with pytest.raises(ValueError, match="at least one"):
        MultiGaitReference([])
    with pytest.raises(ValueError, match="robot"):
        MultiGaitReference([("trot", trot), ("a1", trot.replace(metadata={**trot.metadata, "robot": "a1"}))])
    with pytest.raises(ValueError, match="Hz"):
        MultiGaitReference(
            [("trot", trot), ("fast", trot.replace(metadata={**trot.metadata, "frequency": 100.0}))]
        )
    with pytest.raises(ValueError, match="distinct"):
        MultiGaitReference([("trot", trot), ("trot", trot)])
    with pytest.raises(ValueError, match="pairs"):
        MultiGaitReference([trot])
    with pytest.raises(ValueError, match="switch_interval"):
        MultiGaitReference([("trot", trot)], switch_interval=0.0)
    with pytest.raises(ValueError, match="observed_phase"):
        MultiGaitReference([("trot", trot)], observed_phase="sometimes")
    reference = MultiGaitReference([("trot", trot), ("pace", clips["pace"])])
    for value in (1.0, -0.1, float("nan")):
        with pytest.raises(ValueError, match=r"\[0, 1\)"):
            reference.hold_phase(value)
    assert reference.held is None
    with pytest.raises(ValueError, match="unknown gait"):
        reference.midpoint("gallop")
    # the env's rate is checked when the hook is bound, as for one clip
    fast = [
        (name, clips[name].replace(metadata={**clips[name].metadata, "frequency": 100.0})) for name in GAITS
    ]
    env = BatchedLocoEnv("UnitreeGo2.gaits", 1, seed=0, **QUIET)
    with pytest.raises(ValueError, match="resample"):
        MultiGaitReference(fast).bind(env.core)
    with pytest.raises(ValueError, match="several gaits"):
        LocoEnv.make("UnitreeGo2.trot", gait_switch_interval=5.0)
    trot_env = BatchedLocoEnv("UnitreeGo2.trot", 1, seed=0, **QUIET)
    with pytest.raises(ValueError, match="MultiGaitReference"):
        gait_pattern(None, trot_env)
    with pytest.raises(ValueError, match="one phase per gait"):
        gait_pattern(None, env, phases=[0.1, 0.2])


def test_a_pickled_env_continues_with_the_same_gaits():
    import pickle

    env = BatchedLocoEnv("UnitreeGo2.gaits", 4, seed=6, gait_switch_interval=0.06, **QUIET)
    env.reset()
    for _ in range(4):
        env.step(np.zeros((4, 12)))
    copy = pickle.loads(pickle.dumps(env))
    assert copy.reference in copy.core.hooks  # the env and its core still share the hook
    for _ in range(7):
        env.step(np.zeros((4, 12)))
        copy.step(np.zeros((4, 12)))
    for name in ("gait", "local", "frame"):
        np.testing.assert_array_equal(getattr(copy.reference, name), getattr(env.reference, name))
    np.testing.assert_array_equal(copy.core.phase, env.core.phase)

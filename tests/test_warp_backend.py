"""The warp physics backend (MuJoCo Warp on Warp's CPU device here) against C MuJoCo.

Skipped without mujoco-warp (``pip install -e '.[warp]'``, ``make test-warp``). The first run
compiles Warp's kernels (~25 s here for the A1's, cached in ~/.cache/warp afterwards).

Tolerances: Warp computes in float32, C MuJoCo in float64; from the same state and controls the
two agree to ~1e-6 in qpos until contacts change (docs/results/warp_spike/), so the comparisons
run a few control steps of small actions from the reset state, where observations agree within
1e-4 (velocities carry the float32 error of 10 substeps), absorbing flags exactly, and rewards within
1 % (APEX's imitation terms are exp(−‖e‖²/σ) with σ down to 0.01: a 1e-5 state difference moves
them by ~1e-3 of their value).
"""

import numpy as np
import pytest

pytest.importorskip("mujoco_warp")

from mushroom_loco.environments import BatchedLocoEnv, LocoEnv  # noqa: E402
from mushroom_loco.environments.core.warp_physics import WarpBackendError  # noqa: E402
from mushroom_loco.environments.mdp.perturbations import VelocityPush  # noqa: E402

pytestmark = pytest.mark.warp
A1 = "UnitreeA1.straight.torque"
OBS_TOLERANCE = 1e-4
REWARD_RTOL = 1e-2


def pair(name, n, **options):
    c = BatchedLocoEnv(name, n, seed=3, n_threads=1, **options)
    w = BatchedLocoEnv(name, n, seed=3, n_threads=1, backend="warp", device="cpu", **options)
    return c, w


CONTACT_TERMS = ("reward_feet_air_time", "reward_feet_slip")  # a foot's contact flips between engines


def compare_steps(c, w, n_steps, scale=0.2, seed=0, total_reward=True):
    """Step both with the same random actions; observations, flags and reward terms agree (the
    total too where no contact-dependent term is in it); returns the largest observation gap."""
    obs_c, info_c = c.reset()
    obs_w, info_w = w.reset()
    np.testing.assert_array_equal(obs_c, obs_w)  # resets are the host's: identical
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(n_steps):
        actions = rng.uniform(-scale, scale, (c.n_worlds, c.info.action_space.shape[0]))
        oc, rc, ac, ic = c.step(actions)
        ow, rw, aw, iw = w.step(actions)
        worst = max(worst, float(np.abs(oc - ow).max()))
        np.testing.assert_allclose(ow, oc, atol=OBS_TOLERANCE, rtol=0)
        if total_reward:
            np.testing.assert_allclose(rw, rc, atol=1e-4, rtol=REWARD_RTOL)
        np.testing.assert_array_equal(aw, ac)
        for key in ic:
            if key.startswith("obs_"):
                np.testing.assert_allclose(iw[key], ic[key], atol=OBS_TOLERANCE, rtol=0)
            elif (
                key.startswith("reward_") and not key.startswith("reward_group") and key not in CONTACT_TERMS
            ):
                np.testing.assert_allclose(iw[key], ic[key], atol=1e-4, rtol=REWARD_RTOL, err_msg=key)
    return worst


@pytest.mark.parametrize("name", [A1, "UnitreeA1.straight.position"])
def test_a1_on_warp_follows_c_mujoco_over_the_first_steps(name):
    c, w = pair(name, 3)
    assert compare_steps(c, w, 6) < OBS_TOLERANCE
    assert w.core.backend == "warp" and c.core.backend == "mujoco"


@pytest.mark.parametrize("pd_law", ["python", "actuator"])
def test_go2_with_the_action_prior_and_pushes_on_warp(pd_law):
    """APEX's PD law with a decayed prior weight — on the device before every substep ("python": the
    explicit law, ``pd_torques``) or as actuators whose bias the prior rewrites between steps — and
    pushes (hooks editing qvel) reach the Warp worlds as the C ones."""
    options = dict(pd_law=pd_law, randomization=None, pushes=VelocityPush(interval=0.04))
    c, w = pair("UnitreeGo2.trot", 2, **options)
    for env in (c, w):
        env.set_training_progress(action_prior_weight=0.5)
    assert compare_steps(c, w, 5, scale=0.1, total_reward=False) < OBS_TOLERANCE


def test_g1_with_wrist_forces_on_warp():
    """Wrist forces (``xfrc_applied``, written by the hook) reach the Warp worlds; from the default
    pose (from the reference clip's kinematic frames the first impact differs by ~2e-2 between the
    engines: an unphysical start both resolve differently, docs/results/warp_spike/)."""
    c, w = pair("UnitreeG1.walk", 2, reference_state_init=False, forces="down30", force_curriculum=None)
    assert compare_steps(c, w, 3, scale=0.05, total_reward=False) < OBS_TOLERANCE
    forces = np.stack([d.xfrc_applied for d in w.core.datas])
    assert np.abs(forces).max() > 0  # the forces are on, the same in both
    np.testing.assert_array_equal(forces, np.stack([d.xfrc_applied for d in c.core.datas]))


def test_world_i_on_warp_equals_a_single_warp_world_and_masks_hold_worlds():
    _, w = pair(A1, 3)
    single = LocoEnv.make(A1, seed=3 + 1, backend="warp", device="cpu")
    obs, _ = w.reset()
    np.testing.assert_array_equal(single.reset(), obs[1])
    actions = np.random.default_rng(1).uniform(-0.2, 0.2, (4, 3, 12))
    for a in actions:
        o, *_ = w.step(a)
        s, *_ = single.step(a[1])
        np.testing.assert_allclose(s, o[1], atol=1e-6, rtol=0)  # one engine: float32 rounding only
    before = w.qpos.copy()
    mask = np.array([True, False, True])
    w.step(np.zeros((3, 12)), mask=mask)
    np.testing.assert_array_equal(w.qpos[1], before[1])  # the masked-out world did not move
    assert not np.array_equal(w.qpos[0], before[0])
    again, _ = w.reset(mask=np.array([False, True, False]))
    np.testing.assert_array_equal(w.qpos[0], w.core.datas[0].qpos)


def test_per_world_randomized_models_reach_the_warp_worlds():
    """APEX's domain randomization (masses, CoM, friction, gains per world, redrawn at reset) on
    both engines from the same draws: the same first steps; and a heavier base sinks faster."""
    c, w = pair("UnitreeGo2.trot", 3, pd_law="actuator", pushes=False)
    assert c.core.models[0] is not c.core.models[1]  # per-world models
    assert compare_steps(c, w, 4, scale=0.1, total_reward=False) < OBS_TOLERANCE
    heavy, light = (
        BatchedLocoEnv("UnitreeA1.straight.torque", 1, seed=0, n_threads=1, backend="warp", device="cpu")
        for _ in range(2)
    )
    for env, factor in ((heavy, 3.0), (light, 1.0)):
        env.reset()
        env.core.own_models()
        env.core.models[0].body_mass[env.core.model.body("trunk").id] *= factor
    for _ in range(15):
        heavy.step(np.zeros((1, 12)))
        light.step(np.zeros((1, 12)))
    assert heavy.qpos[0, 2] < light.qpos[0, 2] - 1e-3  # zero torque: the heavier trunk is lower


def test_a_pickled_warp_env_continues_exactly():
    """Exact resume on the warp path: the snapshot is the host mirrors (with the warm start); the
    Warp data is rebuilt from them on load and steps on bit for bit like the original."""
    import pickle

    _, w = pair(A1, 3)
    w.reset()
    rng = np.random.default_rng(0)
    for _ in range(3):
        w.step(rng.uniform(-0.2, 0.2, (3, 12)))
    copy = pickle.loads(pickle.dumps(w))
    assert copy.core.backend == "warp"
    for actions in rng.uniform(-0.2, 0.2, (4, 3, 12)):
        np.testing.assert_array_equal(copy.step(actions)[0], w.step(actions)[0])


def test_options_the_warp_backend_does_not_run_yet_are_refused():
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parent))
    from test_env_core import TimeTorque  # a per-substep law of simulation time: not linear

    from mushroom_loco.environments import WorldPieces
    from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal
    from mushroom_loco.environments.tasks.unitree_a1 import THESIS_FALL_LIMITS
    from mushroom_loco.robots import get_robot

    robot = get_robot("a1")
    pieces = WorldPieces(
        robot=robot, control=TimeTorque(robot), goal=DirectionSpeedGoal(), fall_limits=THESIS_FALL_LIMITS
    )
    with pytest.raises(WarpBackendError, match="not the linear PD law"):
        LocoEnv(pieces, backend="warp", device="cpu")
    with pytest.raises(ValueError, match="unknown physics backend"):
        BatchedLocoEnv(A1, 2, backend="jax")
    with pytest.raises(WarpBackendError, match="no Warp device"):
        BatchedLocoEnv(A1, 2, backend="warp", device="tpu")


def test_an_apex_run_trains_and_evaluates_on_the_warp_backend(tmp_path):
    """The experiment option reaches both envs; its config records it (C MuJoCo runs record
    nothing new, so their older folders still resume)."""
    import json

    from mushroom_loco.experiments.apex import experiment

    common = dict(
        env_name="UnitreeGo2.trot",
        n_epochs=1,
        n_iterations_per_epoch=1,
        n_envs=4,
        n_steps_per_env=8,
        n_eval_envs=2,
        n_eval_steps=10,
        pd_law="actuator",
        randomization=False,
        ppo_actor_hidden="16",
        ppo_critic_hidden="16",
    )
    row = experiment(**common, backend="warp", device="cpu", results_dir=str(tmp_path / "warp"))
    assert np.isfinite(row["vel_rms"]) and row["env_steps"] == 32
    config = json.loads((tmp_path / "warp" / "0" / "config.json").read_text())
    assert config["backend"] == "warp" and config["device"] == "cpu"
    experiment(**common, results_dir=str(tmp_path / "c"))
    assert "backend" not in json.loads((tmp_path / "c" / "0" / "config.json").read_text())
    with pytest.raises(ValueError, match="pass backend='warp'"):
        experiment(**common, device="cuda", results_dir=str(tmp_path / "bad"))


def test_ppo_iterations_on_warp_collect_rewards_in_the_band_of_c_mujoco():
    """The training loop (``OnPolicyRunner`` + ``BatchedPPO``, APEX's two critics) on the warp path:
    six iterations from the same seeds give per-group mean rewards within 20 % of C MuJoCo's
    (measured: 6 % task, 1.5 % imitation). Not a learning test: the Go2 needs ~1e5 samples to show
    learning, ~5 min on Warp's CPU device here."""
    import torch

    from mushroom_loco.algorithms.on_policy_runner import OnPolicyRunner
    from mushroom_loco.algorithms.ppo import BatchedPPO, PPOConfig

    means = {}
    for backend in ("mujoco", "warp"):
        torch.manual_seed(0)
        extra = {"backend": "warp", "device": "cpu"} if backend == "warp" else {}
        env = BatchedLocoEnv("UnitreeGo2.trot", 8, seed=0, n_threads=1, **extra)
        config = PPOConfig(reward_group_weights=(0.5, 0.5), actor_hidden=(32,), critic_hidden=(32,))
        agent = BatchedPPO(env.info, config, critic_obs_dim=env.observations["critic"].dim, seed=0)
        logs = OnPolicyRunner(env, agent, 24, reward_groups=("task", "imitation")).learn(6)
        means[backend] = np.array([[log["mean_reward_task"], log["mean_reward_imitation"]] for log in logs])
    c, w = means["mujoco"].mean(0), means["warp"].mean(0)
    np.testing.assert_allclose(w, c, rtol=0.2)
    np.testing.assert_allclose(means["warp"][0], means["mujoco"][0], rtol=0.05)  # first rollout: near equal


def test_the_go2_on_terrain_on_warp_follows_c_mujoco():
    """Height-field collisions on the Warp path: the Go2 spawned on the hardest sloped and stair
    tiles moves as in C MuJoCo. Not to 1e-4 as on flat ground: the two engines' height-field
    contacts differ (measured here: observations 1.7e-3 apart after the first step, 7.6e-3 after 40;
    the base within 0.8 mm in z and 2 mm in xy after 40 steps, 0.8 s)."""
    from mushroom_loco.environments.mdp.terrain import TerrainConfig
    from mushroom_loco.environments.mdp.terrain_curriculum import TerrainCurriculum

    config = TerrainConfig(
        n_levels=2, tile_size=4.0, resolution=0.05, platform=1.0, seed=1, types=("slope_up", "stairs_down")
    )
    options = dict(terrain=config, reference_state_init=False, randomization=None, pushes=False)
    c, w = pair("UnitreeGo2.trot", 2, **options)
    for env in (c, w):
        next(h for h in env.core.hooks if isinstance(h, TerrainCurriculum)).levels[:] = 1
    assert c.core.model.nhfield == 1 and w.core.model.nhfield == 1
    np.testing.assert_array_equal(c.reset()[0], w.reset()[0])
    rng = np.random.default_rng(0)
    for _ in range(40):
        actions = rng.uniform(-0.1, 0.1, (2, 12))
        (oc, _, fell_c, _), (ow, _, fell_w, _) = c.step(actions), w.step(actions)
        assert not fell_c.any() and not fell_w.any()
        np.testing.assert_allclose(ow, oc, atol=2e-2, rtol=0)
    np.testing.assert_allclose(w.core.qpos[:, :3], c.core.qpos[:, :3], atol=5e-3, rtol=0)
    np.testing.assert_allclose(w.core.view().base_height, c.core.view().base_height, atol=3e-3)

"""Worlds on terrain: the height field in the model, heights above the ground under the base, the
spawn onto each world's tile, the curriculum's promotions and demotions, and the height scan."""

import pickle
from dataclasses import replace

import numpy as np
import pytest

from mushroom_loco.environments import BatchedLocoEnv
from mushroom_loco.environments.mdp.terrain import TerrainConfig, generate_terrain
from mushroom_loco.environments.mdp.terrain_curriculum import SCAN_POINTS, TerrainCurriculum

SMALL = TerrainConfig(n_levels=3, tile_size=4.0, resolution=0.05, platform=1.5, seed=1)
OFF = dict(pushes=False, randomization=None)


def curriculum_of(env) -> TerrainCurriculum:
    return next(h for h in env.core.hooks if isinstance(h, TerrainCurriculum))


def test_every_tile_type_spawns_a_standing_go2_on_its_platform():
    n_types = len(SMALL.types)
    env = BatchedLocoEnv(
        "UnitreeGo2.trot", 2 * n_types, seed=0, terrain=SMALL, reference_state_init=False, **OFF
    )
    curriculum = curriculum_of(env)
    curriculum.levels[n_types:] = SMALL.n_levels - 1  # the hardest row for the second half
    env.reset()
    core, terrain = env.core, env.core.terrain
    centres = terrain.tile_center(curriculum.levels, curriculum.types)
    np.testing.assert_allclose(core.qpos[:, :2], centres, atol=1e-9)
    above = core.view().base_height
    np.testing.assert_allclose(above, core.robot.default_base_height, atol=1e-6)
    feet = np.array([[d.site_xpos[core.model.site(s).id] for s in core.robot.feet] for d in core.datas])
    depth = terrain.height_at(feet[..., :2]) - feet[..., 2]
    assert depth.max() < 0.03  # the foot spheres (r 0.022) start on the platform, not in it
    fell = np.zeros(core.n_worlds, dtype=bool)
    for _ in range(50):
        fell |= env.step(np.zeros((core.n_worlds, 12)))[2]
    assert not fell.any()
    np.testing.assert_allclose(core.view().base_height, 0.27, atol=0.05)  # it stands on its tile


def test_the_fall_check_reads_the_ground_under_the_trunk():
    """On a 20 cm plateau the A1's 0.19 m limit is a height above the plateau: standing is not a
    fall, lying on it is (at a world z of 0.30 m, which on flat ground would not be one)."""
    flat = generate_terrain(replace(SMALL, types=("flat",), n_levels=1))
    plateau = replace(flat, heights=flat.heights + 0.2)
    env = BatchedLocoEnv("UnitreeA1.straight", 2, seed=0, terrain=plateau)
    env.reset()
    core = env.core
    core.datas[1].qpos[2] = 0.2 + 0.10  # the trunk 10 cm above the plateau
    core.refresh(np.array([1]))
    absorbing = env.step(np.zeros((2, 12)))[2]
    assert not absorbing[0] and absorbing[1]
    assert core.qpos[1, 2] > 0.19


def test_the_curriculum_promotes_far_walkers_and_demotes_short_ones():
    env = BatchedLocoEnv("UnitreeGo2.trot", 3, seed=0, terrain=SMALL, reference_state_init=False, **OFF)
    env.reset()
    curriculum = curriculum_of(env)
    curriculum.levels[:] = 1
    half_tile = SMALL.tile_size / 2
    curriculum.last[:] = curriculum.start + np.array([[half_tile + 0.1, 0.0], [0.5, 0.0], [1.5, 0.0]])
    curriculum.commanded[:] = [3.0, 3.0, 2.0]  # metres asked for: far, 1/6 of it walked, 3/4 walked
    env.reset()
    np.testing.assert_array_equal(curriculum.levels, [2, 0, 1])
    np.testing.assert_allclose(
        env.core.qpos[:, :2], env.core.terrain.tile_center(curriculum.levels, curriculum.types)
    )
    for _ in range(3):
        env.step(np.zeros((3, 12)))
    assert (curriculum.commanded > 0).all()  # the trot's command accumulates
    restored = curriculum_of(pickle.loads(pickle.dumps(env)))
    np.testing.assert_array_equal(restored.levels, curriculum.levels)
    np.testing.assert_array_equal(restored.commanded, curriculum.commanded)


def test_the_legged_gym_curriculum_owes_the_whole_horizon_and_recycles_solvers():
    """terrain_reading="authors": a world that fell after 2 s, 1.5 m walked of the 3 m it was asked
    for, still owes the whole horizon's distance and is demoted; a world past the top row goes to a
    random row below it; first rows are drawn from 0-5 (legged_gym's ``max_init_terrain_level``)."""
    config = replace(SMALL, n_levels=10)
    env = BatchedLocoEnv(
        "UnitreeGo2.trot",
        12,
        seed=0,
        terrain=config,
        terrain_reading="authors",
        reference_state_init=False,
        **OFF,
    )
    curriculum = curriculum_of(env)
    assert (curriculum.owed_distance, curriculum.past_top) == ("horizon", "random")
    assert curriculum.levels.max() <= 5 and len(set(curriculum.levels)) > 1
    env.reset()
    curriculum.levels[:] = [3, 9] + [4] * 10
    curriculum.last[:] = curriculum.start
    curriculum.last[:2] += np.array([[1.5, 0.0], [config.tile_size / 2 + 0.1, 0.0]])
    curriculum.commanded[:2], curriculum.elapsed[:2] = 3.0, 2.0  # 1.5 m/s for 2 s
    env.reset(np.arange(12) < 2)
    assert curriculum.levels[0] == 2  # 1.5 m < half of 1.5 m/s × the 20 s horizon
    assert curriculum.levels[1] < 9  # the top row solved: sent below it
    ours = curriculum_of(BatchedLocoEnv("UnitreeGo2.trot", 1, seed=0, terrain=config, **OFF))
    assert (ours.owed_distance, ours.past_top, ours.max_initial_level) == ("elapsed", "stay", 0)
    fixed = BatchedLocoEnv(
        "UnitreeGo2.trot", 4, terrain=config, terrain_reading="authors", terrain_curriculum=False, **OFF
    )
    assert not curriculum_of(fixed).levels.any()  # evaluation tiles stay fixed from row 0
    with pytest.raises(ValueError, match="owed_distance"):
        TerrainCurriculum(owed_distance="forever")


def test_the_height_scan_sees_a_step_ahead():
    flat = generate_terrain(replace(SMALL, types=("flat",), n_levels=1))
    heights = flat.heights.copy()
    x = flat.origin[0] + flat.resolution * np.arange(heights.shape[1])
    centre = flat.tile_center(0, 0)
    heights[:, x > centre[0] + 0.25] += 0.1  # a 10 cm step 25 cm ahead of the spawn point
    env = BatchedLocoEnv(
        "UnitreeGo2.trot",
        1,
        seed=0,
        terrain=replace(flat, heights=heights),
        reference_state_init=False,
        policy_height_scan=True,
        **OFF,
    )
    obs, info = env.reset()
    scan = env.core.observe("critic")[0, -len(SCAN_POINTS) :]
    z = env.core.qpos[0, 2]
    ahead = SCAN_POINTS[:, 0] > 0.3
    behind = SCAN_POINTS[:, 0] < 0.2
    np.testing.assert_allclose(scan[behind], flat.height_at(centre) - z, atol=1e-9)
    np.testing.assert_allclose(scan[ahead], flat.height_at(centre) + 0.1 - z, atol=1e-9)
    assert obs.shape[1] == env.observation.dim and env.observation.dim > len(SCAN_POINTS)


def test_bad_terrain_options_are_refused():
    with pytest.raises(ValueError, match="unknown terrain 'lava'"):
        BatchedLocoEnv("UnitreeGo2.trot", 1, terrain="lava")
    with pytest.raises(ValueError, match="does not run on terrain"):
        BatchedLocoEnv("UnitreeGo2.trot", 1, terrain="rough", tracking=True)
    with pytest.raises(ValueError, match="needs an env with a terrain"):
        BatchedLocoEnv("UnitreeGo2.trot", 1, hooks=(TerrainCurriculum(),))


def test_the_authors_rough_terrain_rewards_drop_the_height_penalty_and_pay_for_stumbles():
    """go2_config.py's rough_terrain branch: no body-height penalty, stumble −0.2 in the task group,
    ang_vel_xy −0.02 where the weights have it; flat-ground weights otherwise untouched."""
    from types import SimpleNamespace

    from mushroom_loco.environments.mdp.locomotion_rewards import Stumble

    dt = 0.02
    flat = BatchedLocoEnv("UnitreeGo2.trot", 1, terrain=SMALL, **OFF).core.reward.groups
    rough = BatchedLocoEnv("UnitreeGo2.trot", 1, terrain=SMALL, terrain_reading="authors", **OFF)
    groups = rough.core.reward.groups
    assert "body_height" in flat["task"] and "body_height" not in groups["task"]
    assert groups["task"]["stumble"] == pytest.approx(-0.2 * dt)
    assert {k: v for k, v in groups["task"].items() if k != "stumble"} == {
        k: v for k, v in flat["task"].items() if k != "body_height"
    }
    assert groups["imitation"] == flat["imitation"]
    code = BatchedLocoEnv(
        "UnitreeGo2.trot", 1, terrain=SMALL, terrain_reading="authors", reward_weights="code", **OFF
    )
    assert code.core.reward.groups["task"]["ang_vel_xy"] == pytest.approx(-0.02 * dt)
    with pytest.raises(ValueError, match="pass terrain= too"):
        BatchedLocoEnv("UnitreeGo2.trot", 1, terrain_reading="authors", **OFF)
    with pytest.raises(ValueError, match="unknown terrain_reading 'lava'"):
        BatchedLocoEnv("UnitreeGo2.trot", 1, terrain=SMALL, terrain_reading="lava", **OFF)
    # a foot pushed sideways harder than 5x its load stumbles; one standing on a slope does not
    forces = np.zeros((3, 4, 3))
    forces[0, 2] = (60.0, 0.0, 10.0)  # world 0: a rear foot against a riser
    forces[1, :] = (20.0, 10.0, 40.0)  # world 1: every foot loaded, with friction
    ctx = SimpleNamespace(view=SimpleNamespace(foot_forces=forces))
    np.testing.assert_array_equal(Stumble()(ctx), [1.0, 0.0, 0.0])


def test_an_apex_run_on_terrain_logs_its_levels_and_evaluates_on_fixed_tiles(tmp_path):
    from mushroom_loco.experiments.apex import evaluation_env_options, experiment
    from mushroom_loco.experiments.common.runner import read_metrics

    small = dict(
        n_epochs=1, n_iterations_per_epoch=1, n_envs=2, n_steps_per_env=4, n_eval_envs=1, n_eval_steps=4
    )
    experiment(terrain="rough", results_dir=str(tmp_path), **small)
    (row,) = read_metrics(tmp_path / "0")
    assert 0 <= row["terrain_level_max"] <= 5  # the authors' first rows: 0-5
    import json

    config = json.loads((tmp_path / "0" / "config.json").read_text())
    assert evaluation_env_options(config)["terrain"] == "rough"
    assert evaluation_env_options(config)["terrain_curriculum"] is False
    # the authors' reading of terrain: recorded, pushes off, their rough-terrain rewards
    assert config["terrain_reading"] == "authors" and config["pushes"] is False
    assert evaluation_env_options(config)["terrain_reading"] == "authors"
    experiment(terrain="rough", terrain_reading="flat", results_dir=str(tmp_path / "flat"), **small)
    flat = json.loads((tmp_path / "flat" / "0" / "config.json").read_text())
    assert "terrain_reading" not in flat and flat["pushes"] is True  # as the runs of before the option
    (row,) = read_metrics(tmp_path / "flat" / "0")
    assert row["terrain_level_mean"] == 0.0 and row["terrain_level_max"] == 0
    assert "terrain_reading" not in evaluation_env_options(flat)
    with pytest.raises(ValueError, match="unknown terrain_reading 'lava'"):
        experiment(terrain="rough", terrain_reading="lava", results_dir=str(tmp_path / "bad"), **small)


def test_the_terrain_evaluator_reports_each_tile_a_standing_policy_never_crosses():
    from mushroom_loco.evaluation.terrain import TerrainEvaluator

    class Still:
        deterministic = True

        def draw_action(self, obs):
            return np.zeros((len(obs), 12))

    env = BatchedLocoEnv("UnitreeGo2.trot", 4, seed=0, terrain=SMALL, reference_state_init=False, **OFF)
    tiles = [("stairs_up", 2), ("rough", 0)]
    metrics = TerrainEvaluator(env, tiles, n_steps=40)(Still())
    assert set(metrics) == {"stairs_up@2", "rough@0"}
    for tile in metrics.values():
        assert tile["success_rate"] == 0.0 and tile["distance"] < 0.5 and tile["worlds"] == 2
        assert tile["success_interval"][0] == 0.0 and 0.6 < tile["success_interval"][1] < 0.75  # 0 of 2
        # the gait's numbers per tile: a robot that stands hardly steps (it settles on its tile)
        assert tile["touchdowns_per_s"] < 1.0 and 0.0 <= tile["double_step_fraction"] <= 1.0
        assert isinstance(tile["pairing"], str)
    curriculum = curriculum_of(env)
    assert list(curriculum.levels) == [2, 0, 2, 0]
    with pytest.raises(ValueError, match="no tile"):
        TerrainEvaluator(env, [("lava", 0)])


def test_the_wilson_interval_of_a_success_rate():
    from mushroom_loco.evaluation.metrics import wilson_interval

    low, high = wilson_interval(5, 8)
    assert abs(low - 0.3057) < 1e-3 and abs(high - 0.8632) < 1e-3  # the textbook values
    assert wilson_interval(0, 8)[0] == 0.0 and wilson_interval(8, 8)[1] == 1.0
    narrow, wide = wilson_interval(16, 32), wilson_interval(4, 8)
    assert narrow[1] - narrow[0] < wide[1] - wide[0]  # more worlds, a tighter rate
    with pytest.raises(ValueError, match="successes <= trials"):
        wilson_interval(9, 8)


def test_a_terrain_run_starts_from_a_flat_ground_policy(tmp_path):
    import torch

    from mushroom_loco.algorithms import BatchedPPO
    from mushroom_loco.algorithms.checkpoint import CheckpointError
    from mushroom_loco.experiments.apex import experiment

    small = dict(
        n_epochs=1, n_iterations_per_epoch=1, n_envs=2, n_steps_per_env=4, n_eval_envs=1, n_eval_steps=4
    )
    experiment(results_dir=str(tmp_path / "flat"), **small)
    flat = tmp_path / "flat" / "0" / "agent_epoch_1.pt"
    env = BatchedLocoEnv(
        "UnitreeGo2.trot", 1, terrain=SMALL, **OFF, **{"reference_state_init": False, "policy_phase": False}
    )
    agent = BatchedPPO(env.info, critic_obs_dim=env.observations["critic"].dim, seed=5)
    agent.start_policy_from(flat)
    source = BatchedPPO.load(flat).model
    assert torch.equal(agent.model.actor[0].weight, source.actor[0].weight)
    assert not torch.equal(
        agent.model.critics[0][0].weight[:, :5], source.critics[0][0].weight[:, :5]
    )  # fresh
    phased = BatchedLocoEnv("UnitreeGo2.trot", 1, **OFF)  # one more policy input (the phase)
    other = BatchedPPO(phased.info, critic_obs_dim=phased.observations["critic"].dim, seed=5)
    with pytest.raises(CheckpointError, match="does not fit"):
        other.start_policy_from(flat)


@pytest.mark.parametrize("types", [("rough",), ("slope_up", "slope_down")])
def test_the_g1_walks_onto_rough_ground_and_slopes_and_reads_heights_above_them(types):
    """The G1 on the hardest row of rough and sloped tiles: spawned at the clip's pelvis height above
    its platform, the root height it observes is that height above the ground (not world z), and the
    critic sees the height scan. Tracking (flat-ground root positions) is refused on terrain."""
    config = replace(SMALL, types=types)
    env = BatchedLocoEnv("UnitreeG1.walk", 2 * len(types), seed=0, terrain=config)
    curriculum = curriculum_of(env)
    curriculum.levels[:] = config.n_levels - 1
    env.reset()
    core, terrain = env.core, env.core.terrain
    ground = terrain.height_at(core.qpos[:, :2])
    view = core.view()
    np.testing.assert_allclose(view.base_height, core.qpos[:, 2] - ground, atol=1e-9)
    heights = env.core.observe("policy")[:, 0]  # the first policy term is the root height
    np.testing.assert_allclose(heights, view.base_height, atol=1e-6)
    assert 0.5 < view.base_height.min() and view.base_height.max() < 0.9  # the clip's pelvis, ~0.72 m
    assert "height_scan" in core.observations["critic"].parts
    with pytest.raises(ValueError, match="does not run on terrain"):
        BatchedLocoEnv("UnitreeG1.walk", 1, terrain="rough", tracking=True)


def test_a_world_that_reaches_its_tiles_edge_ends_its_episode_there():
    """A fast gait would walk on into the neighbouring tiles and fall there: the evaluator stops it at
    the edge (success decided on its own tile)."""
    from mushroom_loco.evaluation.terrain import TerrainEvaluator

    env = BatchedLocoEnv("UnitreeGo2.trot", 2, seed=0, terrain=SMALL, reference_state_init=False, **OFF)

    class Pushed:  # the base carried forward at 2 m/s whatever the legs do
        deterministic = True

        def draw_action(self, obs):
            env.core.qvel[:, 0] = 2.0
            for data in env.core.datas:
                data.qvel[0] = 2.0
            return np.zeros((len(obs), 12))

    metrics = TerrainEvaluator(env, [("rough", 0)], n_steps=200)(Pushed())
    tile = metrics["rough@0"]
    assert tile["distance"] <= SMALL.tile_size / 2 + 0.1  # stopped at the edge, not 8 m on
    assert tile["episode_length"] < 200
    with pytest.raises(ValueError, match="do not fit"):
        TerrainEvaluator(env, [("rough", 0)], n_features=6)

"""Wrist forces (MAP eq. 4-6): the curriculum's values, the random process's statistics, constant
forces per episode, the forces' effect on a fixed-base G1, per-world seeding and exact resume."""

import pickle
from types import SimpleNamespace

import mujoco
import numpy as np
import pytest

from mushroom_loco.environments.core.worlds import LocoWorlds, WorldPieces
from mushroom_loco.environments.mdp.control import PDControl
from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal
from mushroom_loco.environments.mdp.hooks import TrainingProgress
from mushroom_loco.environments.mdp.termination import FallLimits
from mushroom_loco.environments.tasks.wrist_forces import (
    CONFIGURATIONS,
    ForceCurriculum,
    ForceOverride,
    WristForces,
)
from mushroom_loco.robots import get_robot

G1 = get_robot("g1")


class FakeWorlds:
    """What the hook touches of ``LocoWorlds``: model body ids, datas, rngs, progress, hook state."""

    def __init__(self, n=1, seed=0, model=None):
        self.model = model if model is not None else mujoco.MjModel.from_xml_path(str(G1.mjcf_path))
        self.robot = G1
        self.n_worlds = n
        self.datas = [mujoco.MjData(self.model) for _ in range(n)]
        self.rngs = [np.random.default_rng(seed + i) for i in range(n)]
        self.progress = TrainingProgress()
        self.hook_state = {}

    def bound(self, hook):
        hook.bind(self)
        return hook

    def run(self, hook, steps):
        """Forces (steps, N, n_bodies, 3) after each of ``steps`` control steps."""
        ids = np.arange(self.n_worlds)
        out = []
        for _ in range(steps):
            hook.after_step(self, ids)
            out.append(hook.forces.copy())
        return np.array(out)


def g1_worlds(n, seed, hooks):
    pieces = WorldPieces(
        robot=G1,
        control=PDControl(G1),
        goal=DirectionSpeedGoal(),
        fall_limits=FallLimits(1.0, 1.0, 0.3),
        hooks=tuple(hooks),
    )
    return LocoWorlds(pieces, n_worlds=n, seed=seed, n_threads=1)


# curriculum --------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "t, fraction", [(0, 0.0), (2999, 0.0), (3000, 0.0), (6000, 0.5), (9000, 1.0), (20000, 1.0)]
)
def test_paper_curriculum_values(t, fraction):
    curriculum = ForceCurriculum()  # eq. 6: start 3000, ramp 6000
    for name in ("down30", "down100", "multi"):
        s_max = np.array(CONFIGURATIONS[name])
        np.testing.assert_allclose(curriculum.scale(t, s_max), fraction * s_max)
    np.testing.assert_allclose(curriculum.scale(7500, (10, 10, -30)), (7.5, 7.5, -22.5))  # toward s_max


def test_shortened_step_and_no_curriculum():
    short = ForceCurriculum(start=100, ramp=200)
    assert [short.fraction(t) for t in (0, 99, 100, 150, 300, 1000)] == [0, 0, 0, 0.25, 1, 1]
    step = ForceCurriculum(start=50, ramp=0)
    assert [step.fraction(t) for t in (0, 49, 50, 51)] == [0, 0, 1, 1]
    np.testing.assert_allclose(ForceCurriculum.none().scale(0, (0, 0, -30)), (0, 0, -30))
    by_steps = ForceCurriculum(10, 10, counter="global_step")
    assert by_steps.at(TrainingProgress(global_step=15, iteration=0)) == 0.5


# the random process (eq. 4-5) ----------------------------------------------------------------
def test_random_process_statistics():
    scale = np.array([10.0, 20.0, 30.0])
    worlds = FakeWorlds(seed=3)
    hook = worlds.bound(WristForces(scale, curriculum=None, bound=None))
    hook.on_reset(worlds, np.arange(1))
    steps = 5000
    forces = worlds.run(hook, steps)[:, 0]  # (steps, 2 bodies, 3)
    increments = np.diff(np.concatenate([np.zeros((1, 2, 3)), forces]), axis=0)
    changed = np.any(increments != 0.0, axis=-1)  # (steps, 2)
    trials = changed.size
    rate = changed.mean()
    assert abs(rate - 0.2) < 4.0 * np.sqrt(0.2 * 0.8 / trials)  # binomial, 4 sigma
    jumps = increments[changed]  # (n_changes, 3)
    assert np.all(np.abs(jumps) <= scale)
    # U(-1, 1)·s: mean 0, std s/√3 per component
    assert np.all(np.abs(jumps.mean(axis=0)) < 4.0 * scale / np.sqrt(3.0 * len(jumps)))
    np.testing.assert_allclose(jumps.std(axis=0), scale / np.sqrt(3.0), rtol=0.1)
    assert np.abs(forces).max(axis=(0, 1)).min() > 2.0 * scale.max()  # eq. 4 alone walks away


def test_default_bound_is_the_current_scale():
    scale = np.array([10.0, 10.0, -30.0])
    worlds = FakeWorlds(seed=1)
    hook = worlds.bound(WristForces(scale, curriculum=ForceCurriculum(start=0, ramp=100)))
    worlds.progress.update(iteration=50)  # s(t) = s_max / 2
    hook.on_reset(worlds, np.arange(1))
    forces = worlds.run(hook, 2000)
    limit = np.abs(scale) / 2
    assert np.all(np.abs(forces) <= limit + 1e-12)
    assert np.isclose(np.abs(forces).max(axis=(0, 1, 2)), limit).all()  # the clip is reached
    worlds.progress.update(iteration=0)  # before the ramp: the clip pulls the forces to zero
    assert np.all(worlds.run(hook, 1) == 0.0)


def test_forces_are_zero_before_the_curriculum_starts_and_reset_zeros_the_walk():
    worlds = FakeWorlds(n=2, seed=0)
    hook = worlds.bound(WristForces("multi"))  # paper curriculum, iteration 0
    assert np.all(worlds.run(hook, 50) == 0.0)
    worlds.progress.update(iteration=9000)
    forces = worlds.run(hook, 50)
    assert np.any(forces[-1] != 0.0)
    hook.on_reset(worlds, np.array([1]))
    assert np.any(hook.forces[0] != 0.0) and np.all(hook.forces[1] == 0.0)
    assert np.all(worlds.datas[1].xfrc_applied == 0.0)


def test_forces_go_to_the_wrist_bodies_and_are_published():
    worlds = FakeWorlds(n=2, seed=0)
    hook = worlds.bound(WristForces("down30", curriculum="none", probability=1.0))
    worlds.run(hook, 3)
    assert worlds.hook_state["wrist_forces"] is hook.forces
    assert hook.forces.shape == (2, 2, 3)
    ids = [worlds.model.body(name).id for name in G1.hand_bodies]
    for i, data in enumerate(worlds.datas):
        np.testing.assert_array_equal(data.xfrc_applied[ids, :3], hook.forces[i])
        assert np.all(np.delete(data.xfrc_applied, ids, axis=0) == 0.0)
        assert np.all(data.xfrc_applied[:, 3:] == 0.0)  # forces only, no torques


# constant mode --------------------------------------------------------------------------------
def test_constant_forces_hold_within_an_episode_and_grow_across_episodes():
    worlds = FakeWorlds(n=2, seed=0)
    hook = worlds.bound(WristForces("down30", mode="constant", curriculum=ForceCurriculum(100, 100)))
    seen = []
    for iteration in (0, 150, 200, 400):
        worlds.progress.update(iteration=iteration)
        hook.on_reset(worlds, np.arange(2))
        start = hook.forces.copy()
        worlds.progress.update(iteration=iteration + 10)  # the curriculum moves within the episode
        forces = worlds.run(hook, 20)
        assert np.all(forces == start)
        seen.append(start[0, 0, 2])
    assert seen == [0.0, -15.0, -30.0, -30.0]


def test_constant_uniform_draw_keeps_the_direction():
    worlds = FakeWorlds(n=3, seed=4)
    hook = worlds.bound(WristForces("multi", mode="constant", curriculum=None, draw="uniform"))
    draws = []
    for _ in range(200):
        hook.on_reset(worlds, np.arange(3))
        draws.append(hook.forces.copy())
    draws = np.array(draws).reshape(-1, 3)
    factors = draws / np.array(CONFIGURATIONS["multi"])
    np.testing.assert_allclose(factors, factors[:, :1] * np.ones(3))  # same direction
    assert factors.min() >= 0.0 and factors.max() <= 1.0
    assert abs(factors[:, 0].mean() - 0.5) < 0.05


def test_test_forces_override_the_curriculum():
    worlds = FakeWorlds(n=1)
    hook = worlds.bound(WristForces("down30", mode="random", test_forces="down100"))
    hook.on_reset(worlds, np.arange(1))  # iteration 0: the curriculum would give 0 N
    np.testing.assert_array_equal(hook.forces[0], [[0, 0, -100], [0, 0, -100]])
    assert np.all(worlds.run(hook, 5)[-1] == hook.forces)  # constant test forces stay
    hook.set_test_forces(ForceOverride((5.0, 5.0, 5.0), mode="random"))
    hook.on_reset(worlds, np.arange(1))
    forces = worlds.run(hook, 500)
    assert np.any(forces != 0.0) and np.all(np.abs(forces) <= 5.0)
    hook.set_test_forces(None)  # back to training: iteration 0, nothing
    hook.on_reset(worlds, np.arange(1))
    assert np.all(worlds.run(hook, 20) == 0.0)


# physics: the forces act on the wrists -------------------------------------------------------
def fixed_base_g1():
    spec = mujoco.MjSpec.from_file(str(G1.mjcf_path))
    spec.delete(spec.body("pelvis").joints[0])  # the pelvis is welded to the world
    for key in list(spec.keys):
        spec.delete(key)
    spec.option.gravity = [0.0, 0.0, 0.0]
    for flag in ("mjDSBL_CONTACT", "mjDSBL_FRICTIONLOSS", "mjDSBL_LIMIT"):  # no constraint force
        spec.option.disableflags |= getattr(mujoco.mjtDisableBit, flag)
    return spec.compile()


def test_wrist_forces_drive_the_arms_by_the_jacobian_transpose():
    model = fixed_base_g1()
    worlds = FakeWorlds(n=1, model=model)
    data = worlds.datas[0]
    data.qpos[:] = G1.default_pose
    for side in ("left", "right"):  # forearms forward, as when carrying a box
        data.qpos[model.joint(f"{side}_elbow_joint").qposadr[0]] = 0.0
    mujoco.mj_forward(model, data)
    assert np.allclose(data.qacc, 0.0, atol=1e-9)  # no gravity, no velocity, no torque: at rest
    hook = worlds.bound(WristForces("down30", mode="constant", curriculum=None))
    hook.on_reset(worlds, np.arange(1))
    mujoco.mj_forward(model, data)
    mujoco.mj_rnePostConstraint(model, data)
    expected = np.zeros(model.nv)  # Jᵀ f of both wrists, f at each body's centre of mass
    for name in G1.hand_bodies:
        body = model.body(name).id
        jacp = np.zeros((3, model.nv))
        mujoco.mj_jacBodyCom(model, data, jacp, None, body)
        expected += jacp.T @ np.array([0.0, 0.0, -30.0])
        # cfrc_ext (com-based [torque, force]) of the wrist body carries the applied force
        np.testing.assert_allclose(data.cfrc_ext[body, 3:], [0.0, 0.0, -30.0], atol=1e-9)
    generalized = np.zeros(model.nv)
    mujoco.mj_mulM(model, data, generalized, data.qacc)  # M q̈ = Jᵀ f: no other force acts
    np.testing.assert_allclose(generalized, expected, atol=1e-8)
    shoulders = [model.joint(f"{side}_shoulder_pitch_joint").dofadr[0] for side in ("left", "right")]
    legs = [model.joint(f"{side}_knee_joint").dofadr[0] for side in ("left", "right")]
    assert np.all(np.abs(expected[shoulders]) > 5.0)  # N·m: 30 N some 0.25 m before the shoulders
    assert np.all(expected[legs] == 0.0)  # nothing below the waist


# real worlds: per-world seeding, resets, exact resume -------------------------------------------
def test_world_i_of_a_batch_equals_a_single_world_seeded_seed_plus_i():
    def run(n, seed):
        hook = WristForces("multi", curriculum=None)
        worlds = g1_worlds(n, seed, [hook])
        worlds.reset()
        out = []
        for _ in range(15):
            worlds.step(np.zeros((n, G1.n_joints)))
            out.append(hook.forces.copy())
        return np.array(out)

    batched = run(3, 10)
    for i in range(3):
        np.testing.assert_array_equal(batched[:, i], run(1, 10 + i)[:, 0])
    assert not np.array_equal(batched[:, 0], batched[:, 1])


def test_pickle_round_trip_keeps_the_forces():
    hook = WristForces("multi", curriculum=None, probability=0.5)
    worlds = g1_worlds(2, 0, [hook])
    worlds.reset()
    zeros = np.zeros((2, G1.n_joints))
    for _ in range(10):
        worlds.step(zeros)
    copy = pickle.loads(pickle.dumps(worlds))
    loaded = next(h for h in copy.hooks if isinstance(h, WristForces))
    assert copy.hook_state["wrist_forces"] is loaded.forces
    np.testing.assert_array_equal(loaded.forces, hook.forces)
    ids = [copy.model.body(name).id for name in G1.hand_bodies]
    for i in range(2):
        np.testing.assert_array_equal(copy.datas[i].xfrc_applied[ids, :3], hook.forces[i])
    for _ in range(5):  # both continue bit for bit
        worlds.step(zeros)
        copy.step(zeros)
        np.testing.assert_array_equal(copy.qpos, worlds.qpos)
        np.testing.assert_array_equal(loaded.forces, hook.forces)
    copy.close()
    worlds.close()


# options --------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "kwargs, option",
    [
        ({"mode": "sinusoidal"}, "mode"),
        ({"s_max": (0.0, -30.0)}, "s_max"),
        ({"s_max": "down50"}, "s_max"),
        ({"s_max": (0.0, 0.0, np.nan)}, "s_max"),
        ({"probability": 1.5}, "probability"),
        ({"probability": -0.1}, "probability"),
        ({"draw": "normal"}, "draw"),
        ({"bound": "tight"}, "bound"),
        ({"curriculum": "fast"}, "curriculum"),
        ({"test_forces": ForceOverride}, "test_forces"),
    ],
)
def test_bad_options_raise(kwargs, option):
    with pytest.raises((ValueError, TypeError), match=option):
        WristForces(**kwargs)


def test_bad_curriculum_and_shapes_raise():
    with pytest.raises(ValueError, match="ramp"):
        ForceCurriculum(ramp=-1)
    with pytest.raises(ValueError, match="start"):
        ForceCurriculum(start=-5)
    with pytest.raises(ValueError, match="counter"):
        ForceCurriculum(counter="episodes")
    with pytest.raises(ValueError, match="mode"):
        ForceOverride("down30", mode="impulse")
    worlds = FakeWorlds()
    with pytest.raises(ValueError, match="s_max"):
        worlds.bound(WristForces(np.zeros((3, 3))))  # three rows for two wrists
    per_body = worlds.bound(WristForces([[0, 0, -30], [0, 0, -10]], mode="constant", curriculum=None))
    per_body.on_reset(worlds, np.arange(1))
    np.testing.assert_array_equal(per_body.forces[0], [[0, 0, -30], [0, 0, -10]])
    go2 = SimpleNamespace(**{**vars(FakeWorlds()), "robot": get_robot("go2")})
    with pytest.raises(ValueError, match="hand_bodies"):
        WristForces().bind(go2)

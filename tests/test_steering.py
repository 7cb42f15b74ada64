"""Steering (MAP eq. 7-8): the rewards on hand-set states, commands that change at their drawn
times within an episode, per-world seeding, options."""

import numpy as np
import pytest

from mushroom_loco.environments.core.worlds import LocoWorlds, WorldPieces
from mushroom_loco.environments.mdp.commands import VelocityCommand
from mushroom_loco.environments.mdp.control import PDControl
from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal
from mushroom_loco.environments.mdp.rewards import REWARD_TERMS, Reward, RewardContext
from mushroom_loco.environments.mdp.termination import FallLimits
from mushroom_loco.environments.tasks.steering import MIMICKIT_WEIGHTS, SteeringCommand
from mushroom_loco.kinematics.view import StateView
from mushroom_loco.robots import get_robot

G1 = get_robot("g1")
ZEROS = np.zeros((1, G1.n_joints))


def g1_worlds(n, seed, hooks=(), reward=None, goal=None):
    pieces = WorldPieces(
        robot=G1,
        control=PDControl(G1),
        goal=goal or DirectionSpeedGoal(max_speed=1.0),
        fall_limits=FallLimits(1.0, 1.0, 0.3),
        hooks=tuple(hooks),
        reward=reward,
    )
    return LocoWorlds(pieces, n_worlds=n, seed=seed, n_threads=1)


@pytest.fixture(scope="module")
def g1_model():
    worlds = g1_worlds(1, 0)
    yield worlds.model, worlds.layout
    worlds.close()


def context(model_layout, yaw, velocity_xy, theta, speed):
    """A dataset view of N hand-set states: base yaw (rad), world xy velocity, goal θ and v."""
    model, layout = model_layout
    yaw = np.atleast_1d(np.asarray(yaw, dtype=float))
    n = len(yaw)
    qpos = np.tile(G1.default_qpos, (n, 1))
    qpos[:, layout.base_quat] = np.stack(
        [np.cos(yaw / 2), np.zeros(n), np.zeros(n), np.sin(yaw / 2)], axis=-1
    )
    qvel = np.zeros((n, model.nv))
    qvel[:, layout.base_lin_vel[:2]] = np.asarray(velocity_xy, dtype=float).reshape(n, 2)
    theta = np.broadcast_to(theta, (n,))
    goal = np.stack([np.cos(theta), np.sin(theta), np.broadcast_to(speed, (n,))], axis=-1)
    view = StateView(layout, G1, model, qpos, qvel, goal)
    return RewardContext(
        view, np.zeros(n, bool), qvel[:, :2], goal[:, 2:] * goal[:, :2], None, 0.01, np.ones(n, bool)
    )


# rewards ------------------------------------------------------------------------------------
def test_velocity_reward_on_hand_set_states(g1_model):
    r_vel = REWARD_TERMS.get("steering_velocity")()
    theta, speed = 0.7, 0.8
    exact = speed * np.array([np.cos(theta), np.sin(theta)])
    ctx = context(g1_model, [0.0, 2.0, 0.0, 0.0], [exact, exact, [0.3, 0.4], [0.0, 0.0]], theta, speed)
    errors = [0.0, 0.0, np.sum((np.array([0.3, 0.4]) - exact) ** 2), speed**2]
    np.testing.assert_allclose(r_vel(ctx), np.exp(-np.array(errors)), rtol=1e-12)
    assert r_vel(ctx)[0] == 1.0 and r_vel(ctx)[1] == 1.0  # the heading does not matter
    # a hand-computed case: target 0.5 m/s along +x, moving (0.3, 0.4): ‖(−0.2, 0.4)‖² = 0.2
    ctx = context(g1_model, 0.0, [0.3, 0.4], 0.0, 0.5)
    np.testing.assert_allclose(r_vel(ctx), np.exp(-0.2))
    np.testing.assert_allclose(REWARD_TERMS.get("steering_velocity")(scale=2.0)(ctx), np.exp(-0.4))
    backwards = context(g1_model, 0.0, [-0.1, 0.0], 0.0, 0.5)
    assert REWARD_TERMS.get("steering_velocity")(zero_backwards=True)(backwards)[0] == 0.0
    np.testing.assert_allclose(r_vel(backwards), np.exp(-0.36))


def test_facing_reward_on_hand_set_states(g1_model):
    r_face = REWARD_TERMS.get("steering_facing")()
    yaws = np.array([0.3, 0.3 + np.pi / 2, 0.3 - np.pi / 2, 0.3 + np.pi, 0.3 + np.pi / 3])
    ctx = context(g1_model, yaws, np.zeros((5, 2)), 0.3, 0.5)
    # ‖d_h − d_tar‖² = 2 − 2 cos Δ: 0, 2 (90°), 2, 4 (180°), 1 (60°)
    np.testing.assert_allclose(r_face(ctx), np.exp(-np.array([0.0, 2.0, 2.0, 4.0, 1.0])), atol=1e-12)
    dot = REWARD_TERMS.get("steering_facing")(form="dot")(ctx)  # MimicKit's max(0, cos Δ)
    np.testing.assert_allclose(dot, [1.0, 0.0, 0.0, 0.0, 0.5], atol=1e-12)


def test_task_reward_is_the_weighted_sum_on_live_worlds():
    reward = Reward(groups={"task": MIMICKIT_WEIGHTS})
    worlds = g1_worlds(2, 0, [SteeringCommand(speed_range=(0.2, 1.0))], reward=reward)
    worlds.reset()
    for _ in range(3):
        _, total, _, info = worlds.step(np.zeros((2, G1.n_joints)))
    view = worlds.view()
    d_tar, speed = worlds.goal[:, :2], worlds.goal[:, 2:]
    yaw = view.rpy[:, 2]
    r_vel = np.exp(-np.sum((worlds.qvel[:, :2] - speed * d_tar) ** 2, axis=-1))
    r_face = np.exp(-np.sum((np.stack([np.cos(yaw), np.sin(yaw)], -1) - d_tar) ** 2, axis=-1))
    np.testing.assert_allclose(info["reward_steering_velocity"], r_vel, rtol=1e-12)
    np.testing.assert_allclose(info["reward_steering_facing"], r_face, rtol=1e-12)
    np.testing.assert_allclose(total, 0.7 * r_vel + 0.3 * r_face, rtol=1e-12)
    np.testing.assert_allclose(worlds.target_velocity, speed * d_tar)  # the core follows the command
    worlds.close()


# the command --------------------------------------------------------------------------------
def test_command_changes_at_the_drawn_times_and_holds_between():
    hook = SteeringCommand(change_interval=(0.1, 0.3), speed_range=(0.2, 0.9))
    worlds = g1_worlds(1, 7, [hook])
    worlds.reset()
    dt = worlds.dt
    goals, change_steps = [worlds.goal[0].copy()], []
    for step in range(1, 201):
        due = hook.next_change[0]
        before = worlds.goal[0].copy()
        worlds.step(ZEROS)
        goal = worlds.goal[0].copy()
        if step * dt >= due - 1e-9:
            change_steps.append(step)
            assert not np.allclose(goal, before)
            assert 0.1 - 1e-9 <= hook.next_change[0] - step * dt <= 0.3 + 1e-9
        else:
            np.testing.assert_array_equal(goal, before)
            assert hook.next_change[0] == due
        goals.append(goal)
    goals = np.array(goals)
    assert len(change_steps) == hook.changes[0] and 200 * dt / 0.3 - 1 <= len(change_steps) <= 200 * dt / 0.1
    gaps = np.diff(change_steps) * dt
    assert gaps.min() >= 0.1 - dt and gaps.max() <= 0.3 + dt
    np.testing.assert_allclose(np.linalg.norm(goals[:, :2], axis=-1), 1.0)
    assert goals[:, 2].min() >= 0.2 and goals[:, 2].max() <= 0.9
    worlds.reset()  # a reset draws a new command and restarts the clock
    assert hook.changes[0] == 0 and 0.1 <= hook.next_change[0] <= 0.3
    worlds.close()


def test_world_i_of_a_batch_equals_a_single_world_seeded_seed_plus_i():
    def run(n, seed):
        hook = SteeringCommand(change_interval=(0.05, 0.2))
        worlds = g1_worlds(n, seed, [hook])
        worlds.reset()
        out = [worlds.goal.copy()]
        for _ in range(60):
            worlds.step(np.zeros((n, G1.n_joints)))
            out.append(worlds.goal.copy())
        worlds.close()
        return np.array(out), hook.changes.copy()

    batched, changes = run(3, 20)
    assert np.all(changes > 2)
    for i in range(3):
        single, single_changes = run(1, 20 + i)
        np.testing.assert_array_equal(batched[:, i], single[:, 0])
        assert changes[i] == single_changes[0]
    assert not np.array_equal(batched[:, 0], batched[:, 1])


def test_directions_relative_to_the_heading_turn_at_most_the_range():
    hook = SteeringCommand(
        change_interval=(0.05, 0.1), direction_range=(-np.pi / 4, np.pi / 4), relative_to="heading"
    )
    worlds = g1_worlds(4, 3, [hook])
    worlds.reset()
    for _ in range(30):
        due = worlds.episode_step * worlds.dt + worlds.dt >= hook.next_change - 1e-9
        worlds.step(np.zeros((4, G1.n_joints)))
        new_yaw = worlds.view().rpy[:, 2]
        theta = np.arctan2(worlds.goal[:, 1], worlds.goal[:, 0])
        turn = np.angle(np.exp(1j * (theta - new_yaw)))
        assert np.all(np.abs(turn[due]) <= np.pi / 4 + 1e-9)  # drawn against the heading of the moment
    worlds.close()


# options ------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "kwargs, option",
    [
        ({"change_interval": (0.0, 1.0)}, "change_interval"),
        ({"change_interval": (3.0, 2.0)}, "change_interval"),
        ({"change_interval": (1.0,)}, "change_interval"),
        ({"speed_range": (-0.5, 1.0)}, "speed_range"),
        ({"speed_range": (1.0, np.inf)}, "speed_range"),
        ({"direction_range": (-4.0, 4.0)}, "direction_range"),
        ({"relative_to": "body"}, "relative_to"),
    ],
)
def test_bad_options_raise(kwargs, option):
    with pytest.raises(ValueError, match=option):
        SteeringCommand(**kwargs)


def test_bad_pairings_raise():
    with pytest.raises(ValueError, match="max speed"):
        g1_worlds(1, 0, [SteeringCommand(speed_range=(0.0, 1.5))])  # the goal space stops at 1 m/s
    with pytest.raises(ValueError, match="DirectionSpeedGoal"):
        g1_worlds(1, 0, [SteeringCommand()], goal=VelocityCommand())
    with pytest.raises(ValueError, match="scale"):
        REWARD_TERMS.get("steering_velocity")(scale=0.0)
    with pytest.raises(ValueError, match="form"):
        REWARD_TERMS.get("steering_facing")(form="cosine")

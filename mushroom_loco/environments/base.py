"""``LocoEnv``: a robot-agnostic mushroom-rl Environment composed of named pieces.

What varies between studies (control mode, goal, absorbing check, reward, initial state,
observation parts) is an object passed in; the env only steps physics and calls them.
"""

from __future__ import annotations

import mujoco
import numpy as np
from mushroom_rl.core import Environment, MDPInfo
from mushroom_rl.utils.spaces import Box

from mushroom_loco.environments.control import ControlMode
from mushroom_loco.environments.goals import DirectionSpeedGoal
from mushroom_loco.environments.initial_state import DefaultPose, InitialState
from mushroom_loco.environments.model import build_model
from mushroom_loco.environments.observation import DEFAULT_PARTS, Observation
from mushroom_loco.environments.registry import ENVIRONMENTS, parse_env_name
from mushroom_loco.environments.rendering import OffscreenRenderer
from mushroom_loco.environments.rewards import Reward, StepContext, velocity_tracking_metric
from mushroom_loco.environments.state import StateLayout, as_index
from mushroom_loco.environments.termination import FallCheck, FallLimits
from mushroom_loco.robots import RobotSpec


class ActionError(ValueError):
    """An action of the wrong shape or with NaN/inf entries."""


class LocoEnv(Environment):
    """A legged robot in MuJoCo with mushroom-rl semantics.

    Args:
        robot (RobotSpec): the robot's facts (MJCF, joints, limits);
        control (ControlMode): maps actions in [-1, 1] to actuator commands;
        goal (DirectionSpeedGoal): draws the episode's goal, gives the target velocity;
        fall_limits (FallLimits): roll, pitch and absolute base-height limits of the fall check;
        initial_state (DefaultPose | DatasetStates, None): start-state distribution (default pose);
        reward (Reward, None): environment reward terms (none: the thesis's MDP\\R);
        observation_parts (tuple): names of the observation parts, see ``observation.py``;
        timestep (float, 0.001): physics step in s (1 kHz as in the thesis);
        contact_model (str, "fast"): contact/solver settings, see ``contact_models.py``;
        n_substeps (int, 10): physics steps per control step (100 Hz control);
        horizon (int, 1000): episode length in control steps;
        gamma (float, 0.99): discount factor;
        seed (int, None): seed of the env's random generator.
    """

    def __init__(
        self,
        robot: RobotSpec,
        control: ControlMode,
        goal: DirectionSpeedGoal,
        fall_limits: FallLimits,
        initial_state=None,
        reward: Reward | None = None,
        observation_parts: tuple[str, ...] = DEFAULT_PARTS,
        timestep: float = 0.001,
        contact_model: str = "fast",
        n_substeps: int = 10,
        horizon: int = 1000,
        gamma: float = 0.99,
        seed: int | None = None,
    ) -> None:
        if n_substeps < 1 or timestep <= 0:
            raise ValueError(f"need n_substeps >= 1 and timestep > 0, got {n_substeps}, {timestep}")
        self.robot = robot
        self.control = control
        self.goal_space = goal
        self.reward_fn = reward if reward is not None else Reward()

        self._model = build_model(robot, control, timestep, contact_model)
        self._data = mujoco.MjData(self._model)
        self._n_substeps = n_substeps

        self.layout = StateLayout.from_model(self._model, robot)
        self.observation = Observation(self.layout, goal.dim, observation_parts)
        self.fall_check = FallCheck(self.layout, fall_limits)
        self.initial_state = (
            initial_state if initial_state is not None else DefaultPose(robot.default_qpos, self._model.nv)
        )
        self._trunk_id = self._model.body(robot.base_body).id
        self._foot_geom_ids = np.array([self._model.geom(name).id for name in robot.foot_geoms])
        self._renderer: OffscreenRenderer | None = None

        self._rng = np.random.default_rng(seed)
        self._goal = goal.goals[0]  # until the first reset draws one
        self._target_velocity = goal.target_velocity(self._goal)
        self._action_shape = (robot.n_joints,)
        self._base_vel_xy = as_index(self.layout.base_lin_vel[:2])

        obs_low = np.full(self.observation.dim, -np.inf)
        obs_high = np.full(self.observation.dim, np.inf)
        if "goal" in self.observation.slices:
            obs_low[self.observation.slices["goal"]] = goal.low
            obs_high[self.observation.slices["goal"]] = goal.high
        mdp_info = MDPInfo(
            Box(obs_low, obs_high),
            Box(-np.ones(robot.n_joints), np.ones(robot.n_joints)),
            gamma,
            horizon,
            dt=timestep * n_substeps,
        )
        super().__init__(mdp_info)

    # mushroom-rl interface -------------------------------------------------------------------
    @classmethod
    def make(cls, env_name: str, *args, **kwargs) -> LocoEnv:
        """Build a registered env from a dotted name such as ``"UnitreeA1.straight.torque"``."""
        env_cls, options = parse_env_name(env_name)
        return ENVIRONMENTS.get(env_cls).generate(*options, *args, **kwargs)

    def seed(self, seed: int | None) -> None:
        self._rng = np.random.default_rng(seed)

    def reset(self, state=None) -> np.ndarray:
        """Start an episode from ``state`` (an ``InitialState``, or a vector [qpos, qvel(, goal)]),
        or from a draw of the initial-state distribution when ``state`` is None."""
        if state is not None and not isinstance(state, InitialState):
            state = self._state_from_vector(np.asarray(state, dtype=float))
        state = self.draw_episode_start(self._rng, state)
        mujoco.mj_resetData(self._model, self._data)
        self._data.qpos[:] = state.qpos
        self._data.qvel[:] = state.qvel
        mujoco.mj_forward(self._model, self._data)
        self._goal = state.goal
        self._target_velocity = self.goal_space.target_velocity(self._goal)
        return self.observation(self._data.qpos, self._data.qvel, self._goal)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, dict]:
        action = self.check_action(action)
        self._data.ctrl[:] = self.control.ctrl(action)
        mujoco.mj_step(self._model, self._data, nstep=self._n_substeps)
        return self.outcome(self._data.qpos, self._data.qvel, action, self._goal, self._target_velocity)

    # the pieces a batched env shares: each works on one state or on arrays of states --------
    def draw_episode_start(self, rng: np.random.Generator, state: InitialState | None = None) -> InitialState:
        """The start of an episode: ``state`` or a draw of the initial-state distribution, with
        a goal (the state's own, else drawn from the goal space). All randomness comes from ``rng``."""
        if state is None:
            state = self.initial_state.sample(rng, self.layout)
        goal = np.asarray(state.goal, dtype=float) if state.goal is not None else self.goal_space.sample(rng)
        return InitialState(state.qpos, state.qvel, goal)

    def check_action(self, action: np.ndarray) -> np.ndarray:
        """The action as float array of the action shape (leading batch dims allowed), or ActionError."""
        action = np.asarray(action, dtype=float)
        if action.shape[-1:] != self._action_shape or action.ndim > 2:
            raise ActionError(f"expected an action of shape {self._action_shape}, got {action.shape}")
        if not np.isfinite(action).all():
            raise ActionError(f"action has NaN or inf entries: {action}")
        return action

    def outcome(
        self,
        qpos: np.ndarray,
        qvel: np.ndarray,
        action: np.ndarray,
        goal: np.ndarray,
        target_velocity: np.ndarray,
    ) -> tuple:
        """(obs, reward, absorbing, info) after a control step, for one state or a batch."""
        obs = self.observation(qpos, qvel, goal)
        absorbing = self.fall_check(qpos)
        base_velocity = qvel[..., self._base_vel_xy]
        info = {"tracking_reward": velocity_tracking_metric(target_velocity, base_velocity)}
        reward = np.zeros(qpos.shape[:-1]) if qpos.ndim > 1 else 0.0
        if self.reward_fn.weights:
            ctx = StepContext(
                qpos.copy(), qvel.copy(), action, goal, base_velocity.copy(), target_velocity, absorbing
            )
            reward, terms = self.reward_fn(ctx)
            info.update({f"reward_{name}": value for name, value in terms.items()})
        return obs, reward, absorbing, info

    def render(self, record: bool = False, width: int = 640, height: int = 360) -> np.ndarray:
        """RGB frame from the tracking camera with the goal arrow above the trunk."""
        if self._renderer is None:
            self._renderer = OffscreenRenderer(self._model, width, height, camera="track")
        trunk = self._data.xpos[self._trunk_id]
        start = trunk + np.array([0.0, 0.0, 0.25])
        end = start + 0.5 * np.append(self._goal[:2], 0.0)
        return self._renderer.render(self._data, arrow=(start, end))

    def stop(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # package interface -----------------------------------------------------------------------
    def obs_from_state(
        self, qpos: np.ndarray, qvel: np.ndarray, goal: np.ndarray | None = None
    ) -> np.ndarray:
        """Observation(s) of states (batched over leading dims): what a dataset turns into."""
        return self.observation(qpos, qvel, goal)

    def foot_contacts(self) -> np.ndarray:
        """Whether each foot geom (spec order) touches something, from the current contacts."""
        n = self._data.ncon
        touching = np.concatenate([self._data.contact.geom1[:n], self._data.contact.geom2[:n]])
        return np.isin(self._foot_geom_ids, touching)

    @property
    def model(self) -> mujoco.MjModel:
        return self._model

    @property
    def data(self) -> mujoco.MjData:
        return self._data

    @property
    def goal(self) -> np.ndarray:
        return self._goal.copy()

    @property
    def base_height(self) -> float:
        return float(self._data.qpos[self.layout.base_pos[2]])

    def _state_from_vector(self, vector: np.ndarray) -> InitialState:
        nq, nv, ng = self.layout.nq, self.layout.nv, self.goal_space.dim
        if vector.shape not in ((nq + nv,), (nq + nv + ng,)):
            raise ValueError(
                f"a reset state vector must be [qpos, qvel] ({nq + nv}) or [qpos, qvel, goal] "
                f"({nq + nv + ng}), got shape {vector.shape}"
            )
        goal = vector[nq + nv :] if vector.shape[0] > nq + nv else None
        return InitialState(vector[:nq].copy(), vector[nq : nq + nv].copy(), goal)

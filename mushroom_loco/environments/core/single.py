"""``LocoEnv``: a robot-agnostic mushroom-rl Environment composed of named pieces.

What varies between studies (control mode, goal, absorbing check, reward groups, initial state,
observation groups, hooks) is an object passed in. The env is the N = 1 face of ``LocoWorlds``
(core.py), which holds the only implementation of reset and step; ``BatchedLocoEnv`` is its
N-world face. ``LocoEnv.make(name, n_worlds=N)`` builds the core for N worlds.
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np
from mushroom_rl.core import Environment, MDPInfo
from mushroom_rl.utils.spaces import Box

from mushroom_loco.environments.core.registry import ENVIRONMENTS, parse_env_name
from mushroom_loco.environments.core.rendering import OffscreenRenderer
from mushroom_loco.environments.core.worlds import ActionError, LocoWorlds, WorldPieces
from mushroom_loco.environments.mdp.control import ControlMode
from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal
from mushroom_loco.environments.mdp.hooks import Hook
from mushroom_loco.environments.mdp.initial_state import InitialState
from mushroom_loco.environments.mdp.observation import DEFAULT_PARTS
from mushroom_loco.environments.mdp.rewards import Reward
from mushroom_loco.environments.mdp.termination import FallLimits
from mushroom_loco.kinematics.view import StateView
from mushroom_loco.robots import RobotSpec

__all__ = ["ActionError", "LocoEnv"]


class LocoEnv(Environment):
    """A legged robot in MuJoCo with mushroom-rl semantics.

    Args:
        robot (RobotSpec): the robot's facts (MJCF, joints, limits);
        control (ControlMode): maps actions in [-1, 1] to actuator commands;
        goal (DirectionSpeedGoal): draws the episode's goal, gives the target velocity;
        fall_limits (FallLimits): roll, pitch and absolute base-height limits of the fall check;
        initial_state (DefaultPose | DatasetStates, None): start-state distribution (default pose);
        reward (Reward, None): environment reward groups (none: the thesis's MDP\\R);
        observation_parts (tuple): terms of the policy observation, see ``observation.py``;
        observation_groups (dict, None): further groups, e.g. {"critic": (...)}, in info["obs_<g>"];
        observation_noise (dict, None): {group: {term: std}} noise on live observations;
        observation_scales (dict, None): {group: {term: factor}};
        fall_contact_bodies (tuple[str, ...]): bodies whose contact with the floor is a fall;
        terminations (tuple, ()): further absorbing conditions, callables of the step's
            ``StateView`` returning (N,) bool (e.g. ``PoseErrorTermination``);
        hooks (tuple[Hook, ...]): on-reset / interval / after-step pieces;
        timestep (float, 0.001): physics step in s (1 kHz as in the thesis);
        contact_model (str, "fast"): contact/solver settings, see ``contact_models.py``;
        n_substeps (int, 10): physics steps per control step (100 Hz control);
        horizon (int, 1000): episode length in control steps;
        gamma (float, 0.99): discount factor;
        seed (int, None): seed of world 0's random generator (world i: seed + i);
        n_worlds (int, 1): worlds of the core; ``reset``/``step`` need 1, use ``BatchedLocoEnv`` else;
        n_threads (int, 2): threads stepping physics when n_worlds > 1.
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
        observation_groups: dict[str, tuple[str, ...]] | None = None,
        observation_noise: dict[str, dict[str, float]] | None = None,
        observation_scales: dict[str, dict[str, float]] | None = None,
        fall_contact_bodies: tuple[str, ...] = (),
        terminations: tuple[Callable[[StateView], np.ndarray], ...] = (),
        hooks: tuple[Hook, ...] = (),
        timestep: float = 0.001,
        contact_model: str = "fast",
        n_substeps: int = 10,
        horizon: int = 1000,
        gamma: float = 0.99,
        seed: int | None = None,
        n_worlds: int = 1,
        n_threads: int = 2,
    ) -> None:
        groups = {"policy": tuple(observation_parts), **(observation_groups or {})}
        pieces = WorldPieces(
            robot,
            control,
            goal,
            fall_limits,
            initial_state,
            reward,
            groups,
            observation_noise or {},
            tuple(hooks),
            contact_model,
            observation_scales or {},
            tuple(fall_contact_bodies),
            tuple(terminations),
        )
        self.core = LocoWorlds(pieces, n_worlds, timestep, n_substeps, horizon, seed, n_threads)
        self.robot, self.control, self.goal_space = robot, control, goal
        self.reward_fn = self.core.reward
        self.layout, self.observation = self.core.layout, self.core.observation
        self.fall_check, self.initial_state = self.core.fall_check, self.core.initial_state
        self._trunk_id = self.core.model.body(robot.base_body).id
        self._foot_geom_ids = np.array([self.core.model.geom(name).id for name in robot.foot_geoms])
        self._renderer: OffscreenRenderer | None = None

        obs_low = np.full(self.observation.dim, -np.inf)
        obs_high = np.full(self.observation.dim, np.inf)
        if "goal" in self.observation.slices:  # the goal's bounds, times the group's scale for it
            scale = self.observation.scales.get("goal", 1.0)
            ends = np.stack([np.asarray(goal.low) * scale, np.asarray(goal.high) * scale])
            obs_low[self.observation.slices["goal"]] = ends.min(axis=0)
            obs_high[self.observation.slices["goal"]] = ends.max(axis=0)
        action_bound = getattr(control, "action_clip", 1.0)  # what the control mode accepts
        mdp_info = MDPInfo(
            Box(obs_low, obs_high),
            Box(-action_bound * np.ones(robot.n_joints), action_bound * np.ones(robot.n_joints)),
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
        self.core.seed(seed)

    def reset(self, state=None) -> np.ndarray:
        """Start an episode from ``state`` (an ``InitialState``, or a vector [qpos, qvel(, goal)]),
        or from a draw of the initial-state distribution when ``state`` is None."""
        self._single_world()
        if state is not None and not isinstance(state, InitialState):
            state = self._state_from_vector(np.asarray(state, dtype=float))
        return self.core.reset_all(states=[state])[0]

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, dict]:
        if self.core.n_worlds != 1:
            self._single_world()
        action = self.core.check_action(action)
        if action.ndim != 1:
            raise ActionError(f"expected an action of shape {action.shape[-1:]}, got {action.shape}")
        obs, reward, absorbing, info = self.core.step_checked(action[None])
        return (
            obs[0],
            float(reward[0]),
            bool(absorbing[0]),
            {key: _item(value) for key, value in info.items()},
        )

    def render(self, record: bool = False, width: int = 640, height: int = 360) -> np.ndarray:
        """RGB frame from the tracking camera with the goal arrow above the trunk."""
        if self._renderer is None:
            self._renderer = OffscreenRenderer(self.model, width, height, camera="track")
        trunk = self.data.xpos[self._trunk_id]
        start = trunk + np.array([0.0, 0.0, 0.25])
        end = start + 0.5 * np.append(self.core.goal[0, :2], 0.0)
        return self._renderer.render(self.data, arrow=(start, end))

    def stop(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # package interface -----------------------------------------------------------------------
    def obs_from_state(
        self,
        qpos: np.ndarray,
        qvel: np.ndarray,
        goal: np.ndarray | None = None,
        group: str = "policy",
        **fields: np.ndarray,
    ) -> np.ndarray:
        """Observation(s) of states (batched over leading dims): what a dataset turns into. Terms
        that read more than (qpos, qvel, goal) take it from ``fields`` (action, previous_action,
        phase, contacts), e.g. a dataset's arrays."""
        qpos = np.asarray(qpos, dtype=float)
        qvel = np.asarray(qvel, dtype=float)
        lead = qpos.shape[:-1]
        if qpos.shape[-1] != self.layout.nq or qvel.shape[:-1] != lead or qvel.shape[-1] != self.layout.nv:
            raise ValueError(
                f"expected qpos (..., {self.layout.nq}) and qvel (..., {self.layout.nv}) with the same "
                f"leading shape, got {qpos.shape} and {qvel.shape}"
            )
        observation = self.core.observations[group]
        rows = int(np.prod(lead))
        if "goal" in observation.slices:
            if goal is None:
                raise ValueError(
                    f"this observation includes a goal of size {observation.goal_dim}; pass goal="
                )
            goal = np.broadcast_to(np.asarray(goal, dtype=float), lead + (observation.goal_dim,)).reshape(
                rows, -1
            )
        extra = {
            key: np.asarray(value).reshape((rows,) + np.shape(value)[len(lead) :])
            for key, value in fields.items()
        }
        view = StateView(
            self.layout, self.robot, self.model, qpos.reshape(rows, -1), qvel.reshape(rows, -1), goal, **extra
        )
        return observation(view).reshape(lead + (observation.dim,))

    def set_training_progress(
        self,
        global_step: int | None = None,
        iteration: int | None = None,
        action_prior_weight: float | None = None,
    ) -> None:
        """Where training stands, for curricula and decaying schedules (hooks and control laws read it)."""
        self.core.progress.update(global_step, iteration, action_prior_weight)

    def foot_contacts(self) -> np.ndarray:
        """Whether each foot geom (spec order) touches something, from the current contacts."""
        n = self.data.ncon
        touching = np.concatenate([self.data.contact.geom1[:n], self.data.contact.geom2[:n]])
        return np.isin(self._foot_geom_ids, touching)

    @property
    def model(self) -> mujoco.MjModel:
        return self.core.models[0]

    @property
    def data(self) -> mujoco.MjData:
        return self.core.datas[0]

    @property
    def goal(self) -> np.ndarray:
        return self.core.goal[0].copy()

    @property
    def base_height(self) -> float:
        return float(self.data.qpos[self.layout.base_pos[2]])

    def _single_world(self) -> None:
        if self.core.n_worlds != 1:
            raise RuntimeError(
                f"this env runs {self.core.n_worlds} worlds; step it through BatchedLocoEnv / core.step_all"
            )

    def _state_from_vector(self, vector: np.ndarray) -> InitialState:
        nq, nv, ng = self.layout.nq, self.layout.nv, self.goal_space.dim
        if vector.shape not in ((nq + nv,), (nq + nv + ng,)):
            raise ValueError(
                f"a reset state vector must be [qpos, qvel] ({nq + nv}) or [qpos, qvel, goal] "
                f"({nq + nv + ng}), got shape {vector.shape}"
            )
        goal = vector[nq + nv :] if vector.shape[0] > nq + nv else None
        return InitialState(vector[:nq].copy(), vector[nq : nq + nv].copy(), goal)


def _item(value: np.ndarray):
    """World 0's entry: a Python scalar for scalar entries, an array for vector ones."""
    return value.item(0) if value.ndim == 1 else value[0]

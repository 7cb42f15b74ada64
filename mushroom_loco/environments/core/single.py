"""``LocoEnv``: mushroom-rl's single-env face of one world of ``LocoWorlds``.

What varies between studies (control mode, goal, absorbing check, reward groups, initial state,
observation groups, hooks) is a piece of the ``WorldPieces`` the env is built from; a robot task
(``tasks/``) is a subclass whose ``pieces`` classmethod returns them for its options.
``LocoEnv.make(name, **options)`` builds a registered task; ``BatchedLocoEnv`` is the N-world face
of the same pieces.
"""

from __future__ import annotations

import mujoco
import numpy as np
from mushroom_rl.core import Environment, MDPInfo
from mushroom_rl.utils.spaces import Box

from mushroom_loco.environments.core.registry import ENVIRONMENTS, UnknownEnvironmentError, parse_env_name
from mushroom_loco.environments.core.rendering import OffscreenRenderer
from mushroom_loco.environments.core.worlds import ActionError, LocoWorlds, WorldPieces
from mushroom_loco.environments.mdp.initial_state import InitialState

__all__ = ["ActionError", "LocoEnv", "WorldsFace", "mdp_info_of"]


def mdp_info_of(pieces: WorldPieces, observation) -> MDPInfo:
    """mushroom-rl's ``MDPInfo`` of the pieces: unbounded observations but the goal's entries (its
    bounds times the group's scale for it), actions within what the control mode accepts."""
    obs_low = np.full(observation.dim, -np.inf)
    obs_high = np.full(observation.dim, np.inf)
    if "goal" in observation.slices:
        scale = observation.scales.get("goal", 1.0)
        ends = np.stack([np.asarray(pieces.goal.low) * scale, np.asarray(pieces.goal.high) * scale])
        obs_low[observation.slices["goal"]] = ends.min(axis=0)
        obs_high[observation.slices["goal"]] = ends.max(axis=0)
    bound = getattr(pieces.control, "action_clip", 1.0)
    n_joints = pieces.robot.n_joints
    return MDPInfo(
        Box(obs_low, obs_high),
        Box(-bound * np.ones(n_joints), bound * np.ones(n_joints)),
        pieces.gamma,
        pieces.horizon,
        dt=pieces.timestep * pieces.n_substeps,
    )


class WorldsFace:
    """What both faces of ``LocoWorlds`` (``self.core``) share: observations of given states, the
    training progress, and attribute access to the task's named parts (``WorldPieces.task_parts``:
    ``env.reference``, ``env.tracking``, ``env.wrist_forces``, ``env.task``)."""

    core: LocoWorlds

    def obs_from_state(
        self,
        qpos: np.ndarray,
        qvel: np.ndarray,
        goal: np.ndarray | None = None,
        group: str = "policy",
        **fields: np.ndarray,
    ) -> np.ndarray:
        """Observation(s) of states, batched over leading dims (``LocoWorlds.obs_from_state``)."""
        return self.core.obs_from_state(qpos, qvel, goal, group, **fields)

    def set_training_progress(
        self,
        global_step: int | None = None,
        iteration: int | None = None,
        action_prior_weight: float | None = None,
    ) -> None:
        """Where training stands, for curricula and decaying schedules (hooks and control laws read it)."""
        self.core.progress.update(global_step, iteration, action_prior_weight)

    def __getattr__(self, name: str):
        if name.startswith("_") or name == "core":  # unpickling: not set yet
            raise AttributeError(name)
        parts = self.core.pieces.task_parts
        if name in parts:
            return parts[name]
        raise AttributeError(f"{type(self).__name__!r} has no attribute {name!r}")


class LocoEnv(WorldsFace, Environment):
    """A legged robot in MuJoCo with mushroom-rl semantics: one world of ``LocoWorlds``.

    Args:
        pieces (WorldPieces): robot, MDP terms, hooks, clocks (a task's ``pieces(...)``);
        seed (int, None): seed of the world's random generator;
        backend (str, "mujoco"), device (str, None): the physics engine (``LocoWorlds``).

    Subclasses are the registered robot tasks: ``UnitreeA1(task, control, seed=..., **options)``
    builds ``UnitreeA1.pieces(task, control, **options)``.
    """

    def __init__(
        self,
        pieces: WorldPieces,
        *,
        seed: int | None = None,
        backend: str = "mujoco",
        device: str | None = None,
    ) -> None:
        if not isinstance(pieces, WorldPieces):
            raise TypeError(f"LocoEnv is built from WorldPieces (a task's pieces(...)), got {pieces!r}")
        self.core = LocoWorlds(pieces, n_worlds=1, seed=seed, n_threads=1, backend=backend, device=device)
        self.robot, self.control, self.goal_space = pieces.robot, pieces.control, pieces.goal
        self.reward_fn = self.core.reward
        self.layout, self.observation = self.core.layout, self.core.observation
        self.observations = self.core.observations  # every group, the policy's included
        self.fall_check, self.initial_state = self.core.fall_check, self.core.initial_state
        self._trunk_id = self.core.model.body(pieces.robot.base_body).id
        self._foot_geom_ids = np.array([self.core.model.geom(name).id for name in pieces.robot.foot_geoms])
        self._renderer: OffscreenRenderer | None = None
        super().__init__(mdp_info_of(pieces, self.observation))

    # tasks ---------------------------------------------------------------------------------------
    @classmethod
    def pieces(cls, **options) -> WorldPieces:
        """The task's pieces for its options (robot tasks override this)."""
        raise TypeError(f"{cls.__name__} is no registered task; build LocoEnv(WorldPieces(...))")

    @classmethod
    def name_options(cls, *parts: str) -> dict:
        """The keyword options a registered name's parts stand for, e.g. ("straight", "torque") →
        {"task": "straight", "control": "torque"} (robot tasks override this)."""
        raise UnknownEnvironmentError(f"{cls.__name__} is no registered task")

    @classmethod
    def generate(cls, *parts: str, **options) -> LocoEnv:
        """mushroom-rl's constructor by name parts: ``UnitreeA1.generate("8dir", "position")``."""
        if "n_worlds" in options:
            raise TypeError("LocoEnv is one world; use BatchedLocoEnv(name, n_worlds) for N worlds")
        return cls(**cls.name_options(*parts), **options)

    # mushroom-rl interface -------------------------------------------------------------------
    @classmethod
    def make(cls, env_name: str, *args, **kwargs) -> LocoEnv:
        """Build a registered env from a dotted name such as ``"UnitreeA1.straight.torque"``."""
        env_cls, parts = parse_env_name(env_name)
        return ENVIRONMENTS.get(env_cls).generate(*parts, *args, **kwargs)

    def seed(self, seed: int | None) -> None:
        self.core.seed(seed)

    def reset(self, state=None) -> np.ndarray:
        """Start an episode from ``state`` (an ``InitialState``, or a vector [qpos, qvel(, goal)]),
        or from a draw of the initial-state distribution when ``state`` is None."""
        if state is not None and not isinstance(state, InitialState):
            state = self._state_from_vector(np.asarray(state, dtype=float))
        return self.core.reset(states=[state])[0][0]

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, dict]:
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

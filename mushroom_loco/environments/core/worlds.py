"""``LocoWorlds``: the one implementation of reset and step, for N worlds on (N, ...) arrays.

``LocoEnv`` is its N = 1 face (mushroom-rl's single-env semantics) and ``BatchedLocoEnv`` its
N-world face; both are built from a task's ``WorldPieces``. ``reset(mask, states)`` and
``step(actions, mask)`` take the same ``mask`` and return every observation group (the policy's
as the observation, the others in ``info["obs_<group>"]``). Everything a world
carries between steps is explicit per-world state here: episode step, goal, the last two
actions, phase, per-term episode sums, its own random generator and, when a randomizer asks
for it, its own ``MjModel``.

A step of the worlds in ``mask``: actions are checked and recorded; the control mode sets
``ctrl`` once (actuator path) or computes torques before each physics substep (``per_substep``);
physics runs on ``n_threads`` threads (``mj_step`` releases the GIL); each world's episode step
advances; ``after_step`` hooks run; the fall check (and any further ``terminations``), reward
terms and groups are evaluated on a ``StateView``; ``on_interval`` hooks fire in each world whose
own episode clock reaches their interval; then the observation groups are computed.
"""

from __future__ import annotations

import copy
import warnings
from collections import deque
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import MISSING, dataclass, field, fields, replace

import mujoco
import numpy as np

from mushroom_loco.environments.core.model import build_model
from mushroom_loco.environments.core.pybullet_physics import PyBulletPhysics
from mushroom_loco.environments.core.warp_physics import WarpBackendError, WarpPhysics
from mushroom_loco.environments.mdp.control import ControlMode
from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal
from mushroom_loco.environments.mdp.hooks import Hook, TrainingProgress
from mushroom_loco.environments.mdp.initial_state import DefaultPose, InitialState
from mushroom_loco.environments.mdp.observation import DEFAULT_PARTS, Observation, observation_sizes
from mushroom_loco.environments.mdp.rewards import Reward, RewardContext, velocity_tracking_metric
from mushroom_loco.environments.mdp.termination import FallCheck, FallLimits
from mushroom_loco.kinematics.layout import StateLayout, as_index
from mushroom_loco.kinematics.view import LayoutSlices, StateView
from mushroom_loco.robots import RobotSpec
from mushroom_loco.utils.memory import check_fits, world_bytes


def _model_arrays(model: mujoco.MjModel) -> tuple[str, ...]:
    return tuple(
        name
        for name in dir(model)
        if not name.startswith("_") and isinstance(getattr(model, name), np.ndarray)
    )


def _model_changes(base: mujoco.MjModel, model: mujoco.MjModel) -> dict[str, np.ndarray]:
    """The array fields of ``model`` that differ from ``base`` (a randomized world's model)."""
    return {
        name: getattr(model, name).copy()
        for name in _model_arrays(base)
        if not np.array_equal(getattr(model, name), getattr(base, name))
    }


BACKENDS = ("mujoco", "warp", "pybullet")
ACTION_BOUND = 1e3  # |action| beyond this is clipped: torque/position modes clip at 1, PD at 100 at most
IN_USE = "these WorldPieces already run an env; build fresh ones for each env (pieces_of)"


class ActionError(ValueError):
    """An action of the wrong shape or with NaN/inf entries."""


@dataclass(kw_only=True)
class WorldPieces:
    """Everything a task composes its worlds from, by keyword: the robot, swappable MDP terms, and
    the clocks. A task's ``pieces`` classmethod returns one; both faces (``LocoEnv``,
    ``BatchedLocoEnv``) and ``LocoWorlds`` are built from it.

    ``observations`` maps group names to term names; "policy" is the observation the env
    returns, other groups (e.g. "critic", "discriminator") come in ``info["obs_<group>"]``.
    ``task_parts`` names what callers look up on a built env (the task's name, its reference or
    tracking hook, wrist forces): the faces hand them out as attributes (``env.reference``).
    Pieces run one env: hooks, control modes and rewards keep per-world state, so each env gets
    pieces of its own (``pieces_of(name)`` builds fresh ones).
    """

    robot: RobotSpec
    control: ControlMode
    goal: DirectionSpeedGoal
    fall_limits: FallLimits
    initial_state: object | None = None
    reward: Reward | None = None
    observations: dict[str, tuple[str, ...]] = field(default_factory=lambda: {"policy": DEFAULT_PARTS})
    observation_noise: dict[str, dict[str, float]] = field(default_factory=dict)
    observation_scales: dict[str, dict[str, float]] = field(default_factory=dict)
    hooks: tuple[Hook, ...] = ()
    contact_model: str = "fast"
    fall_contact_bodies: tuple[str, ...] = ()  # a contact of these bodies with the floor is a fall
    # absorbing conditions besides the fall, each (N,) bool of the step's view (e.g. a pose error)
    terminations: tuple[Callable[[StateView], np.ndarray], ...] = ()
    timestep: float = 0.001  # physics step in s
    n_substeps: int = 10  # physics steps per control step
    horizon: int = 1000  # control steps until a time-out
    gamma: float = 0.99
    terrain: object | None = None  # a ``terrain.Terrain`` replacing the floor plane (None: flat)
    friction: float | None = None  # sliding friction of every geom, so of every contact (None: the MJCF's)
    task_parts: dict[str, object] = field(default_factory=dict)

    def claim(self) -> None:
        """Mark these pieces as running an env; a second claim (or changing claimed pieces) is a
        ValueError, since hooks, control modes and rewards keep that env's per-world state."""
        if getattr(self, "_in_use", False):
            raise ValueError(
                "these WorldPieces already run an env; build fresh ones for each env (pieces_of)"
            )
        self._in_use = True

    def with_options(self, **options) -> WorldPieces:
        """These pieces changed by a caller's options: ``hooks`` run after the task's own,
        ``observation_groups`` join (or replace) groups, ``observation_parts`` replaces the policy
        group, any other field is replaced. An unknown option is a TypeError naming the valid ones."""
        if getattr(self, "_in_use", False):
            raise ValueError(
                "these WorldPieces already run an env; build fresh ones for each env (pieces_of)"
            )
        if not options:
            return self
        changes = dict(options)
        valid = {f.name for f in fields(self)} - {"task_parts"}
        valid |= {"observation_parts", "observation_groups"}
        unknown = sorted(set(changes) - valid)
        if unknown:
            raise TypeError(f"unknown env options {unknown}; expected some of {sorted(valid)}")
        observations = dict(changes.pop("observations", self.observations))
        if "observation_parts" in changes:
            observations["policy"] = tuple(changes.pop("observation_parts"))
        observations.update({k: tuple(v) for k, v in (changes.pop("observation_groups", None) or {}).items()})
        changes["observations"] = observations
        changes["hooks"] = (*self.hooks, *tuple(changes.pop("hooks", ())))
        for name in ("observation_noise", "observation_scales"):
            if changes.get(name) is None:
                changes.pop(name, None)
        for name in ("fall_contact_bodies", "terminations"):
            if name in changes:
                changes[name] = tuple(changes[name])
        return replace(self, **changes)

    def __setstate__(self, state: dict) -> None:
        """Pieces pickled before 0.2 lack the clocks and ``task_parts``: their defaults (the worlds
        that hold them put their own clocks back, ``LocoWorlds.__setstate__``)."""
        for f in fields(self):
            if f.name not in state:
                state[f.name] = f.default_factory() if f.default_factory is not MISSING else f.default
        self.__dict__.update(state)


class LocoWorlds:
    """N worlds of one robot task.

    Args:
        pieces (WorldPieces): robot, MDP terms, hooks, contact model and clocks;
        n_worlds (int, 1): N;
        seed (int, None): world i draws from ``np.random.default_rng(seed + i)``;
        n_threads (int, 2): threads stepping physics (worlds are dealt round-robin to them);
        backend (str, "mujoco"): "mujoco" (C MuJoCo, ``mj_step`` per world on threads), "warp"
            (MuJoCo Warp, all worlds at once; ``warp_physics.WarpPhysics``) or "pybullet" (Bullet,
            the sim-to-sim check's second engine; ``pybullet_physics.PyBulletPhysics``);
        device (str, None): the warp backend's device ("cuda", "cpu"; None: CUDA if there is one).
    """

    def __init__(
        self,
        pieces: WorldPieces,
        n_worlds: int = 1,
        seed: int | None = None,
        n_threads: int = 2,
        backend: str = "mujoco",
        device: str | None = None,
    ) -> None:
        if backend not in BACKENDS:
            raise ValueError(f"unknown physics backend {backend!r}; expected one of {BACKENDS}")
        if device is not None and backend != "warp":
            raise ValueError(f"device={device!r} is an option of the warp backend, not of {backend!r}")
        timestep, n_substeps, horizon = pieces.timestep, pieces.n_substeps, pieces.horizon
        if n_substeps < 1 or not timestep > 0:
            raise ValueError(f"need n_substeps >= 1 and timestep > 0, got {n_substeps}, {timestep}")
        if n_worlds < 1 or n_threads < 1:
            raise ValueError(f"need n_worlds >= 1 and n_threads >= 1, got {n_worlds} and {n_threads}")
        if "policy" not in pieces.observations:
            raise ValueError(f"observation groups need a 'policy' group, got {list(pieces.observations)}")
        pieces.claim()
        self.pieces = pieces
        self.backend, self.device = backend, device
        self._engine: WarpPhysics | PyBulletPhysics | None = None  # physics outside C MuJoCo
        self.robot, self.control, self.goal_space = pieces.robot, pieces.control, pieces.goal
        self.reward = pieces.reward if pieces.reward is not None else Reward()
        self.hooks = tuple(pieces.hooks)
        self.n_worlds, self.n_substeps, self.horizon = n_worlds, n_substeps, horizon
        self.dt = timestep * n_substeps
        self.progress = TrainingProgress()

        self.terrain = getattr(pieces, "terrain", None)
        self.model = build_model(
            self.robot,
            self.control,
            timestep,
            pieces.contact_model,
            self.terrain,
            getattr(pieces, "friction", None),
        )
        check_fits("worlds", n_worlds, world_bytes(self.model), name="n_worlds (an experiment's n_envs)")
        self.models = [self.model] * n_worlds
        self.datas = [mujoco.MjData(self.model) for _ in range(n_worlds)]
        self.layout = StateLayout.from_model(self.model, self.robot)
        self._idx = LayoutSlices.of(self.layout)
        self.fall_check = FallCheck(self.layout, pieces.fall_limits)
        self.initial_state = pieces.initial_state or DefaultPose(self.robot.default_qpos, self.model.nv)
        sizes = observation_sizes(self.robot, self.goal_space.dim)
        for hook in self.hooks:  # e.g. the number of reference frames a tracking hook publishes
            sizes = replace(sizes, **hook.observation_sizes())
        self.observations = {
            group: Observation(
                sizes, tuple(parts), pieces.observation_noise.get(group), pieces.observation_scales.get(group)
            )
            for group, parts in pieces.observations.items()
        }
        unknown = (set(pieces.observation_noise) | set(pieces.observation_scales)) - set(self.observations)
        if unknown:
            raise ValueError(f"observation noise or scales for unknown groups {sorted(unknown)}")
        self.observation = self.observations["policy"]

        n, n_act = n_worlds, self.robot.n_joints
        self.qpos = np.zeros((n, self.model.nq))
        self.qvel = np.zeros((n, self.model.nv))
        self.goal = np.tile(self.goal_space.goals[0], (n, 1))
        self.target_velocity = self.goal_space.target_velocity(self.goal)
        self.action = np.zeros((n, n_act))
        self.previous_action = np.zeros((n, n_act))
        self.episode_step = np.zeros(n, dtype=int)
        self.phase = np.zeros(n)
        self.episode_sums = {name: np.zeros(n) for name in self.reward.weights}
        # weighted per-term sums of episodes that ended in a fall or a time-out, oldest first
        self.finished_episodes: deque[dict[str, float]] = deque(maxlen=10_000)
        self.rngs = [np.random.default_rng(None if seed is None else seed + i) for i in range(n)]
        self._ctrl = np.zeros((n, self.model.nu))
        self._action_shape = (n_act,)
        self._base_vel_xy = as_index(self.layout.base_lin_vel[:2])
        self._z = int(self.layout.base_pos[2])
        self._all_ids = np.arange(n)
        self._all_active = np.ones(n, dtype=bool)
        self._interval_steps = [self._steps_of(hook.interval) for hook in self.hooks]
        self._heading_goal = getattr(self.goal_space, "frame", "world") == "heading"
        self._has_prior = hasattr(self.control, "prior_weight")
        self._fall_geoms = self._geoms_of(pieces.fall_contact_bodies) if pieces.fall_contact_bodies else None
        self._floor = self.model.geom("floor").id if self._fall_geoms is not None else -1
        self._view: StateView | None = None
        self.terminations = tuple(pieces.terminations)
        # what hooks publish for observation terms, rewards and terminations (by name, filled in bind)
        self.hook_state: dict[str, object] = {}
        if self.terrain is not None:  # heights above the ground (StateView.base_height), height scans
            self.hook_state["terrain"] = self.terrain

        self.control.bind(n)
        self.reward.bind(n, len(self.robot.foot_geoms))
        for hook in self.hooks:
            hook.bind(self)
        n_threads = min(n_threads, n)
        self._chunks = [np.arange(i, n, n_threads) for i in range(n_threads)]
        self._chunk_lists = [chunk.tolist() for chunk in self._chunks]  # cheaper to loop over
        # the calling thread steps the first chunk itself; the pool's threads step the others
        self._n_pool_threads = n_threads - 1
        self._pool = ThreadPoolExecutor(n_threads - 1) if n_threads > 1 else None
        self._engine = self._external_engine()

    # snapshots (exact resume) ------------------------------------------------------------------
    def __getstate__(self) -> dict:
        """Everything the worlds carry, compactly, so that a pickled env continues bit for bit:
        each world's MuJoCo integration state (``mjSTATE_INTEGRATION``: time, qpos, qvel, act,
        warm start, controls, applied forces, ...), each world's model as its differences from the
        shared one, and all per-world Python state (generators, goals, hooks); no thread pool."""
        state = self.__dict__.copy()
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        states = []
        for model, data in zip(self.models, self.datas):
            vector = np.empty(mujoco.mj_stateSize(model, spec))
            mujoco.mj_getState(model, data, vector, spec)
            states.append(vector)
        state["datas"] = states
        shared = self.models[0] is self.model
        state["models"] = None if shared else [_model_changes(self.model, m) for m in self.models]
        state["_pool"] = None
        state["_view"] = None
        state["_engine"] = None  # rebuilt from the worlds' states on load
        return state

    def __setstate__(self, state: dict) -> None:
        state.setdefault("terminations", ())  # snapshots written before terminations and hook state
        state.setdefault("hook_state", {})
        state.setdefault("terrain", None)  # snapshots of before terrain: the plane
        self.__dict__.update(state)
        self._restore_clocks()
        if state["models"] is None:
            self.models = [self.model] * self.n_worlds
        else:
            self.models = []
            for changes in state["models"]:
                model = copy.copy(self.model)
                for name, value in changes.items():
                    getattr(model, name)[...] = value
                self.models.append(model)
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        self.datas = []
        for model, vector in zip(self.models, state["datas"]):
            data = mujoco.MjData(model)
            mujoco.mj_setState(model, data, vector, spec)
            mujoco.mj_forward(model, data)  # derived quantities; the next step recomputes them anyway
            self.datas.append(data)
        self._pool = ThreadPoolExecutor(self._n_pool_threads) if self._n_pool_threads > 0 else None
        self.backend, self.device = state.get("backend", "mujoco"), state.get("device")
        self.__dict__.pop("_warp", None)  # snapshots of the first warp slice
        self._engine = self._external_engine()

    def _external_engine(self) -> WarpPhysics | PyBulletPhysics | None:
        """The engine that steps the worlds when it is not C MuJoCo (the host ``MjData`` mirror it)."""
        if self.backend == "pybullet":
            return PyBulletPhysics(self.model, self.datas, self.robot)
        return self._warp_physics() if self.backend == "warp" else None

    def _warp_physics(self) -> WarpPhysics:
        if self.control.per_substep and not hasattr(self.control, "linear_law"):
            raise WarpBackendError(
                f"the {type(self.control).__name__} law runs in Python at every substep and is not the "
                "linear PD law the warp backend runs on the device; use an actuator control mode"
            )
        joints = (
            np.arange(self.model.nq)[self._idx.joint_pos],
            np.arange(self.model.nv)[self._idx.joint_vel],
        )
        return WarpPhysics(self.model, self.datas, self.device, joints)

    def _restore_clocks(self) -> None:
        """Snapshots of before 0.2 kept the clocks on the worlds only: put them on the pieces."""
        pieces = self.pieces
        pieces.timestep = float(self.model.opt.timestep)
        pieces.n_substeps, pieces.horizon = self.n_substeps, self.horizon

    # reset and step ----------------------------------------------------------------------------
    def reset(self, mask: np.ndarray | None = None, states: list | None = None) -> tuple[np.ndarray, dict]:
        """Start new episodes in the worlds of ``mask`` (all by default) from ``states`` (one
        ``InitialState`` or None per reset world) or from draws. Returns (policy observations (N, d)
        of all worlds, info with ``obs_<group>`` (N, d_g) of every other group), noise-free."""
        ids = np.arange(self.n_worlds) if mask is None else np.flatnonzero(mask)
        if states is not None and len(states) != len(ids):
            raise ValueError(f"got {len(states)} start states for {len(ids)} worlds to reset")
        given = np.zeros(len(ids), dtype=bool)
        for k, state in enumerate(states or ()):
            if state is not None:  # None: that world draws its start
                self._check_start_state(k, state)
                given[k] = True
        # hooks that place worlds (reference state initialization, terrain tiles) leave given states alone
        self.given_start = getattr(self, "given_start", np.zeros(self.n_worlds, dtype=bool))
        self.given_start[ids] = given
        self._zero_episode_sums(ids)
        for k, i in enumerate(ids):
            state = self.draw_episode_start(self.rngs[i], None if states is None else states[k])
            data = self.datas[i]
            mujoco.mj_resetData(self.models[i], data)
            data.qpos[:] = state.qpos
            data.qvel[:] = state.qvel
            mujoco.mj_forward(self.models[i], data)
            self.qpos[i], self.qvel[i], self.goal[i] = data.qpos, data.qvel, state.goal
        self.target_velocity[ids] = self.goal_space.target_velocity(self.goal[ids])
        self.action[ids] = 0.0
        self.previous_action[ids] = 0.0
        self.episode_step[ids] = 0
        self._ended = getattr(self, "_ended", np.zeros(self.n_worlds, dtype=bool))
        self._ended[ids] = False
        self.phase[ids] = 0.0
        self.reward.reset(ids)
        for hook in self.hooks:
            hook.on_reset(self, ids)
        if self._engine is not None:
            self._engine.load(self.datas, ids)
        view = self.view()
        info = {f"obs_{group}": obs(view) for group, obs in self.observations.items() if group != "policy"}
        return self.observation(view), info

    def step(self, actions: np.ndarray, mask: np.ndarray | None = None) -> tuple:
        """Step the worlds of ``mask`` (all by default) with ``actions`` (N, n_act).

        Returns (obs (N, d), reward (N,), absorbing (N,), info of (N, ...) arrays). ``absorbing``
        is a fall or one of the pieces' ``terminations`` (e.g. a pose error), never a time-out:
        ``info["timeout"]`` marks worlds whose episode reached the horizon. Rows of worlds outside
        ``mask`` repeat their state with absorbing and timeout False.
        """
        actions = self.check_action(actions)
        if actions.shape[0] != self.n_worlds:
            raise ActionError(
                f"expected actions of shape ({self.n_worlds}, {actions.shape[-1]}), got {actions.shape}"
            )
        return self.step_checked(actions, mask)

    def step_checked(self, actions: np.ndarray, mask: np.ndarray | None = None) -> tuple:
        """``step`` for actions already validated by ``check_action`` (the single env's path)."""
        if mask is None:  # all worlds: slices and cached index arrays, no fancy indexing
            active, ids, sel = self._all_active, self._all_ids, slice(None)
        else:
            active = np.asarray(mask, dtype=bool)
            ids = sel = np.flatnonzero(active)
        self.previous_action[sel] = self.action[sel]
        self.action[sel] = actions[sel]
        if self._has_prior:
            self.control.prior_weight = self.progress.action_prior_weight
        if self.control.per_substep:
            self.control.begin_step(actions[sel], sel)
        else:
            self._ctrl[:] = self.control.ctrl(actions)
            self.control.update_models(self.models, sel)
        self._run_physics(active if mask is not None else None)
        self.episode_step[sel] += 1
        for hook in self.hooks:
            hook.after_step(self, ids)

        view = self.view()
        absorbing = self.fall_check.check(view.base_height, view.rpy)
        if self._fall_geoms is not None:
            absorbing |= self._floor_contacts()
        for termination in self.terminations:
            absorbing |= termination(view)
        if mask is not None:
            absorbing &= active
        base_velocity = self.qvel[:, self._base_vel_xy]
        if self._heading_goal:  # commands in the yaw-aligned frame (velocity commands)
            base_velocity = view.to_heading(self.qvel[:, self._idx.lin_vel])[:, :2]
        info = {"tracking_reward": velocity_tracking_metric(self.target_velocity, base_velocity)}
        reward = np.zeros(self.n_worlds)
        if self.reward.weights:
            ctx = RewardContext(
                view, absorbing, base_velocity, self.target_velocity, self._torques(), self.dt, active
            )
            reward, groups, terms = self.reward(ctx)
            info.update({f"reward_{name}": value for name, value in terms.items()})
            info.update({f"reward_group_{name}": value for name, value in groups.items()})
            for name, value in terms.items():
                self.episode_sums[name][sel] += self.reward.weights[name] * value[sel]
        info["timeout"] = self.episode_step >= self.horizon
        if mask is not None:
            info["timeout"] &= active
        self._note_finished(active, absorbing | info["timeout"])
        if self.episode_sums:  # log the per-term sums of episodes that end here (fall or time-out)
            for i in np.flatnonzero(absorbing | info["timeout"]):
                self.finished_episodes.append({name: float(s[i]) for name, s in self.episode_sums.items()})

        for hook, every in zip(self.hooks, self._interval_steps):
            if every:
                due = ids[self.episode_step[ids] % every == 0]
                if len(due):
                    hook.on_interval(self, due)
        view = self.view() if self._view is None else view
        if getattr(self, "record_feet", False):  # set by evaluations that judge the gait
            info["foot_contacts"] = view.foot_contacts.copy()
            info["foot_heights"] = view.site_positions(self.robot.feet)[..., 2].copy()
        stepped = None if mask is None else active  # noise only for the worlds that stepped
        obs = self.observation(view, self.rngs, stepped)
        for group, observation in self.observations.items():
            if group != "policy":
                info[f"obs_{group}"] = observation(view, self.rngs, stepped)
        return obs, reward, absorbing, info

    def observe(self, group: str = "policy") -> np.ndarray:
        """(N, dim) of observation group ``group`` at the worlds' current states, noise-free."""
        if group not in self.observations:
            raise ValueError(f"no observation group {group!r}; the env has {sorted(self.observations)}")
        return self.observations[group](self.view())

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
        if group not in self.observations:
            raise ValueError(f"no observation group {group!r}; the env has {sorted(self.observations)}")
        observation = self.observations[group]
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

    # pieces and helpers ----------------------------------------------------------------------
    def _note_finished(self, active: np.ndarray, ended: np.ndarray) -> None:
        """Worlds stepped again after their episode ended (absorbing or time-out) without a reset: a
        ``RuntimeWarning`` once per env (Gymnasium's checker does the same), or a RuntimeError when
        ``on_finished_step`` is "raise"; "ignore" says nothing."""
        previous = getattr(self, "_ended", None)
        if previous is None:
            previous = self._ended = np.zeros(self.n_worlds, dtype=bool)
        stale = active & previous
        policy = getattr(self, "on_finished_step", "warn")
        if stale.any() and policy != "ignore":
            message = (
                f"worlds {np.flatnonzero(stale).tolist()} were stepped after their episode ended "
                "(absorbing or time-out) without a reset; their transitions continue a finished episode"
            )
            if policy == "raise":
                raise RuntimeError(message)
            if not getattr(self, "_warned_finished", False):
                warnings.warn(message, RuntimeWarning, stacklevel=3)
                self._warned_finished = True
        previous[active] = ended[active]

    def _check_start_state(self, k: int, state: InitialState) -> None:
        """A start state given to ``reset``: qpos (nq,) and qvel (nv,), finite, a unit-able quaternion."""
        qpos, qvel = np.asarray(state.qpos, dtype=float), np.asarray(state.qvel, dtype=float)
        if qpos.shape != (self.model.nq,) or qvel.shape != (self.model.nv,):
            raise ValueError(
                f"start state {k}: expected qpos ({self.model.nq},) and qvel ({self.model.nv},), "
                f"got {qpos.shape} and {qvel.shape}"
            )
        for name, values in (("qpos", qpos), ("qvel", qvel)):
            if not np.isfinite(values).all():
                raise ValueError(
                    f"start state {k}: {name}[{int(np.argwhere(~np.isfinite(values))[0, 0])}] is not finite"
                )
        if np.linalg.norm(qpos[self.layout.base_quat]) < 1e-9:
            raise ValueError(
                f"start state {k}: the base quaternion qpos{list(self.layout.base_quat)} is zero"
            )

    def draw_episode_start(self, rng: np.random.Generator, state: InitialState | None = None) -> InitialState:
        """``state`` or a draw of the initial-state distribution, with a goal (the state's own,
        else drawn from the goal space). All randomness comes from ``rng``."""
        if state is None:
            state = self.initial_state.sample(rng, self.layout)
        goal = np.asarray(state.goal, dtype=float) if state.goal is not None else self.goal_space.sample(rng)
        return InitialState(state.qpos, state.qvel, goal)

    def check_action(self, action: np.ndarray) -> np.ndarray:
        """The action as float array of the action shape (leading batch dims allowed), or ActionError;
        finite values beyond ±``ACTION_BOUND`` are clipped to it (no control mode uses more; a
        −1e308 would otherwise turn the last-action observation and the action-rate reward to inf)."""
        try:
            action = np.asarray(action, dtype=float)
        except (TypeError, ValueError) as err:
            raise ActionError(f"expected an action of numbers of shape {self._action_shape}: {err}") from None
        if action.shape[-1:] != self._action_shape or action.ndim > 2:
            raise ActionError(f"expected an action of shape {self._action_shape}, got {action.shape}")
        if not np.isfinite(action).all():
            bad = tuple(int(i) for i in np.argwhere(~np.isfinite(action))[0])
            raise ActionError(f"action has NaN or inf entries (first at index {bad}): {action}")
        if np.abs(action).max(initial=0.0) > ACTION_BOUND:
            action = np.clip(action, -ACTION_BOUND, ACTION_BOUND)
        return action

    def view(self) -> StateView:
        """The live ``StateView`` of all worlds (rebuilt after a step or a ``refresh``). Its
        kinematics use the base model: per-world parameters (masses, CoM, friction, gains) move no body."""
        self._view = StateView(
            self.layout,
            self.robot,
            self.model,
            self.qpos,
            self.qvel,
            self.goal,
            self.action,
            self.previous_action,
            self.phase,
            self.datas,
            idx=self._idx,
            hook_state=self.hook_state,
        )
        return self._view

    def refresh(self, ids: np.ndarray) -> None:
        """Re-read qpos/qvel of worlds ``ids`` after a hook edited their ``MjData``."""
        for i in ids:
            mujoco.mj_forward(self.models[i], self.datas[i])
            self.qpos[i], self.qvel[i] = self.datas[i].qpos, self.datas[i].qvel
        if self._engine is not None:
            self._engine.load(self.datas, ids)
        self._view = None

    def set_goal(self, ids: np.ndarray, goals: np.ndarray) -> None:
        """New goals / commands for worlds ``ids`` (e.g. resampled on an interval)."""
        self.goal[ids] = goals
        self.target_velocity[ids] = self.goal_space.target_velocity(self.goal[ids])
        self._view = None

    def own_models(self) -> None:
        """Give every world its own copy of the model (per-world masses, friction, gains)."""
        if self.models[0] is self.model:
            self.models = [copy.copy(self.model) for _ in range(self.n_worlds)]

    def seed(self, seed: int | None) -> None:
        self.rngs = [np.random.default_rng(None if seed is None else seed + i) for i in range(self.n_worlds)]

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None
        if isinstance(self._engine, PyBulletPhysics):
            self._engine.close()

    def _steps_of(self, interval: float | None) -> int:
        if interval is None:
            return 0
        steps = int(round(interval / self.dt))
        if steps < 1:
            raise ValueError(f"a hook interval of {interval} s is shorter than the control step {self.dt} s")
        return steps

    def _zero_episode_sums(self, ids: np.ndarray) -> None:
        for sums in self.episode_sums.values():
            sums[ids] = 0.0

    def _geoms_of(self, bodies: tuple[str, ...]) -> np.ndarray:
        """Boolean mask over geoms: those attached to ``bodies``."""
        ids = [self.model.body(name).id for name in bodies]
        return np.isin(self.model.geom_bodyid, ids)

    def _floor_contacts(self) -> np.ndarray:
        """(N,) whether a geom of the fall bodies touches the floor."""
        out = np.zeros(self.n_worlds, dtype=bool)
        floor, fall = self._floor, self._fall_geoms
        for i, data in enumerate(self.datas):
            n = data.ncon
            if n:
                g1, g2 = data.contact.geom1[:n], data.contact.geom2[:n]
                out[i] = bool((fall[g2] & (g1 == floor)).any() or (fall[g1] & (g2 == floor)).any())
        return out

    def _torques(self) -> np.ndarray:
        return np.array([data.actuator_force for data in self.datas])

    def _run_physics(self, active: np.ndarray | None) -> None:
        if self._engine is not None:
            law = self.control.linear_law() if self.control.per_substep else None
            self._engine.step(self.models, self.datas, self._ctrl, self.n_substeps, active, law)
            for i in range(self.n_worlds) if active is None else np.flatnonzero(active):
                self.qpos[i], self.qvel[i] = self.datas[i].qpos, self.datas[i].qvel
            return
        chunks = self._chunk_lists if active is None else [chunk[active[chunk]] for chunk in self._chunks]
        step = self._step_substep_law if self.control.per_substep else self._step_actuators
        others = [] if self._pool is None else [self._pool.submit(step, c) for c in chunks[1:] if len(c)]
        step(chunks[0])
        for future in others:
            future.result()

    def _step_actuators(self, ids: np.ndarray) -> None:
        n = self.n_substeps
        for i in ids:
            data = self.datas[i]
            data.ctrl[:] = self._ctrl[i]
            mujoco.mj_step(self.models[i], data, nstep=n)
            self.qpos[i] = data.qpos
            self.qvel[i] = data.qvel

    def _step_substep_law(self, ids: np.ndarray) -> None:
        if not len(ids):  # every world of this chunk masked out
            return
        datas = [self.datas[i] for i in ids]
        models = [self.models[i] for i in ids]
        joint_pos, joint_vel = self._idx.joint_pos, self._idx.joint_vel
        for _ in range(self.n_substeps):
            q = np.array([data.qpos[joint_pos] for data in datas])
            qd = np.array([data.qvel[joint_vel] for data in datas])
            time = np.array([data.time for data in datas])
            torques = self.control.substep_torques(ids, q, qd, time)
            for model, data, tau in zip(models, datas, torques):
                data.ctrl[:] = tau
                mujoco.mj_step(model, data)
        for i, data in zip(ids, datas):
            self.qpos[i] = data.qpos
            self.qvel[i] = data.qvel

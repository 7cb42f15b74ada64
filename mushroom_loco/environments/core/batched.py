"""``BatchedLocoEnv``: the N-world face of ``LocoWorlds``.

Observations, actions, rewards are (N, ...) arrays; physics is spread over threads (``mj_step``
releases the GIL). World i is seeded with ``seed + i`` and reproduces a single
``LocoEnv(seed=seed + i)`` driven with the same actions exactly (each world keeps its own
``MjData``, warm starts included): both faces run the same core code on the same pieces.

``reset(mask, states)`` and ``step(actions, mask)`` take one ``mask`` (None: every world) and both
return every observation group: the policy's as the observation, the others as
``info["obs_<group>"]``.
"""

from __future__ import annotations

import warnings

import numpy as np
from mushroom_rl.core import MDPInfo

from mushroom_loco.environments.core.registry import pieces_of
from mushroom_loco.environments.core.single import WorldsFace, mdp_info_of
from mushroom_loco.environments.core.worlds import LocoWorlds, WorldPieces
from mushroom_loco.environments.mdp.initial_state import InitialState


class BatchedLocoEnv(WorldsFace):
    """N worlds of a registered env, e.g. ``BatchedLocoEnv("UnitreeA1.straight.torque", 32)``.

    Args:
        env (str | WorldPieces): registry name (``mushroom-loco envs``) or the pieces themselves;
        n_worlds (int): number of worlds N;
        seed (int, 0): world i draws from ``np.random.default_rng(seed + i)``;
        n_threads (int, 2): threads stepping physics (worlds are split into that many chunks);
        backend (str, "mujoco"): "mujoco" or "warp" (MuJoCo Warp, ``core.warp_physics``);
        device (str, None): the warp backend's device ("cuda", "cpu"; None: CUDA if there is one);
        **options: the task's options and ``WorldPieces`` fields (dataset, reward, horizon,
            hooks, ...), as ``LocoEnv.make`` takes them.

    The task's named parts are attributes as on ``LocoEnv`` (``env.reference``, ``env.tracking``).
    """

    def __init__(
        self,
        env: str | WorldPieces,
        n_worlds: int | None = None,
        seed: int = 0,
        n_threads: int = 2,
        *,
        backend: str = "mujoco",
        device: str | None = None,
        n_envs: int | None = None,
        **options,
    ) -> None:
        if n_envs is not None:  # the keyword of before 0.2
            if n_worlds is not None:
                raise TypeError("pass n_worlds (or the old name n_envs), not both")
            warnings.warn("BatchedLocoEnv(n_envs=...) is now n_worlds=...", DeprecationWarning, stacklevel=2)
            n_worlds = n_envs
        if isinstance(n_worlds, bool) or not isinstance(n_worlds, int | np.integer) or n_worlds < 1:
            raise ValueError(f"need n_worlds a whole number >= 1, got {n_worlds!r}")
        if n_threads < 1:
            raise ValueError(f"need n_threads >= 1, got {n_threads}")
        if isinstance(env, WorldPieces):
            pieces = env.with_options(**options)
        else:
            pieces = pieces_of(env, **options)
        self.core = LocoWorlds(
            pieces, n_worlds, seed=seed, n_threads=n_threads, backend=backend, device=device
        )
        self.n_worlds = int(n_worlds)
        self.robot, self.control, self.goal_space = pieces.robot, pieces.control, pieces.goal
        self.layout, self.observations = self.core.layout, self.core.observations
        self.observation = self.core.observation  # the policy group
        self.info: MDPInfo = mdp_info_of(pieces, self.core.observation)

    def __setstate__(self, state: dict) -> None:
        """Batched envs pickled before 0.2 wrapped an N-world ``LocoEnv`` (``env``): take its
        pieces of the face and its task's attributes as the task parts."""
        if "env" in state:
            inner = state.pop("env")
            state["n_worlds"] = state.pop("n_envs")
            core = state["core"]
            for name in ("robot", "control", "goal_space", "layout"):
                state[name] = getattr(inner, name)
            state["observations"], state["observation"] = core.observations, core.observation
            old_parts = ("task", "reference", "tracking", "tracks", "wrist_forces")
            core.pieces.task_parts = {k: v for k, v in vars(inner).items() if k in old_parts}
        self.__dict__.update(state)

    @property
    def n_envs(self) -> int:
        """N under mushroom-rl's name for it (``VectorizedEnvironment``)."""
        return self.n_worlds

    @property
    def dt(self) -> float:
        """Control step in s."""
        return self.core.dt

    @property
    def qpos(self) -> np.ndarray:
        return self.core.qpos

    @property
    def qvel(self) -> np.ndarray:
        return self.core.qvel

    @property
    def goals(self) -> np.ndarray:
        return self.core.goal

    def seed(self, seed: int) -> None:
        self.core.seed(seed)

    def reset(
        self, mask: np.ndarray | None = None, states: list[InitialState] | None = None
    ) -> tuple[np.ndarray, dict]:
        """Start new episodes in the worlds of ``mask`` (all by default), from ``states`` (one per
        reset world, None: drawn). Returns (policy observations (N, d), info with ``obs_<group>``
        of every other group), rows of all worlds."""
        return self.core.reset(mask, states)

    def step(self, actions: np.ndarray, mask: np.ndarray | None = None) -> tuple:
        """Step the worlds of ``mask`` (all by default) with ``actions`` (N, act_dim).

        Returns (obs (N, obs_dim), reward (N,), absorbing (N,), info of (N, ...) arrays with
        ``obs_<group>``, ``timeout``, reward terms); rows of worlds outside ``mask`` repeat their
        current state and carry absorbing=False.
        """
        return self.core.step(actions, mask)

    def observe(self, group: str = "policy") -> np.ndarray:
        """(N, dim) of observation group ``group`` at the worlds' current states, noise-free."""
        return self.core.observe(group)

    def close(self) -> None:
        self.core.close()

"""N worlds of one ``LocoEnv`` stepped together: observations, actions, rewards as (N, ...)
arrays, physics spread over threads (``mj_step`` releases the GIL), per-world seeds and resets.

The env logic is the template env's own: its control mode, observation, fall check, reward and
episode-start draw run on arrays of states. World i is seeded with ``seed + i`` and reproduces a
single ``LocoEnv(seed=seed + i)`` driven with the same actions exactly (each world keeps its own
``MjData``, warm starts included).
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import mujoco
import numpy as np

from mushroom_loco.environments.base import LocoEnv
from mushroom_loco.environments.initial_state import InitialState


class BatchedLocoEnv:
    """Batched form of a registered env, e.g. ``BatchedLocoEnv("UnitreeA1.straight.torque", 32)``.

    Args:
        env_name (str): registry name passed to ``LocoEnv.make``;
        n_envs (int): number of worlds N;
        seed (int, 0): world i draws from ``np.random.default_rng(seed + i)``;
        n_threads (int, 2): threads stepping physics (worlds are split into that many chunks);
        **env_kwargs: passed to ``LocoEnv.make`` (dataset, reward, horizon, ...).
    """

    def __init__(self, env_name: str, n_envs: int, seed: int = 0, n_threads: int = 2, **env_kwargs) -> None:
        if n_envs < 1 or n_threads < 1:
            raise ValueError(f"need n_envs >= 1 and n_threads >= 1, got {n_envs} and {n_threads}")
        self.env = LocoEnv.make(env_name, seed=seed, **env_kwargs)
        self.n_envs = n_envs
        self.info = self.env.info
        model = self.env.model
        self._model = model
        self._datas = [mujoco.MjData(model) for _ in range(n_envs)]
        self._rngs = [np.random.default_rng(seed + i) for i in range(n_envs)]
        self._n_substeps = int(round(self.info.dt / model.opt.timestep))
        self.qpos = np.zeros((n_envs, model.nq))
        self.qvel = np.zeros((n_envs, model.nv))
        self.goals = np.zeros((n_envs, self.env.goal_space.dim))
        self.target_velocity = np.zeros((n_envs, 2))
        self._ctrl = np.zeros((n_envs, model.nu))
        n_threads = min(n_threads, n_envs)
        self._chunks = [np.arange(i, n_envs, n_threads) for i in range(n_threads)]
        # the calling thread steps the first chunk itself; the pool's threads step the others
        self._pool = ThreadPoolExecutor(n_threads - 1) if n_threads > 1 else None

    def seed(self, seed: int) -> None:
        self._rngs = [np.random.default_rng(seed + i) for i in range(self.n_envs)]

    def reset(self, mask: np.ndarray | None = None, states: list[InitialState] | None = None) -> np.ndarray:
        """Start new episodes in the worlds of ``mask`` (all by default); returns all observations."""
        worlds = np.arange(self.n_envs) if mask is None else np.flatnonzero(mask)
        for k, i in enumerate(worlds):
            state = self.env.draw_episode_start(self._rngs[i], None if states is None else states[k])
            data = self._datas[i]
            mujoco.mj_resetData(self._model, data)
            data.qpos[:] = state.qpos
            data.qvel[:] = state.qvel
            mujoco.mj_forward(self._model, data)
            self.qpos[i], self.qvel[i], self.goals[i] = data.qpos, data.qvel, state.goal
        self.target_velocity[worlds] = self.env.goal_space.target_velocity(self.goals[worlds])
        return self.env.observation(self.qpos, self.qvel, self.goals)

    def step(self, actions: np.ndarray, mask: np.ndarray | None = None) -> tuple:
        """Step the worlds of ``mask`` (all by default) with ``actions`` (N, act_dim).

        Returns (obs (N, obs_dim), reward (N,), absorbing (N,), info of (N,) arrays); rows of
        worlds outside ``mask`` repeat their current state and carry absorbing=False.
        """
        actions = self.env.check_action(actions)
        if actions.shape[0] != self.n_envs:
            raise ValueError(
                f"expected actions of shape ({self.n_envs}, {actions.shape[-1]}), got {actions.shape}"
            )
        self._ctrl[:] = self.env.control.ctrl(actions)
        active = np.ones(self.n_envs, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        chunks = [chunk[active[chunk]] for chunk in self._chunks]
        others = [] if self._pool is None else [self._pool.submit(self._step_worlds, c) for c in chunks[1:]]
        self._step_worlds(chunks[0])
        for future in others:
            future.result()
        obs, reward, absorbing, info = self.env.outcome(
            self.qpos, self.qvel, actions, self.goals, self.target_velocity
        )
        return obs, reward, absorbing & active, info

    def _step_worlds(self, worlds: np.ndarray) -> None:
        model, n = self._model, self._n_substeps
        for i in worlds:
            data = self._datas[i]
            data.ctrl[:] = self._ctrl[i]
            mujoco.mj_step(model, data, nstep=n)
            self.qpos[i] = data.qpos
            self.qvel[i] = data.qvel

    def world_data(self, i: int) -> mujoco.MjData:
        """The MjData of world i (for rendering or contact queries)."""
        return self._datas[i]

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None

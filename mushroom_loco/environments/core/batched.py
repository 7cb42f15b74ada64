"""N worlds of one registered env stepped together: the N-world face of ``LocoWorlds``.

Observations, actions, rewards are (N, ...) arrays; physics is spread over threads (``mj_step``
releases the GIL). World i is seeded with ``seed + i`` and reproduces a single
``LocoEnv(seed=seed + i)`` driven with the same actions exactly (each world keeps its own
``MjData``, warm starts included): both run the same core code.

Names follow mushroom-rl 2.0's ``VectorizedEnvironment`` (``reset_all`` / ``step_all`` with
masks) so that a later migration is cheap; ``reset`` / ``step`` are kept for ``VectorCore``.
"""

from __future__ import annotations

import mujoco
import numpy as np

from mushroom_loco.environments.core.single import LocoEnv
from mushroom_loco.environments.mdp.initial_state import InitialState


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
        self.env = LocoEnv.make(env_name, seed=seed, n_worlds=n_envs, n_threads=n_threads, **env_kwargs)
        self.core = self.env.core
        self.n_envs = n_envs
        self.info = self.env.info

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

    def reset_all(self, env_mask: np.ndarray | None = None, state: list[InitialState] | None = None):
        """mushroom-rl 2.0 style: (observations (N, d), episode info)."""
        return self.core.reset_all(env_mask, state), {}

    def step_all(self, env_mask: np.ndarray | None, action: np.ndarray) -> tuple:
        """mushroom-rl 2.0 style: (observations, rewards, absorbing, step info), (N, ...) each."""
        return self.core.step_all(action, env_mask)

    def reset(self, mask: np.ndarray | None = None, states: list[InitialState] | None = None) -> np.ndarray:
        """Start new episodes in the worlds of ``mask`` (all by default); returns all observations."""
        return self.core.reset_all(mask, states)

    def step(self, actions: np.ndarray, mask: np.ndarray | None = None) -> tuple:
        """Step the worlds of ``mask`` (all by default) with ``actions`` (N, act_dim).

        Returns (obs (N, obs_dim), reward (N,), absorbing (N,), info of (N,) arrays); rows of
        worlds outside ``mask`` repeat their current state and carry absorbing=False.
        """
        return self.core.step_all(actions, mask)

    def set_training_progress(
        self,
        global_step: int | None = None,
        iteration: int | None = None,
        action_prior_weight: float | None = None,
    ) -> None:
        self.env.set_training_progress(global_step, iteration, action_prior_weight)

    def observe(self, group: str = "policy") -> np.ndarray:
        """(N, dim) of observation group ``group`` at the worlds' current states, noise-free (what a
        learner needs right after a reset, e.g. a discriminator's first frame)."""
        if group not in self.core.observations:
            raise ValueError(f"no observation group {group!r}; the env has {sorted(self.core.observations)}")
        return self.core.observations[group](self.core.view())

    def world_data(self, i: int) -> mujoco.MjData:
        """The MjData of world i (for rendering or contact queries)."""
        return self.core.datas[i]

    def close(self) -> None:
        self.core.close()

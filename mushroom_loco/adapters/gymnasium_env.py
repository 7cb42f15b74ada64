"""Our environments behind Gymnasium's API, so that Gymnasium tools (checkers, wrappers,
Stable-Baselines3, CleanRL-style loops) run on them unchanged.

- ``LocoGymEnv``: one world (a ``LocoEnv``); ``terminated`` = absorbing (a fall), ``truncated`` =
  the horizon (``info["timeout"]``). ``reset(seed=s)`` reseeds the world, so it starts exactly
  as ``LocoEnv.make(name, seed=s)`` does.
- ``LocoVectorEnv``: N worlds (a ``BatchedLocoEnv``) with Gymnasium 1.x autoreset (NEXT_STEP by
  default, SAME_STEP or DISABLED on request); world i is seeded with ``seed + i``.
- ids ``mushroom_loco/<Class>-<task>-<control>-v0``: the registry name with dots as dashes.

Spaces are float64 ``Box``es (observations and actions), the dtype the envs compute in: no cast
per step, and values equal the native env's bit for bit. ``gymnasium.wrappers.DtypeObservation``
gives float32 observations where a learner wants them.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from mushroom_loco.environments import LocoEnv, UnknownEnvironmentError, environment_names
from mushroom_loco.environments.core.batched import BatchedLocoEnv

NAMESPACE = "mushroom_loco"
VERSION = 0
DTYPE = np.float64

__all__ = [
    "DTYPE",
    "NAMESPACE",
    "LocoGymEnv",
    "LocoVectorEnv",
    "env_id",
    "env_name",
    "register_envs",
    "registered_env_names",
]


# names and registration ------------------------------------------------------------------------
def registered_env_names() -> list[str]:
    """Every valid ``LocoEnv.make`` name (``mushroom_loco.environments.environment_names``)."""
    return environment_names()


def env_id(name: str) -> str:
    """Gymnasium id of a registry name: ``"UnitreeA1.straight.torque"`` →
    ``"mushroom_loco/UnitreeA1-straight-torque-v0"``."""
    parts = name.split(".")
    if not all(parts) or any("-" in part for part in parts):
        raise ValueError(f"a registry name has non-empty dot-separated parts without '-', got {name!r}")
    return f"{NAMESPACE}/{'-'.join(parts)}-v{VERSION}"


def env_name(gym_id: str) -> str:
    """Registry name of a Gymnasium id (the inverse of ``env_id``); unknown ids list the valid ones."""
    prefix, suffix = f"{NAMESPACE}/", f"-v{VERSION}"
    names = registered_env_names()
    if gym_id.startswith(prefix) and gym_id.endswith(suffix):
        name = gym_id[len(prefix) : -len(suffix)].replace("-", ".")
        if name in names:
            return name
    raise UnknownEnvironmentError(
        f"unknown mushroom_loco Gymnasium id {gym_id!r}; valid ids: {', '.join(map(env_id, names))}"
    )


def register_envs() -> list[str]:
    """Register every env name with Gymnasium (single and vector entry points); idempotent.

    No ``max_episode_steps``: the env truncates itself at its ``horizon`` (a kwarg of ``make``),
    which a ``TimeLimit`` fixed at registration would contradict."""
    ids = []
    for name in registered_env_names():
        gym_id = env_id(name)
        if gym_id not in gymnasium.registry:
            gymnasium.register(
                gym_id,
                entry_point=f"{__name__}:LocoGymEnv",
                vector_entry_point=f"{__name__}:LocoVectorEnv",
                kwargs={"env": name},
            )
        ids.append(gym_id)
    return ids


def gym_box(box: Any) -> gymnasium.spaces.Box:
    """A mushroom-rl ``Box`` as a float64 Gymnasium ``Box``."""
    return gymnasium.spaces.Box(
        np.asarray(box.low, dtype=DTYPE), np.asarray(box.high, dtype=DTYPE), dtype=DTYPE
    )


def observation_box(env: LocoEnv) -> gymnasium.spaces.Box:
    """The policy observation's space (the env's, goal bounds scaled as the observation scales them)."""
    return gym_box(env.info.observation_space)


# one world ---------------------------------------------------------------------------------------
class LocoGymEnv(gymnasium.Env):
    """A registered env (name + kwargs of ``LocoEnv.make``) or a one-world ``LocoEnv`` as a Gymnasium env.

    ``info`` is the env's own (``tracking_reward``, ``reward_<term>``, ``obs_<group>``, ``timeout``).
    ``reset(options={"state": s})`` starts from a state as ``LocoEnv.reset(s)``. The ``LocoEnv``
    stays reachable as ``env.unwrapped.loco_env`` (training progress, action prior weight).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 100}

    def __init__(self, env: str | LocoEnv, render_mode: str | None = None, **env_kwargs: Any) -> None:
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if isinstance(env, str):
            env = LocoEnv.make(env, **env_kwargs)
        elif env_kwargs:
            raise TypeError(f"keyword arguments {sorted(env_kwargs)} go with an env name, not a built env")
        if isinstance(env, BatchedLocoEnv):
            raise ValueError(f"the env runs {env.n_worlds} worlds; use LocoVectorEnv for N worlds")
        if not isinstance(env, LocoEnv):
            raise TypeError(f"expected a registry name or a LocoEnv, got {type(env).__name__}")
        self.loco_env = env
        self.render_mode = render_mode
        self.observation_space = observation_box(env)
        self.action_space = gym_box(env.info.action_space)
        self.metadata = {**self.metadata, "render_fps": round(1.0 / env.info.dt)}

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        if seed is not None:
            self.loco_env.seed(seed)
        return self.loco_env.reset((options or {}).get("state")), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        obs, reward, absorbing, info = self.loco_env.step(action)
        return obs, reward, absorbing, bool(info["timeout"]), info

    def render(self) -> np.ndarray | None:
        return self.loco_env.render() if self.render_mode == "rgb_array" else None

    def close(self) -> None:
        self.loco_env.stop()
        self.loco_env.core.close()


# N worlds ----------------------------------------------------------------------------------------
class LocoVectorEnv(VectorEnv):
    """N worlds of a registered env (or a ``BatchedLocoEnv``) as a Gymnasium 1.x vector env.

    Autoreset (``metadata["autoreset_mode"]``, see https://farama.org/Vector-Autoreset-Mode):
    - ``NEXT_STEP`` (default, what every Gymnasium vector wrapper accepts): the step after a world
      ends resets it, ignores its action and returns its first observation with reward 0 and
      terminated = truncated = False;
    - ``SAME_STEP``: a world that ends is reset in the same step; the observation is the new
      episode's, the last one is in ``info["final_obs"]`` (object array) and its info in
      ``info["final_info"]`` (masks ``_final_obs``, ``_final_info``);
    - ``DISABLED``: nothing resets itself; call ``reset(options={"reset_mask": mask})``.
    Info values are (N, ...) arrays with a ``_<key>`` mask of the worlds they belong to.
    A seed in ``reset`` reseeds world i with ``seed + i`` (or ``seed[i]`` for a list).
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        env: str | BatchedLocoEnv,
        num_envs: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        n_threads: int = 2,
        seed: int | None = None,
        render_mode: str | None = None,
        **env_kwargs: Any,
    ) -> None:
        if render_mode is not None:
            raise ValueError(f"LocoVectorEnv does not render (render_mode=None), got {render_mode!r}")
        if isinstance(env, str):
            if num_envs is None:
                raise TypeError("num_envs is needed with an env name")
            env = BatchedLocoEnv(env, num_envs, seed=seed, n_threads=n_threads, **env_kwargs)
        elif env_kwargs:
            raise TypeError(f"keyword arguments {sorted(env_kwargs)} go with an env name, not a built env")
        if not isinstance(env, BatchedLocoEnv):
            raise TypeError(f"expected a registry name or a BatchedLocoEnv, got {type(env).__name__}")
        if num_envs is not None and num_envs != env.n_worlds:
            raise ValueError(f"num_envs={num_envs} but the batched env has {env.n_worlds} worlds")
        self.batched = env
        self.num_envs = env.n_worlds
        self.autoreset_mode = AutoresetMode(autoreset_mode)
        self.metadata = {**self.metadata, "autoreset_mode": self.autoreset_mode}
        self.render_mode = None
        self.single_observation_space = observation_box(env)
        self.single_action_space = gym_box(env.info.action_space)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)  # NEXT_STEP: worlds to reset next step

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict]:
        """Reset all worlds, or those of ``options["reset_mask"]``; returns all observations."""
        single_seed = isinstance(seed, (int, np.integer))
        super().reset(seed=int(seed) if single_seed else None)
        mask = (options or {}).get("reset_mask")
        if mask is not None:
            if np.shape(mask) != (self.num_envs,):
                raise ValueError(
                    f"reset_mask must be ({self.num_envs},) booleans, got shape {np.shape(mask)}"
                )
            mask = np.asarray(mask, dtype=bool)
        ids = np.arange(self.num_envs) if mask is None else np.flatnonzero(mask)
        self._seed(seed, ids)
        obs, _ = self.batched.reset(mask)
        self._autoreset[ids] = False
        return obs, {}

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        resetting = self._autoreset
        if self.autoreset_mode is AutoresetMode.NEXT_STEP and resetting.any():
            return self._step_and_reset(actions, resetting)
        obs, reward, terminated, info = self.batched.step(actions)
        truncated = info["timeout"].copy()
        done = terminated | truncated
        if self.autoreset_mode is AutoresetMode.NEXT_STEP:
            self._autoreset = done
        if self.autoreset_mode is AutoresetMode.SAME_STEP and done.any():
            final_obs = np.full(self.num_envs, None, dtype=object)
            for i in np.flatnonzero(done):
                final_obs[i] = obs[i].copy()
            obs[done] = self.batched.reset(done)[0][done]
            infos = _masked(info, ~done)
            infos.update(final_obs=final_obs, _final_obs=done, final_info=_masked(info, done))
            infos["_final_info"] = done.copy()
            return obs, reward, terminated, truncated, infos
        return obs, reward, terminated, truncated, _masked(info, np.ones(self.num_envs, dtype=bool))

    def _step_and_reset(self, actions: np.ndarray, resetting: np.ndarray) -> tuple:
        """NEXT_STEP with worlds to reset: step the others, then start new episodes in these."""
        live = ~resetting
        if live.any():
            obs, reward, terminated, info = self.batched.step(actions, live)
            info = _masked(info, live)
        else:
            self.batched.core.check_action(actions)
            obs, reward, terminated, info = None, np.zeros(self.num_envs), np.zeros(self.num_envs, bool), {}
        reset_obs, _ = self.batched.reset(resetting)
        obs = reset_obs if obs is None else obs
        obs[resetting] = reset_obs[resetting]
        reward[resetting] = 0.0
        truncated = info["timeout"].copy() if info else np.zeros(self.num_envs, dtype=bool)
        self._autoreset = terminated | truncated
        return obs, reward, terminated, truncated, info

    def _seed(self, seed: int | list[int | None] | None, ids: np.ndarray) -> None:
        if seed is None:
            return
        if isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        elif np.ndim(seed) == 1 and len(seed) == self.num_envs:
            seeds = list(seed)
        else:
            raise ValueError(f"seed must be an int or {self.num_envs} seeds, got {seed!r}")
        for i in ids:
            if seeds[i] is not None:
                self.batched.core.rngs[i] = np.random.default_rng(seeds[i])

    def render(self) -> None:
        return None

    def close_extras(self, **kwargs: Any) -> None:
        self.batched.close()


def _masked(info: dict[str, np.ndarray], mask: np.ndarray) -> dict[str, np.ndarray]:
    """Gymnasium's vector info layout: each (N, ...) value with a ``_<key>`` mask of the worlds it is
    for; no keys when it is for no world (as ``SyncVectorEnv``)."""
    if not mask.any():
        return {}
    out = dict(info)
    for key in info:
        out[f"_{key}"] = mask
    return out

"""Any Gymnasium task as a mushroom-rl ``Environment``, so that our agents (GAIL, VAIL, ...) and
mushroom-rl's ``Core`` run on it, and expert rollouts on Gymnasium envs as ``Demonstrations``.

Supported spaces: ``Box`` actions (our agents are continuous-control agents); ``Box`` observations
(as float64 arrays, as our envs give) or ``Discrete`` ones (as int arrays of shape (1,), mushroom-rl's
convention). Anything else raises a ``TypeError`` naming what is supported.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from mushroom_rl.core import Environment, MDPInfo
from mushroom_rl.utils.spaces import Box, Discrete

__all__ = ["GymnasiumEnvironment", "Transitions", "rollout"]


class GymnasiumEnvironment(Environment):
    """A ``gymnasium.Env`` (or an id + ``gymnasium.make`` kwargs) with mushroom-rl semantics.

    ``step`` returns (obs, reward, absorbing = terminated, info) with ``info["timeout"]`` = truncated
    or the horizon reached. mushroom-rl's ``Core`` ends episodes only at absorbing states or at
    ``info.horizon``, so the horizon comes from the env's ``TimeLimit`` (``spec.max_episode_steps``)
    or ``horizon=`` (with an id it becomes ``max_episode_steps``); an env that truncates before the
    horizon makes the next ``step`` raise instead of silently stepping a finished episode.

    Args:
        env: a Gymnasium env or id;
        horizon: episode length in steps (default: the env's ``TimeLimit``);
        gamma: discount factor of the MDP;
        dt: control period in s (default: the env's ``dt``, else ``1 / render_fps``, else 0.1);
        clip_actions: clip actions to the action space (mushroom-rl's Gaussian policies are unbounded);
        **make_kwargs: passed to ``gymnasium.make`` with an id.
    """

    def __init__(
        self,
        env: gymnasium.Env | str,
        horizon: int | None = None,
        gamma: float = 0.99,
        dt: float | None = None,
        clip_actions: bool = True,
        **make_kwargs: Any,
    ) -> None:
        if isinstance(env, str):
            if horizon is not None:
                make_kwargs.setdefault("max_episode_steps", horizon)
            env = gymnasium.make(env, **make_kwargs)
        elif make_kwargs:
            raise TypeError(f"keyword arguments {sorted(make_kwargs)} go with an env id, not a built env")
        if not isinstance(env, gymnasium.Env):
            raise TypeError(f"expected a gymnasium.Env or an env id, got {type(env).__name__}")
        self.env = env
        self.clip_actions = clip_actions
        action_space = _mushroom_space(env.action_space, "action", (spaces.Box,))
        observation_space = _mushroom_space(
            env.observation_space, "observation", (spaces.Box, spaces.Discrete)
        )
        self._discrete_obs = isinstance(env.observation_space, spaces.Discrete)
        self._act_low, self._act_high = env.action_space.low, env.action_space.high
        self._act_dtype, self._act_shape = env.action_space.dtype, env.action_space.shape
        horizon = _horizon(env, horizon)
        self._steps = 0
        self._truncated_early = False
        self._seed: int | None = None
        super().__init__(MDPInfo(observation_space, action_space, gamma, horizon, dt=_dt(env, dt)))

    def seed(self, seed: int | None) -> None:
        """Seed the next ``reset`` (Gymnasium seeds through ``reset``); later resets continue from it."""
        self._seed = seed

    def reset(self, state: np.ndarray | None = None) -> np.ndarray:
        if state is not None:
            raise ValueError(
                "a Gymnasium env starts from its own reset distribution; state= is not supported"
            )
        obs, _ = self.env.reset(seed=self._seed)
        self._seed = None
        self._steps = 0
        self._truncated_early = False
        return self._obs(obs)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, dict]:
        if self._truncated_early:
            raise RuntimeError(
                f"the Gymnasium env truncated its episode at step {self._steps}, before the horizon "
                f"{self.info.horizon}, and mushroom-rl's Core only ends episodes at the horizon or an "
                f"absorbing state: pass horizon={self._steps} or remove the early truncation"
            )
        action = np.asarray(action, dtype=self._act_dtype).reshape(self._act_shape)
        if self.clip_actions:
            action = np.clip(action, self._act_low, self._act_high)
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._steps += 1
        at_horizon = self._steps >= self.info.horizon
        self._truncated_early = bool(truncated) and not terminated and not at_horizon
        info = dict(info)
        info["timeout"] = bool(truncated) or at_horizon
        return self._obs(obs), float(reward), bool(terminated), info

    def render(self, record: bool = False) -> np.ndarray | None:
        """The env's ``render()``: an RGB array with ``render_mode="rgb_array"``."""
        return self.env.render()

    def stop(self) -> None:
        """Nothing: ``Core`` calls ``stop`` after every ``learn``/``evaluate`` and the env is used again."""

    def close(self) -> None:
        self.env.close()

    def _obs(self, obs: Any) -> np.ndarray:
        if self._discrete_obs:
            return np.array([int(obs)])
        return np.asarray(obs, dtype=np.float64)


@dataclass(frozen=True)
class Transitions:
    """Rows ``states[i]`` → ``next_states[i]`` under ``actions[i]`` of one or more episodes;
    ``next_states`` at an episode's end is its last observation (before any reset)."""

    states: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    next_states: np.ndarray
    terminated: np.ndarray
    truncated: np.ndarray

    def __len__(self) -> int:
        return len(self.states)

    @property
    def n_episodes(self) -> int:
        """Episodes that ended (terminated or truncated) inside the rollout."""
        return int(np.sum(self.terminated | self.truncated))

    def demonstrations(self, with_actions: bool = True):
        """As ``Demonstrations`` for the imitation agents (actions for the state-action variants)."""
        from mushroom_loco.algorithms.demonstrations import Demonstrations

        return Demonstrations(self.states, self.next_states, self.actions if with_actions else None)


def rollout(
    env: gymnasium.Env | str,
    policy: Callable[[np.ndarray], np.ndarray],
    n_steps: int | None = None,
    n_episodes: int | None = None,
    seed: int | None = None,
    **make_kwargs: Any,
) -> Transitions:
    """Run ``policy`` (observation → action) on a Gymnasium env for ``n_steps`` steps or
    ``n_episodes`` episodes (exactly one of them), resetting after each episode; an env built
    here from an id is closed after. Observations are float64 arrays of at least one dimension,
    as ``GymnasiumEnvironment`` gives them (a ``Discrete`` observation becomes shape (1,))."""
    if (n_steps is None) == (n_episodes is None):
        raise ValueError(f"pass exactly one of n_steps and n_episodes, got {n_steps} and {n_episodes}")
    if (n_steps or n_episodes) < 1:
        raise ValueError(f"need at least one step or episode, got n_steps={n_steps}, n_episodes={n_episodes}")
    made = isinstance(env, str)
    if made:
        env = gymnasium.make(env, **make_kwargs)
    elif make_kwargs:
        raise TypeError(f"keyword arguments {sorted(make_kwargs)} go with an env id, not a built env")
    keys = ("states", "actions", "rewards", "next_states", "terminated", "truncated")
    rows: dict[str, list] = {key: [] for key in keys}
    try:
        obs, _ = env.reset(seed=seed)
        episodes = 0
        while (n_steps is not None and len(rows["states"]) < n_steps) or (
            n_episodes is not None and episodes < n_episodes
        ):
            action = np.asarray(policy(obs))
            next_obs, reward, terminated, truncated, _ = env.step(action)
            for key, value in zip(rows, (obs, action, reward, next_obs, terminated, truncated)):
                rows[key].append(value)
            if terminated or truncated:
                episodes += 1
                next_obs, _ = env.reset()
            obs = next_obs
    finally:
        if made:
            env.close()
    return Transitions(
        _stack_obs(rows["states"]),
        np.stack(rows["actions"]),
        np.asarray(rows["rewards"], dtype=np.float64),
        _stack_obs(rows["next_states"]),
        np.asarray(rows["terminated"], dtype=bool),
        np.asarray(rows["truncated"], dtype=bool),
    )


def _stack_obs(values: list) -> np.ndarray:
    return np.stack([np.atleast_1d(np.asarray(value, dtype=np.float64)) for value in values])


def _mushroom_space(space: spaces.Space, role: str, supported: tuple[type, ...]) -> Box | Discrete:
    if not isinstance(space, supported):
        names = " or ".join(kind.__name__ for kind in supported)
        raise TypeError(f"GymnasiumEnvironment supports {names} {role} spaces, got {space}")
    if isinstance(space, spaces.Discrete):
        if int(space.start) != 0:
            raise TypeError(f"Discrete {role} spaces must start at 0 (mushroom-rl's Discrete), got {space}")
        return Discrete(int(space.n))
    return Box(np.asarray(space.low, dtype=np.float64), np.asarray(space.high, dtype=np.float64))


def _time_limit(env: gymnasium.Env) -> int | None:
    """The episode limit of a ``TimeLimit`` wrapper around the env, if any."""
    wrapped = env
    while isinstance(wrapped, gymnasium.Wrapper):
        if isinstance(wrapped, gymnasium.wrappers.TimeLimit):
            return int(wrapped._max_episode_steps)
        wrapped = wrapped.env
    return None


def _horizon(env: gymnasium.Env, horizon: int | None) -> int:
    """``horizon``, else the ``TimeLimit``'s, else ``spec.max_episode_steps``; at most the ``TimeLimit``'s."""
    limit = _time_limit(env)
    if horizon is None:
        spec = env.spec
        horizon = limit if limit is not None else (spec.max_episode_steps if spec is not None else None)
        if horizon is None:
            raise ValueError(
                f"{env} has no TimeLimit (spec.max_episode_steps); pass horizon= so that Core ends episodes"
            )
    if horizon < 1:
        raise ValueError(f"horizon must be >= 1, got {horizon}")
    if limit is not None and horizon > limit:
        raise ValueError(
            f"horizon={horizon} exceeds the env's TimeLimit of {limit} steps; build the env with "
            f"max_episode_steps={horizon} (an id does so) or pass horizon <= {limit}"
        )
    return int(horizon)


def _dt(env: gymnasium.Env, dt: float | None) -> float:
    if dt is not None:
        return float(dt)
    own = getattr(env.unwrapped, "dt", None)
    if isinstance(own, (int, float)) and own > 0:
        return float(own)
    fps = env.metadata.get("render_fps")
    return 1.0 / fps if fps else 0.1

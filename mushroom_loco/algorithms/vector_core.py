"""``VectorCore``: mushroom-rl's ``Core`` loop for a batched env, with policy inference batched
over worlds and ``agent.fit`` handed the dataset layout ``Core`` produces, so the same agents
run on both: a list of (s, a, r, s', absorbing, last) with each world's segment contiguous and
``last`` set at every episode end and at the end of every world's segment.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable

import numpy as np
from mushroom_rl.core import Agent
from mushroom_rl.policy import GaussianTorchPolicy
from tqdm import tqdm

from mushroom_loco.algorithms.policy_optimizers import sample_gaussian_policy
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.utils.errors import OptionError


class TransitionBuffer:
    """(T, N, ...) arrays of one fit's transitions; ``to_dataset`` lays them out world by world."""

    def __init__(self, n_worlds: int, capacity: int, obs_dim: int, act_dim: int) -> None:
        self.states = np.zeros((capacity, n_worlds, obs_dim))
        self.actions = np.zeros((capacity, n_worlds, act_dim))
        self.rewards = np.zeros((capacity, n_worlds))
        self.next_states = np.zeros((capacity, n_worlds, obs_dim))
        self.absorbing = np.zeros((capacity, n_worlds), dtype=bool)
        self.last = np.zeros((capacity, n_worlds), dtype=bool)
        self.info: dict[str, list[np.ndarray]] = defaultdict(list)
        self.size = 0

    def add(self, states, actions, rewards, next_states, absorbing, last, info: dict) -> None:
        t = self.size
        self.states[t], self.actions[t], self.rewards[t] = states, actions, rewards
        self.next_states[t], self.absorbing[t], self.last[t] = next_states, absorbing, last
        for key, value in info.items():
            self.info[key].append(np.asarray(value))
        self.size += 1

    def to_dataset(self) -> tuple[list, dict]:
        """mushroom-rl dataset and info lists, world 0's segment first; segment ends marked last."""
        t = self.size
        last = self.last[:t].copy()
        last[t - 1] = True
        dataset = []
        for i in range(
            self.states.shape[1]
        ):  # copies: the buffer is reused after the fit, an agent may keep the dataset
            dataset.extend(
                zip(
                    self.states[:t, i].copy(),
                    self.actions[:t, i].copy(),
                    self.rewards[:t, i].copy(),
                    self.next_states[:t, i].copy(),
                    self.absorbing[:t, i].copy(),
                    last[:, i].copy(),
                )
            )
        info = {key: _world_major(np.stack(values)) for key, values in self.info.items()}
        return dataset, info

    def clear(self) -> None:
        self.size = 0
        self.info = defaultdict(list)


def _world_major(values: np.ndarray) -> list:
    """(T, N, ...) info values as a list in the dataset's order (world 0's steps first)."""
    return (
        list(np.swapaxes(values, 0, 1).reshape((-1,) + values.shape[2:]))
        if values.ndim > 2
        else (values.T.reshape(-1).tolist())
    )


def draw_actions(agent, states: np.ndarray, act_dim: int) -> np.ndarray:
    """One batched policy call; agents that cannot batch are called world by world."""
    policy = getattr(agent, "policy", None)
    if (
        type(policy) is GaussianTorchPolicy
        and type(agent).draw_action is Agent.draw_action
        and agent.phi is None
        and agent.next_action is None
    ):
        return sample_gaussian_policy(policy, states)
    actions = np.asarray(agent.draw_action(states))
    if actions.shape == (len(states), act_dim):
        return actions
    if len(states) == 1 and actions.shape == (act_dim,):
        return actions[None]
    return np.stack([np.asarray(agent.draw_action(s)) for s in states])


def check_step_counts(
    n_steps: int, n_steps_per_fit: int, n_worlds: int = 1, steps_name: str = "n_steps"
) -> None:
    """Refuse step counts that do not add up: every collected transition must land in a fit of
    exactly ``n_steps_per_fit`` transitions, made of whole batch steps of ``n_worlds`` worlds.
    ``steps_name`` names ``n_steps`` in the message (an experiment's ``n_steps_per_epoch``)."""
    if n_steps < 1 or n_steps_per_fit < 1:
        raise OptionError(
            f"need {steps_name} >= 1 and n_steps_per_fit >= 1, got {n_steps}, {n_steps_per_fit}"
        )
    if n_steps % n_steps_per_fit:
        raise OptionError(
            f"{steps_name}={n_steps} is not a multiple of n_steps_per_fit={n_steps_per_fit}: the last "
            f"{n_steps % n_steps_per_fit} steps would never be fitted; use e.g. {steps_name}="
            f"{_multiples_near(n_steps, n_steps_per_fit)}"
        )
    if n_steps_per_fit % n_worlds:
        raise OptionError(
            f"n_steps_per_fit={n_steps_per_fit} is not a multiple of the {n_worlds} worlds (a batch step "
            f"adds one transition per world); use e.g. "
            f"n_steps_per_fit={_multiples_near(n_steps_per_fit, n_worlds)}"
        )


def _multiples_near(value: int, step: int) -> str:
    lower = value // step * step
    return " or ".join(str(v) for v in sorted({max(lower, step), lower + step}))


class VectorCore:
    """Runs any mushroom-rl agent on a ``BatchedLocoEnv``.

    Args:
        agent (Agent): the agent (``draw_action`` may receive a (N, obs_dim) batch);
        env (BatchedLocoEnv): the batched environment;
        callbacks_fit (list, None): called with the dataset after each fit, as in ``Core``.
    """

    def __init__(self, agent, env: BatchedLocoEnv, callbacks_fit: list[Callable] | None = None) -> None:
        self.agent = agent
        self.env = env
        self.callbacks_fit = callbacks_fit or []
        self.global_step = 0  # environment steps collected by learn(), handed to the env's hooks
        self._obs_dim = env.info.observation_space.shape[0]
        self._act_dim = env.info.action_space.shape[0]

    def learn(self, n_steps: int, n_steps_per_fit: int, quiet: bool = False) -> None:
        """Collect exactly ``n_steps`` transitions over all worlds and fit on every ``n_steps_per_fit``
        of them (``n_steps_per_fit / N`` batch steps per fit).

        The counts must add up, or a ``ValueError`` says so before any step: ``n_steps`` a multiple
        of ``n_steps_per_fit`` (mushroom-rl's ``Core.learn`` silently drops such a remainder; fitting
        it as a shorter batch would change the algorithm) and ``n_steps_per_fit`` a multiple of the
        number of worlds N (a batch step adds one transition per world).
        """
        n = self.env.n_worlds
        check_step_counts(n_steps, n_steps_per_fit, n)
        steps_per_fit = n_steps_per_fit // n
        buffer = TransitionBuffer(n, steps_per_fit, self._obs_dim, self._act_dim)
        states = self._reset_all()
        episode_steps = np.zeros(n, dtype=int)
        with tqdm(total=n_steps, disable=quiet, dynamic_ncols=True, leave=False) as bar:
            for _ in range(n_steps // n):
                states, episode_steps = self._step(states, episode_steps, buffer)
                self.global_step += n
                self.env.set_training_progress(global_step=self.global_step)
                bar.update(n)
                if buffer.size == steps_per_fit:
                    dataset, info = buffer.to_dataset()
                    self.agent.fit(dataset, **info)
                    for callback in self.callbacks_fit:
                        callback(dataset)
                    buffer.clear()
        self.agent.stop()

    def evaluate(self, n_episodes: int, quiet: bool = False, get_env_info: bool = False):
        """``n_episodes`` complete episodes, spread over the worlds up front (no bias towards short
        episodes), returned episode after episode like ``Core.evaluate``."""
        n = self.env.n_worlds
        quota = np.full(n, n_episodes // n) + (np.arange(n) < n_episodes % n)
        horizon = self.env.info.horizon
        episodes: list[list] = [[] for _ in range(n)]
        episode_info: list[list[dict]] = [[] for _ in range(n)]
        dataset, info = [], defaultdict(list)
        states = self._reset_all()
        episode_steps = np.zeros(n, dtype=int)
        running = quota > 0
        with tqdm(total=n_episodes, disable=quiet, dynamic_ncols=True, leave=False) as bar:
            while running.any():
                actions = draw_actions(self.agent, states, self._act_dim)
                next_states, rewards, absorbing, step_info = self.env.step(actions, mask=running)
                episode_steps += running
                last = (absorbing | (episode_steps >= horizon)) & running
                for i in np.flatnonzero(running):
                    episodes[i].append(
                        (states[i], actions[i], rewards[i], next_states[i], absorbing[i], last[i])
                    )
                    episode_info[i].append({key: value[i] for key, value in step_info.items()})
                for i in np.flatnonzero(last):
                    dataset.extend(episodes[i])
                    for row in episode_info[i]:
                        for key, value in row.items():
                            info[key].append(value)
                    episodes[i], episode_info[i] = [], []
                    quota[i] -= 1
                    bar.update(1)
                running &= quota > 0
                states = self._reset_done(next_states, last & running)
                episode_steps[last] = 0
        self.agent.stop()
        return (dataset, dict(info)) if get_env_info else dataset

    def _step(self, states: np.ndarray, episode_steps: np.ndarray, buffer: TransitionBuffer):
        actions = draw_actions(self.agent, states, self._act_dim)
        next_states, rewards, absorbing, info = self.env.step(actions)
        episode_steps = episode_steps + 1
        last = absorbing | (episode_steps >= self.env.info.horizon)
        buffer.add(states, actions, rewards, next_states, absorbing, last, info)
        states = self._reset_done(next_states, last)
        episode_steps[last] = 0
        return states, episode_steps

    def _reset_all(self) -> np.ndarray:
        self.agent.episode_start()
        return self.env.reset()[0]

    def _reset_done(self, next_states: np.ndarray, done: np.ndarray) -> np.ndarray:
        if not done.any():
            return next_states
        self.agent.episode_start()
        fresh = self.env.reset(mask=done)[0]
        return np.where(done[:, None], fresh, next_states)

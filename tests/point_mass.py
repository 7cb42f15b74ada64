"""A planar point mass that must reach the origin: a seconds-fast continuous-control task with
a known expert (a PD law), for testing imitation algorithms before spending robot time."""

from __future__ import annotations

import numpy as np
from mushroom_rl.core import Environment, MDPInfo
from mushroom_rl.utils.spaces import Box


class PointMass(Environment):
    """State (x, y, vx, vy); action = force in [-1, 1]² (N) on a 1 kg mass; dt 0.05 s.

    Reward −‖p‖² − 0.01‖a‖² per step; starts at rest uniformly in [-1, 1]²; no absorbing
    states; horizon 100. ``expert_action`` is a critically damped PD law.
    """

    def __init__(
        self, horizon: int = 100, gamma: float = 0.99, dt: float = 0.05, seed: int | None = None
    ) -> None:
        self._dt = dt
        self._rng = np.random.default_rng(seed)
        self._state = np.zeros(4)
        high = np.array([5.0, 5.0, 10.0, 10.0])
        super().__init__(MDPInfo(Box(-high, high), Box(-np.ones(2), np.ones(2)), gamma, horizon, dt=dt))

    def seed(self, seed: int | None) -> None:
        self._rng = np.random.default_rng(seed)

    def reset(self, state: np.ndarray | None = None) -> np.ndarray:
        if state is None:
            state = np.concatenate([self._rng.uniform(-1.0, 1.0, 2), np.zeros(2)])
        self._state = np.array(state, dtype=float)
        return self._state.copy()

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, dict]:
        force = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        pos, vel = self._state[:2], self._state[2:]
        vel = vel + self._dt * force
        pos = pos + self._dt * vel
        self._state = np.clip(
            np.concatenate([pos, vel]), self.info.observation_space.low, self.info.observation_space.high
        )
        reward = -float(pos @ pos) - 0.01 * float(force @ force)
        return self._state.copy(), reward, False, {}

    @staticmethod
    def expert_action(state: np.ndarray, kp: float = 2.0, kd: float = 2.8) -> np.ndarray:
        return np.clip(-kp * state[..., :2] - kd * state[..., 2:], -1.0, 1.0)

"""N planar point masses, each tracking its own circular reference: a seconds-fast batched
tracking task for ADD-style imitation (and any batched learner) before spending robot time.

State (p, v) ∈ R⁴ per world, action = force in [−1, 1]² on a 1 kg mass, dt 0.05 s. World i's
reference is p_ref(t) = c + r (cos(ωt + φ), sin(ωt + φ)) with its radius, phase and direction drawn
at reset; the episode starts on the reference with a small offset. Observation groups:
  policy     p − p_ref(t), v − v_ref(t), p_ref(t + dt) − p, v_ref(t + dt) (the next frame observed)
  disc_diff  (p_ref − p, v_ref − v): ADD's reference − agent difference (zero on the reference)
No environment reward reaches a learner (``reward_group_task`` is 0); the episode ends absorbing
when the position error exceeds ``max_error`` (ADD's pose termination), and times out at ``horizon``.
``tracking_error`` is the score: the mean position error of a rollout.
"""

from __future__ import annotations

import numpy as np
from mushroom_rl.core import MDPInfo
from mushroom_rl.utils.spaces import Box


class PointMassTracking:
    """Batched circle tracking (``BatchedLocoEnv``'s interface: reset(mask), step, observe)."""

    def __init__(
        self, n_worlds: int, seed: int = 0, horizon: int = 100, dt: float = 0.05, max_error: float = 1.0
    ) -> None:
        if n_worlds < 1:
            raise ValueError(f"need n_worlds >= 1, got {n_worlds}")
        self.n_worlds, self.horizon, self.dt, self.max_error = n_worlds, horizon, dt, max_error
        self.rng = np.random.default_rng(seed)
        self.p, self.v = np.zeros((n_worlds, 2)), np.zeros((n_worlds, 2))
        self.t = np.zeros(n_worlds, dtype=int)
        self.radius, self.phase, self.omega = np.ones(n_worlds), np.zeros(n_worlds), np.ones(n_worlds)
        high = np.full(8, 10.0)
        self.info = MDPInfo(Box(-high, high), Box(-np.ones(2), np.ones(2)), 0.99, horizon, dt=dt)

    def reference(self, steps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(p_ref, v_ref) of every world at its step count ``steps``."""
        angle = self.omega * steps * self.dt + self.phase
        unit = np.stack([np.cos(angle), np.sin(angle)], -1)
        tangent = np.stack([-np.sin(angle), np.cos(angle)], -1)
        return self.radius[:, None] * unit, (self.radius * self.omega)[:, None] * tangent

    def reset(self, mask: np.ndarray | None = None) -> tuple[np.ndarray, dict]:
        ids = np.arange(self.n_worlds) if mask is None else np.flatnonzero(mask)
        n = len(ids)
        self.radius[ids] = self.rng.uniform(0.4, 0.8, n)
        self.phase[ids] = self.rng.uniform(0.0, 2 * np.pi, n)
        self.omega[ids] = self.rng.choice([-1.0, 1.0], n) * self.rng.uniform(0.6, 1.0, n)
        self.t[ids] = 0
        p_ref, v_ref = self.reference(self.t)
        self.p[ids] = p_ref[ids] + self.rng.normal(0.0, 0.05, (n, 2))
        self.v[ids] = v_ref[ids]
        return self.observe(), {}

    def observe(self, group: str = "policy") -> np.ndarray:
        p_ref, v_ref = self.reference(self.t)
        if group == "disc_diff":
            return np.concatenate([p_ref - self.p, v_ref - self.v], 1)
        if group != "policy":
            raise ValueError(f"no observation group {group!r}; the env has ['disc_diff', 'policy']")
        p_next, v_next = self.reference(self.t + 1)
        return np.concatenate([self.p - p_ref, self.v - v_ref, p_next - self.p, v_next], 1)

    def step(self, actions: np.ndarray) -> tuple:
        force = np.clip(np.asarray(actions, dtype=float), -1.0, 1.0)
        self.v = self.v + self.dt * force
        self.p = self.p + self.dt * self.v
        self.t += 1
        p_ref, _ = self.reference(self.t)
        error = np.linalg.norm(self.p - p_ref, axis=1)
        absorbing = error > self.max_error
        info = {
            "timeout": (self.t >= self.horizon) & ~absorbing,
            "obs_disc_diff": self.observe("disc_diff"),
            "reward_group_task": np.zeros(self.n_worlds),
            "tracking_error": error,
        }
        return self.observe(), -error, absorbing, info

    def set_training_progress(self, global_step=None, iteration=None, action_prior_weight=None) -> None:
        """No curriculum here."""

    @staticmethod
    def expert_action(obs: np.ndarray) -> np.ndarray:
        """A PD tracker on the errors (the scale of what a learner should reach)."""
        dp, dv = obs[:, :2], obs[:, 2:4]
        return np.clip(-4.0 * dp - 3.0 * dv, -1.0, 1.0)


def tracking_error(env: PointMassTracking, act, n_steps: int = 100) -> float:
    """Mean position error over ``n_steps`` of ``act(obs)`` from fresh episodes (fallen worlds restart)."""
    obs, _ = env.reset()
    errors = []
    for _ in range(n_steps):
        obs, _, absorbing, info = env.step(act(obs))
        errors.append(info["tracking_error"])
        done = absorbing | info["timeout"]
        if done.any():
            obs, _ = env.reset(done)
    return float(np.mean(errors))

"""``RolloutStorage``: the (T, N, ...) buffers of one batched PPO rollout, GAE per reward group,
and shuffled minibatches (rsl_rl's storage role: the algorithm owns models and losses, the
runner the loop).

GAE: Schulman et al., "High-Dimensional Continuous Control Using Generalized Advantage
Estimation", ICLR 2016. Several reward groups (one critic each, shared dones) and the weighted
sum of their batch-normalized advantages follow APEX (Sood et al., "APEX: Action Priors Enable
Efficient Exploration for Skill Imitation on Articulated Robots", 2025).
"""

from __future__ import annotations

from collections.abc import Iterator

import torch

from mushroom_loco.utils.memory import check_fits


class RolloutStorage:
    """Preallocated float32 (bool for dones) tensors of T steps of N worlds with G reward groups.

    Args:
        n_steps (int): T, steps per world and rollout;
        n_worlds (int): N, worlds;
        obs_dim (int): policy observation size;
        critic_obs_dim (int): critic observation size (the policy's when there is no critic group);
        act_dim (int): action size;
        n_groups (int): G, reward groups (one critic each).
    """

    def __init__(
        self, n_steps: int, n_worlds: int, obs_dim: int, critic_obs_dim: int, act_dim: int, n_groups: int
    ) -> None:
        if min(n_steps, n_worlds, obs_dim, critic_obs_dim, act_dim, n_groups) < 1:
            raise ValueError(
                "RolloutStorage needs positive sizes, got "
                f"n_steps={n_steps}, n_worlds={n_worlds}, obs_dim={obs_dim}, "
                f"critic_obs_dim={critic_obs_dim}, "
                f"act_dim={act_dim}, n_groups={n_groups}"
            )
        T, N, G = n_steps, n_worlds, n_groups
        # float32 per (step, world): observations, 3 action arrays, log-prob, 4 group arrays; 2 flags
        per_sample = 4 * (obs_dim + critic_obs_dim + 3 * act_dim + 1 + 4 * G) + 2
        check_fits("samples (worlds × steps per world)", T * N, per_sample, name="n_worlds × n_steps")
        self.n_steps, self.n_worlds, self.n_groups = T, N, G
        self.obs = torch.zeros(T, N, obs_dim)
        """(T, N, obs_dim) raw policy observations s_t."""
        self.critic_obs = torch.zeros(T, N, critic_obs_dim)
        """(T, N, critic_obs_dim) raw critic observations of s_t."""
        self.actions = torch.zeros(T, N, act_dim)
        """(T, N, act_dim) sampled actions a_t."""
        self.log_probs = torch.zeros(T, N)
        """(T, N) log π_old(a_t | s_t) at collection time."""
        self.action_means = torch.zeros(T, N, act_dim)
        """(T, N, act_dim) mean of π_old(· | s_t), for the KL of the adaptive schedule."""
        self.action_stds = torch.zeros(T, N, act_dim)
        """(T, N, act_dim) standard deviation of π_old(· | s_t)."""
        self.values = torch.zeros(T, N, G)
        """(T, N, G) V_g(s_t) of each group's critic at collection time."""
        self.rewards = torch.zeros(T, N, G)
        """(T, N, G) reward of each group, time-out bootstrap γ V_g(s'_t) already added."""
        self.absorbing = torch.zeros(T, N, dtype=torch.bool)
        """(T, N) s_{t+1} is absorbing (a fall): no bootstrap, the episode ends."""
        self.timeouts = torch.zeros(T, N, dtype=torch.bool)
        """(T, N) the episode reached its horizon at t: it ends, bootstrapped through the reward."""
        self.returns = torch.zeros(T, N, G)
        """(T, N, G) value targets A_t + V(s_t) per group (``compute_returns``)."""
        self.advantages = torch.zeros(T, N, G)
        """(T, N, G) GAE advantages per group, not normalized (``compute_returns``)."""
        self.step = 0

    def __setstate__(self, state: dict) -> None:
        if "n_envs" in state:  # storages checkpointed before 0.2 named N n_envs
            state["n_worlds"] = state.pop("n_envs")
        self.__dict__.update(state)

    def add(
        self,
        obs: torch.Tensor,
        critic_obs: torch.Tensor,
        actions: torch.Tensor,
        log_probs: torch.Tensor,
        action_means: torch.Tensor,
        action_stds: torch.Tensor,
        values: torch.Tensor,
        rewards: torch.Tensor,
        absorbing: torch.Tensor,
        timeouts: torch.Tensor,
    ) -> None:
        """Record step t of all N worlds (shapes as the fields without the leading T)."""
        t = self.step
        if t >= self.n_steps:
            raise RuntimeError(f"the storage is full ({self.n_steps} steps); call clear() after an update")
        self.obs[t], self.critic_obs[t], self.actions[t] = obs, critic_obs, actions
        self.log_probs[t], self.action_means[t], self.action_stds[t] = log_probs, action_means, action_stds
        self.values[t], self.rewards[t] = values, rewards
        self.absorbing[t], self.timeouts[t] = absorbing, timeouts
        self.step += 1

    @property
    def full(self) -> bool:
        return self.step == self.n_steps

    def clear(self) -> None:
        self.step = 0

    @torch.no_grad()
    def compute_returns(self, last_values: torch.Tensor, gamma: float, lam: float) -> None:
        """GAE of every world and group at once, backwards over t.

        Args:
            last_values (torch.Tensor): (N, G) V_g(s_T) of the observation after the last step;
            gamma (float): discount γ;
            lam (float): GAE λ.
        """
        if not self.full:
            raise RuntimeError(
                f"compute_returns needs a full rollout, got {self.step} of {self.n_steps} steps"
            )
        done = (self.absorbing | self.timeouts).float().unsqueeze(-1)  # d_t: the episode ends at t
        advantage = torch.zeros_like(last_values)
        next_values = last_values
        for t in reversed(range(self.n_steps)):
            not_done, r, v = 1.0 - done[t], self.rewards[t], self.values[t]
            delta = r + gamma * next_values * not_done - v  # δ_t = r_t + γV(s_{t+1})(1−d_t) − V(s_t)
            advantage = delta + gamma * lam * not_done * advantage  # A_t = δ_t + γλ(1−d_t)A_{t+1}
            self.advantages[t] = advantage
            next_values = v
        self.returns.copy_(self.advantages + self.values)  # value target R_t = A_t + V(s_t)

    def policy_advantages(self, weights: torch.Tensor, eps: float = 1e-8) -> torch.Tensor:
        """(T, N) advantage of the policy loss: Σ_g w_g (A_g − mean A_g) / (std A_g + eps), each
        group normalized over the T·N samples of the batch (APEX's multi-critic combination)."""
        flat = self.advantages.reshape(-1, self.n_groups)
        normalized = (flat - flat.mean(0)) / (flat.std(0) + eps)
        return (normalized * weights).sum(-1).reshape(self.n_steps, self.n_worlds)

    def minibatches(
        self, n_minibatches: int, n_epochs: int, generator: torch.Generator
    ) -> Iterator[torch.Tensor]:
        """Index tensors into the flattened T·N samples: ``n_epochs`` shuffles, each split into
        ``n_minibatches`` parts of T·N // n_minibatches samples (a remainder is dropped)."""
        n_samples = self.n_steps * self.n_worlds
        size = n_samples // n_minibatches
        if size < 1:
            raise ValueError(f"{n_minibatches} minibatches of {n_samples} samples would be empty")
        for _ in range(n_epochs):
            order = torch.randperm(n_samples, generator=generator)
            for k in range(n_minibatches):
                yield order[k * size : (k + 1) * size]

    def flat(self, name: str) -> torch.Tensor:
        """Field ``name`` with T and N merged: (T·N, ...)."""
        field = getattr(self, name)
        return field.reshape(self.n_steps * self.n_worlds, *field.shape[2:])

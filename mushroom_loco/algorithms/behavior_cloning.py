"""Behaviour cloning as a warm start of a ``BatchedPPO`` actor: the policy mean regressed onto the
demonstrations' actions (MSE, Adam), after the observation normalizer has seen their states.

It needs the expert's actions, so a run that uses it no longer imitates from observation only;
the experiments record it as such (``fast_imitation``'s ``bc_epochs``).
"""

from __future__ import annotations

import numpy as np
import torch


def clone_behaviour(
    agent,
    observations: np.ndarray,
    actions: np.ndarray,
    epochs: int,
    lr: float = 1e-3,
    batch_size: int = 256,
    seed: int = 0,
) -> dict[str, float]:
    """Fit ``agent``'s actor mean to (observations, actions) for ``epochs`` passes; returns the
    mean squared error before and after."""
    obs = torch.as_tensor(np.asarray(observations, dtype=np.float32))
    target = torch.as_tensor(np.asarray(actions, dtype=np.float32))
    if obs.ndim != 2 or target.shape != (len(obs), agent.act_dim) or obs.shape[1] != agent.obs_dim:
        raise ValueError(
            f"expected observations (N, {agent.obs_dim}) and actions (N, {agent.act_dim}), "
            f"got {tuple(obs.shape)} and {tuple(target.shape)}"
        )
    if not (torch.isfinite(obs).all() and torch.isfinite(target).all()):
        raise ValueError("behaviour cloning data contain NaN or inf")
    model = agent.model
    model.update_normalizers(
        obs, obs if agent.critic_obs_dim == agent.obs_dim else torch.zeros(0, agent.critic_obs_dim)
    )
    optimizer = torch.optim.Adam(model.actor.parameters(), lr=lr)
    generator = torch.Generator().manual_seed(seed)

    def mse() -> float:
        with torch.no_grad():
            return float(((model.actor(model.obs_normalizer(obs)) - target) ** 2).mean())

    before = mse()
    for _ in range(epochs):
        for idx in torch.randperm(len(obs), generator=generator).split(batch_size):
            loss = ((model.actor(model.obs_normalizer(obs[idx])) - target[idx]) ** 2).mean()
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
    return {"bc_mse_before": before, "bc_mse_after": mse()}

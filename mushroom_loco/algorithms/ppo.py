"""``BatchedPPO``: PPO for N worlds stepped together, with one critic per reward group.

PPO: Schulman et al., "Proximal Policy Optimization Algorithms", 2017, in the form of rsl_rl
(Rudin et al., "Learning to Walk in Minutes Using Massively Parallel Deep RL", CoRL 2021):
clipped surrogate and value loss, time-outs bootstrapped through the reward, the adaptive-KL
learning rate. Multiple critics (one per reward group, each group's advantage normalized over
the batch, then summed with weights) and the defaults follow APEX (Sood et al., "APEX: Action
Priors Enable Efficient Exploration for Skill Imitation on Articulated Robots", 2025, Table 3).

Roles as in rsl_rl: ``RolloutStorage`` holds the buffers and GAE, this agent the models, optimizer
and losses, ``OnPolicyRunner`` the loop. A rollout step reads ``act`` → ``env.step`` →
``process_step``; after T steps ``compute_returns`` then ``update``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch
import torch.nn as nn
from mushroom_rl.core import Agent, MDPInfo

from mushroom_loco.algorithms.checkpoint import (
    CheckpointError,
    load_checkpoint,
    mdp_info_from_state,
    mdp_info_state,
    save_checkpoint,
)
from mushroom_loco.algorithms.networks import ACTIVATIONS, mlp
from mushroom_loco.algorithms.normalization import RunningStandardizer
from mushroom_loco.algorithms.rollout_storage import RolloutStorage

SCHEDULES = ("adaptive", "fixed")
POLICY_KEYS = ("actor.", "log_std", "obs_normalizer.")  # what acting needs of ActorCritic's state


@dataclass(frozen=True)
class PPOConfig:
    """Hyper-parameters of ``BatchedPPO``; defaults are APEX's Table 3."""

    lr: float = field(
        default=1e-3, metadata={"help": "Adam learning rate (the starting value under the adaptive schedule)"}
    )
    schedule: str = field(
        default="adaptive",
        metadata={"help": '"adaptive": rsl_rl\'s KL-driven lr; "fixed": lr stays constant'},
    )
    desired_kl: float = field(
        default=0.01,
        metadata={"help": "adaptive: lr ÷ factor when KL > 2·desired, × factor when KL < desired/2"},
    )
    lr_factor: float = field(default=1.5, metadata={"help": "adaptive: multiplicative lr step"})
    min_lr: float = field(default=1e-5, metadata={"help": "adaptive: lower bound of the lr"})
    max_lr: float = field(default=1e-2, metadata={"help": "adaptive: upper bound of the lr"})
    entropy_coef: float = field(default=0.01, metadata={"help": "weight of the entropy bonus in the loss"})
    clip: float = field(
        default=0.2, metadata={"help": "PPO ratio clip ε, also the value clip of the clipped value loss"}
    )
    value_loss_coef: float = field(
        default=1.0, metadata={"help": "weight of the value loss (averaged over the critics)"}
    )
    clipped_value_loss: bool = field(
        default=True, metadata={"help": "clip V − V_old to ±clip as PPO2 / rsl_rl do"}
    )
    gamma: float = field(default=0.99, metadata={"help": "discount γ"})
    lam: float = field(default=0.95, metadata={"help": "GAE λ"})
    n_epochs: int = field(default=5, metadata={"help": "passes over each rollout"})
    n_minibatches: int = field(
        default=4, metadata={"help": "minibatches per pass (a count: size = T·N // n_minibatches)"}
    )
    actor_hidden: tuple[int, ...] = field(
        default=(512, 256, 128), metadata={"help": "hidden layer sizes of the policy mean MLP"}
    )
    critic_hidden: tuple[int, ...] = field(
        default=(512, 256, 128), metadata={"help": "hidden layer sizes of each critic MLP"}
    )
    activation: str = field(
        default="elu", metadata={"help": "hidden activation of actor and critics (``networks.ACTIVATIONS``)"}
    )
    max_grad_norm: float = field(default=1.0, metadata={"help": "global gradient-norm clip of each step"})
    init_std: float = field(
        default=1.0, metadata={"help": "initial std of the state-independent, learned Gaussian log-std"}
    )
    learn_std: bool = field(
        default=True,
        metadata={"help": "learn the log-std; False keeps init_std (MimicKit's fixed std, DeepMimic's)"},
    )
    reward_group_weights: tuple[float, ...] = field(
        default=(1.0,), metadata={"help": "one per reward group / critic (APEX: (0.5, 0.5))"}
    )
    normalize_observations: bool = field(
        default=True, metadata={"help": "running mean/std of actor and critic inputs"}
    )

    def __post_init__(self) -> None:
        object.__setattr__(self, "actor_hidden", tuple(int(h) for h in self.actor_hidden))
        object.__setattr__(self, "critic_hidden", tuple(int(h) for h in self.critic_hidden))
        object.__setattr__(self, "reward_group_weights", tuple(float(w) for w in self.reward_group_weights))
        positive = ("lr", "desired_kl", "min_lr", "max_lr", "clip", "max_grad_norm", "init_std")
        for name in positive:
            if not getattr(self, name) > 0:
                raise ValueError(f"PPOConfig.{name} must be > 0, got {getattr(self, name)}")
        for name in ("entropy_coef", "value_loss_coef"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"PPOConfig.{name} must be >= 0, got {getattr(self, name)}")
        for name in ("gamma", "lam"):
            if not 0 <= getattr(self, name) <= 1:
                raise ValueError(f"PPOConfig.{name} must be in [0, 1], got {getattr(self, name)}")
        for name in ("n_epochs", "n_minibatches"):
            if getattr(self, name) < 1:
                raise ValueError(f"PPOConfig.{name} must be >= 1, got {getattr(self, name)}")
        if not self.lr_factor > 1:
            raise ValueError(f"PPOConfig.lr_factor must be > 1, got {self.lr_factor}")
        if self.min_lr > self.max_lr:
            raise ValueError(f"PPOConfig.min_lr {self.min_lr} exceeds PPOConfig.max_lr {self.max_lr}")
        if self.schedule not in SCHEDULES:
            raise ValueError(f"PPOConfig.schedule must be one of {SCHEDULES}, got {self.schedule!r}")
        for name in ("actor_hidden", "critic_hidden"):
            if not getattr(self, name) or min(getattr(self, name)) < 1:
                raise ValueError(f"PPOConfig.{name} needs positive layer sizes, got {getattr(self, name)}")
        if not self.reward_group_weights or not all(map(math.isfinite, self.reward_group_weights)):
            raise ValueError(
                "PPOConfig.reward_group_weights needs one finite weight per group, "
                f"got {self.reward_group_weights}"
            )
        ACTIVATIONS.get(self.activation)  # an unknown activation fails here, listing the valid ones

    def to_dict(self) -> dict:
        return asdict(self)


class ActorCritic(nn.Module):
    """Gaussian policy N(μ(s), diag σ²) with learned state-independent log σ, and G critics.

    Inputs are standardized by running statistics (``RunningStandardizer``) when
    ``normalize`` is set, else passed through.
    """

    def __init__(self, obs_dim: int, critic_obs_dim: int, act_dim: int, config: PPOConfig) -> None:
        super().__init__()
        n_groups = len(config.reward_group_weights)
        self.actor = mlp(obs_dim, act_dim, config.actor_hidden, config.activation)
        self.critics = nn.ModuleList(
            mlp(critic_obs_dim, 1, config.critic_hidden, config.activation) for _ in range(n_groups)
        )
        self.log_std = nn.Parameter(
            torch.full((act_dim,), math.log(config.init_std)), requires_grad=config.learn_std
        )
        norm = config.normalize_observations
        self.obs_normalizer = RunningStandardizer(obs_dim) if norm else nn.Identity()
        self.critic_obs_normalizer = RunningStandardizer(critic_obs_dim) if norm else nn.Identity()

    def distribution(self, obs: torch.Tensor) -> torch.distributions.Normal:
        mean = self.actor(self.obs_normalizer(obs))
        return torch.distributions.Normal(mean, self.log_std.exp().expand_as(mean))

    def values(self, critic_obs: torch.Tensor) -> torch.Tensor:
        """(..., G) V_g of every group's critic."""
        x = self.critic_obs_normalizer(critic_obs)
        return torch.cat([critic(x) for critic in self.critics], dim=-1)

    @torch.no_grad()
    def update_normalizers(self, obs: torch.Tensor, critic_obs: torch.Tensor) -> None:
        if isinstance(self.obs_normalizer, RunningStandardizer):
            self.obs_normalizer.update(obs)
            self.critic_obs_normalizer.update(critic_obs)


def _as_tensor(x) -> torch.Tensor:
    return torch.as_tensor(np.asarray(x), dtype=torch.float32)


class BatchedPPO(Agent):
    """PPO on (N, ...) batches with one critic per reward group (APEX's multi-critic PPO).

    Training: ``init_storage``, then per rollout T × (``act``, ``env.step``, ``process_step``),
    ``compute_returns``, ``update`` (``OnPolicyRunner`` does this). Evaluation on one env through
    mushroom-rl's ``Core.evaluate``: ``draw_action`` (the mean when ``deterministic``, else a sample).

    Args:
        mdp_info (MDPInfo): the environment's info (observation and action spaces);
        config (PPOConfig, None): hyper-parameters (APEX's defaults);
        critic_obs_dim (int, None): size of the critic observation; None: the policy observation's;
        seed (int, None): seeds the network initialization, action sampling and minibatch shuffles.
    """

    def __init__(
        self,
        mdp_info: MDPInfo,
        config: PPOConfig | None = None,
        critic_obs_dim: int | None = None,
        seed: int | None = None,
    ) -> None:
        self.config = config or PPOConfig()
        self.obs_dim = int(mdp_info.observation_space.shape[0])
        self.act_dim = int(mdp_info.action_space.shape[0])
        self.critic_obs_dim = self.obs_dim if critic_obs_dim is None else int(critic_obs_dim)
        self.n_groups = len(self.config.reward_group_weights)
        self.seed = int(np.random.SeedSequence().generate_state(1)[0]) if seed is None else int(seed)
        with torch.random.fork_rng(devices=[]):  # seeded initialization, the global RNG untouched
            torch.manual_seed(self.seed)
            self.model = ActorCritic(self.obs_dim, self.critic_obs_dim, self.act_dim, self.config)
        self.lr = self.config.lr
        self.optimizer = torch.optim.Adam(self.model.parameters(), lr=self.lr)
        self.generator = torch.Generator().manual_seed(self.seed)  # action samples and minibatches
        self.group_weights = torch.tensor(self.config.reward_group_weights)
        self.storage: RolloutStorage | None = None
        self.deterministic = False
        self.n_updates = 0
        self._pending: tuple[torch.Tensor, ...] | None = None  # what act() saw, completed by process_step
        super().__init__(mdp_info, None)

    # mushroom-rl interface (one env) ---------------------------------------------------------
    def draw_action(self, state: np.ndarray) -> np.ndarray:
        state = np.asarray(state)
        with torch.no_grad():
            dist = self.model.distribution(_as_tensor(np.atleast_2d(state)))
            action = dist.mean if self.deterministic else self._sample(dist)
        action = action.numpy().astype(float)
        return action[0] if state.ndim == 1 else action

    def episode_start(self) -> None:
        """Nothing to reset: the policy has no memory."""

    def fit(self, dataset: list, **info) -> None:
        raise NotImplementedError("BatchedPPO trains on batched rollouts: use OnPolicyRunner.learn")

    # batched training ------------------------------------------------------------------------
    def init_storage(self, n_worlds: int, n_steps: int) -> None:
        self.storage = RolloutStorage(
            n_steps, n_worlds, self.obs_dim, self.critic_obs_dim, self.act_dim, self.n_groups
        )
        self._pending = None

    def act(self, obs: np.ndarray, critic_obs: np.ndarray | None = None) -> np.ndarray:
        """(N, act_dim) actions sampled for (N, obs_dim) observations; ``critic_obs`` (N, dc)
        defaults to ``obs``. Keeps what the storage needs until ``process_step``."""
        obs_t = _as_tensor(obs)
        critic_t = obs_t if critic_obs is None else _as_tensor(critic_obs)
        with torch.no_grad():
            dist = self.model.distribution(obs_t)
            actions = self._sample(dist)
            log_probs = dist.log_prob(actions).sum(-1)
            values = self.model.values(critic_t)
        self._pending = (obs_t, critic_t, actions, log_probs, dist.mean, dist.stddev, values)
        return actions.numpy().astype(float)

    def process_step(
        self,
        rewards: np.ndarray,
        absorbing: np.ndarray,
        timeouts: np.ndarray,
        timeout_critic_obs: np.ndarray | None = None,
    ) -> None:
        """Store the step of the last ``act``.

        Args:
            rewards (np.ndarray): (N, G) reward of each group ((N,) when G = 1);
            absorbing (np.ndarray): (N,) the step ended in an absorbing state (no bootstrap);
            timeouts (np.ndarray): (N,) the episode reached its horizon;
            timeout_critic_obs (np.ndarray, None): (N, dc) critic observation of the true next
                state (before any reset); needed when a world times out without absorbing there.
        """
        if self._pending is None or self.storage is None:
            raise RuntimeError("process_step needs init_storage and an act() before it")
        n = self.storage.n_worlds
        rewards_t = _as_tensor(rewards).reshape(n, -1)
        if rewards_t.shape[1] != self.n_groups:
            raise ValueError(
                f"got rewards of {rewards_t.shape[1]} groups; "
                f"PPOConfig.reward_group_weights has {self.n_groups}"
            )
        absorbing_t = torch.as_tensor(np.asarray(absorbing, dtype=bool))
        timeouts_t = torch.as_tensor(np.asarray(timeouts, dtype=bool))
        bootstrap = timeouts_t & ~absorbing_t
        if bootstrap.any():
            if timeout_critic_obs is None:
                raise ValueError("worlds timed out: pass timeout_critic_obs to bootstrap their value")
            with torch.no_grad():
                next_values = self.model.values(_as_tensor(timeout_critic_obs)[bootstrap])
            rewards_t[bootstrap] += self.config.gamma * next_values  # r_t ← r_t + γ V(s'_timeout)
        self.storage.add(*self._pending, rewards_t, absorbing_t, timeouts_t)
        self._pending = None

    def compute_returns(self, last_critic_obs: np.ndarray) -> None:
        """GAE of the full rollout, bootstrapped from the critic observation after its last step."""
        with torch.no_grad():
            last_values = self.model.values(_as_tensor(last_critic_obs))
        self.storage.compute_returns(last_values, self.config.gamma, self.config.lam)

    def update(self) -> dict[str, float]:
        """PPO epochs over the stored rollout; returns mean policy/value loss, entropy, KL and the lr."""
        cfg, storage = self.config, self.storage
        advantages = storage.policy_advantages(self.group_weights).reshape(-1)
        obs, critic_obs = storage.flat("obs"), storage.flat("critic_obs")
        actions, old_log_probs = storage.flat("actions"), storage.flat("log_probs")
        old_means, old_stds = storage.flat("action_means"), storage.flat("action_stds")
        old_values, returns = storage.flat("values"), storage.flat("returns")
        sums = dict.fromkeys(("policy_loss", "value_loss", "entropy", "kl"), 0.0)
        n_batches = 0
        for idx in storage.minibatches(cfg.n_minibatches, cfg.n_epochs, self.generator):
            dist = self.model.distribution(obs[idx])
            mean, std = dist.mean, dist.stddev
            with torch.no_grad():  # KL(π_old ‖ π) of diagonal Gaussians, summed over action dims
                old_std, old_mean = old_stds[idx], old_means[idx]
                # KL = Σ log(σ/σ_old) + (σ_old² + (μ_old − μ)²) / (2σ²) − 1/2
                kl_terms = torch.log(std / old_std) + (old_std**2 + (old_mean - mean) ** 2) / (2 * std**2)
                kl = (kl_terms - 0.5).sum(-1).mean().item()
            if cfg.schedule == "adaptive":
                self._adapt_lr(kl)
            sums["kl"] += kl  # logged under both schedules: what a fixed lr does to the policy per update
            log_probs = dist.log_prob(actions[idx]).sum(-1)
            entropy = dist.entropy().sum(-1).mean()
            ratio = torch.exp(log_probs - old_log_probs[idx])  # π(a|s) / π_old(a|s)
            adv = advantages[idx]
            surrogate = torch.max(-adv * ratio, -adv * ratio.clamp(1 - cfg.clip, 1 + cfg.clip)).mean()

            values, target = self.model.values(critic_obs[idx]), returns[idx]
            if cfg.clipped_value_loss:
                v_old = old_values[idx]
                v_clipped = v_old + (values - v_old).clamp(-cfg.clip, cfg.clip)
                value_loss = torch.max((values - target) ** 2, (v_clipped - target) ** 2).mean()
            else:
                value_loss = ((values - target) ** 2).mean()  # mean over samples and the G critics

            loss = surrogate + cfg.value_loss_coef * value_loss - cfg.entropy_coef * entropy
            self.optimizer.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(self.model.parameters(), cfg.max_grad_norm)
            self.optimizer.step()
            sums["policy_loss"] += surrogate.item()
            sums["value_loss"] += value_loss.item()
            sums["entropy"] += entropy.item()
            n_batches += 1
        # statistics for the next rollout: after the epochs, so the stored log π_old stays exact
        self.model.update_normalizers(obs, critic_obs)
        storage.clear()
        self.n_updates += 1
        log = {name: value / n_batches for name, value in sums.items()}
        log.update(lr=self.lr, action_std=float(self.model.log_std.detach().exp().mean()))
        return log

    def _adapt_lr(self, kl: float) -> None:
        """rsl_rl's schedule: lr ÷ factor if KL > 2·desired, × factor if KL < desired / 2."""
        cfg = self.config
        if kl > 2.0 * cfg.desired_kl:
            self.lr = max(cfg.min_lr, self.lr / cfg.lr_factor)
        elif 0.0 < kl < 0.5 * cfg.desired_kl:
            self.lr = min(cfg.max_lr, self.lr * cfg.lr_factor)
        for group in self.optimizer.param_groups:
            group["lr"] = self.lr

    def _sample(self, dist: torch.distributions.Normal) -> torch.Tensor:
        return dist.mean + dist.stddev * torch.randn(dist.mean.shape, generator=self.generator)

    # saving ----------------------------------------------------------------------------------
    def save(self, path: str | Path, policy_only: bool = False) -> Path:
        """Write every state (networks, normalizers, optimizer, lr, sampling RNG, config) to a
        checkpoint that loads with ``torch.load(weights_only=True)``; the rollout storage is not saved.
        ``policy_only``: a deployment file (the model zoo's): the actor, its observation normalizer
        and log σ, no critics or optimizer (a fraction of the size; it acts but cannot train on)."""
        if policy_only:
            return save_checkpoint(
                path,
                {
                    "agent_class": type(self).__name__,
                    "mdp_info": mdp_info_state(self.mdp_info),
                    "config": self.config.to_dict(),
                    "critic_obs_dim": self.critic_obs_dim,
                    "seed": self.seed,
                    "policy": {k: v for k, v in self.model.state_dict().items() if k.startswith(POLICY_KEYS)},
                },
            )
        return save_checkpoint(
            path,
            {
                "agent_class": type(self).__name__,
                "mdp_info": mdp_info_state(self.mdp_info),
                "config": self.config.to_dict(),
                "critic_obs_dim": self.critic_obs_dim,
                "seed": self.seed,
                "model": self.model.state_dict(),
                "optimizer": self.optimizer.state_dict(),
                "lr": self.lr,
                "generator": self.generator.get_state(),
                "n_updates": self.n_updates,
                "deterministic": self.deterministic,
            },
        )

    def start_policy_from(self, path: str | Path) -> None:
        """Start from another agent's policy (actor, its observation normalizer, log σ; e.g. a
        flat-ground policy continued on terrain): critics and optimizer stay fresh. The policy
        observations must match in size; a mismatch is a CheckpointError naming the shapes."""
        source = BatchedPPO.load(path).model.state_dict()
        own = self.model.state_dict()
        policy = {k: v for k, v in source.items() if k.startswith(POLICY_KEYS)}
        wrong = [
            f"{k}: {tuple(v.shape)} here, {tuple(own[k].shape)} wanted"
            for k, v in policy.items()
            if own[k].shape != v.shape
        ]
        if wrong:
            raise CheckpointError(f"{path}: its policy does not fit this agent ({'; '.join(wrong)})")
        self.model.load_state_dict(policy, strict=False)

    @classmethod
    def load(cls, path: str | Path) -> BatchedPPO:
        """Rebuild a saved agent; call ``init_storage`` before training it further."""
        payload = load_checkpoint(path, cls.__name__)
        agent = cls(
            mdp_info_from_state(payload["mdp_info"]),
            PPOConfig(**payload["config"]),
            critic_obs_dim=payload["critic_obs_dim"],
            seed=payload["seed"],
        )
        if "policy" in payload:  # a deployment file: the actor part only
            missing, _ = agent.model.load_state_dict(payload["policy"], strict=False)
            if any(key.startswith(POLICY_KEYS) for key in missing):
                raise CheckpointError(f"{path}: the policy file lacks {sorted(missing)}")
            return agent
        agent.model.load_state_dict(payload["model"])
        agent.optimizer.load_state_dict(payload["optimizer"])
        agent.lr = payload["lr"]
        agent.generator.set_state(payload["generator"])
        agent.n_updates = payload["n_updates"]
        agent.deterministic = payload["deterministic"]
        return agent

"""The adversarial reward model shared by GAIL, GAILfO, VAIL and VAILfO: which features the
discriminator sees, how it trains against the expert, and the reward it hands the policy.

Loss (seed 002, 3.4-3.5; reference/algorithms.md): binary cross-entropy with logits, expert
label 1, policy label 0, minus ``entropy_coef`` × the Bernoulli entropy of D, plus the
discriminator's regularizer (the VDB's β(KL − I_c)). Reward r = −log(1 − D(x) + 1e-8).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np
import torch
import torch.nn.functional as F

from mushroom_loco.algorithms.discriminators import Discriminator, VariationalDiscriminator


@dataclass(frozen=True)
class DiscriminatorConfig:
    """Hyper-parameters of the discriminator and of how its reward is used.

    hidden, activation: MLP layers; lr: Adam learning rate (thesis 5e-5); batch_size: samples per
    step, half expert, half policy (thesis ~2048); n_epochs: passes over the policy data per
    update; fit_every: train on every k-th policy fit (thesis 3); entropy_coef: Bernoulli-entropy
    bonus (1e-3); label_noise: labels drawn from [1 − ε, 1] (expert) and [0, ε] (policy);
    env_reward_fraction: w in r = (1 − w) r_imitation + w r_env. Variational only: z_size (128),
    info_constraint I_c (1 straight, 0.1 for 8 directions), beta_0 (0.1), beta_lr (1e-5).
    """

    hidden: tuple[int, ...] = field(
        default=(512, 256),
        metadata={"help": "hidden layer sizes of the discriminator MLP (variational: of its encoder)"},
    )
    activation: str = field(
        default="tanh", metadata={"help": "activation of the hidden layers (networks.ACTIVATIONS)"}
    )
    lr: float = field(default=5e-5, metadata={"help": "Adam learning rate (thesis 5e-5)"})
    batch_size: int = field(
        default=2048, metadata={"help": "samples per step, half expert, half policy (thesis ~2048)"}
    )
    n_epochs: int = field(
        default=1, metadata={"help": "passes over the policy data per discriminator update"}
    )
    fit_every: int = field(
        default=3, metadata={"help": "train the discriminator on every k-th policy fit (thesis 3)"}
    )
    entropy_coef: float = field(
        default=1e-3, metadata={"help": "weight of the Bernoulli-entropy bonus in the discriminator loss"}
    )
    label_noise: float = field(
        default=0.0,
        metadata={"help": "ε: labels drawn from [1 − ε, 1] (expert) and [0, ε] (policy); 0: hard labels"},
    )
    env_reward_fraction: float = field(
        default=0.0, metadata={"help": "w in r = (1 − w) r_imitation + w r_env; 0: imitation reward only"}
    )
    z_size: int = field(default=128, metadata={"help": "variational only: size of the bottleneck z"})
    info_constraint: float = field(
        default=1.0,
        metadata={"help": "variational only: information constraint I_c (1 straight, 0.1 for 8 directions)"},
    )
    beta_0: float = field(
        default=0.1, metadata={"help": "variational only: initial Lagrange multiplier β of the bottleneck"}
    )
    beta_lr: float = field(default=1e-5, metadata={"help": "variational only: step size of β's dual update"})

    def __post_init__(self) -> None:
        object.__setattr__(self, "hidden", tuple(int(h) for h in self.hidden))
        checks = {
            "lr": self.lr > 0,
            "batch_size": self.batch_size >= 2,
            "n_epochs": self.n_epochs >= 1,
            "fit_every": self.fit_every >= 1,
            "entropy_coef": self.entropy_coef >= 0,
            "label_noise": 0 <= self.label_noise < 0.5,
            "env_reward_fraction": 0 <= self.env_reward_fraction <= 1,
            "info_constraint": self.info_constraint >= 0,
            "beta_0": self.beta_0 >= 0,
        }
        bad = [name for name, ok in checks.items() if not ok]
        if bad:
            raise ValueError(
                f"invalid discriminator options {bad}: lr > 0, batch_size >= 2, n_epochs >= 1, "
                "fit_every >= 1, entropy_coef >= 0, 0 <= label_noise < 0.5, "
                "0 <= env_reward_fraction <= 1, info_constraint >= 0, beta_0 >= 0"
            )

    def to_dict(self) -> dict:
        return asdict(self)


class TransitionFeatures:
    """Discriminator inputs: (s[mask], a) for state-action variants, (s[mask], s'[mask]) for fO."""

    def __init__(self, obs_dim: int, act_dim: int, state_only: bool, mask: np.ndarray | None = None) -> None:
        mask = np.ones(obs_dim, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        if mask.shape != (obs_dim,) or not mask.any():
            raise ValueError(
                f"observation mask must be a bool array of shape ({obs_dim},) with a True entry, "
                f"got shape {mask.shape}"
            )
        self.mask = mask
        self.state_only = state_only
        n_obs = int(mask.sum())
        self.size = 2 * n_obs if state_only else n_obs + act_dim

    def __call__(self, states: np.ndarray, actions: np.ndarray | None, next_states: np.ndarray) -> np.ndarray:
        second = next_states[:, self.mask] if self.state_only else actions
        if second is None:
            raise ValueError("state-action imitation needs actions; the demonstrations have none")
        return np.concatenate([states[:, self.mask], second], axis=1).astype(np.float32)


def imitation_reward(logits: torch.Tensor) -> torch.Tensor:
    """r = −log(1 − D + 1e-8), D = sigmoid(logits): large where the policy looks like the expert."""
    return -torch.log(1.0 - torch.sigmoid(logits) + 1e-8)


def bernoulli_entropy(logits: torch.Tensor) -> torch.Tensor:
    """H(Bernoulli(sigmoid(l))) = −p log p − (1 − p) log(1 − p), stable in the logits."""
    p = torch.sigmoid(logits)
    return -(p * F.logsigmoid(logits) + (1.0 - p) * F.logsigmoid(-logits))


class AdversarialRewardModel:
    """Owns the discriminator and its optimizer; trains it and turns inputs into rewards."""

    def __init__(self, n_input: int, config: DiscriminatorConfig, variational: bool) -> None:
        self.config = config
        kwargs = dict(hidden=config.hidden, activation=config.activation)
        if variational:
            self.discriminator = VariationalDiscriminator(
                n_input,
                z_size=config.z_size,
                info_constraint=config.info_constraint,
                beta_0=config.beta_0,
                beta_lr=config.beta_lr,
                **kwargs,
            )
        else:
            self.discriminator = Discriminator(n_input, **kwargs)
        self.optimizer = torch.optim.Adam(self.discriminator.parameters(), lr=config.lr)

    def loss(self, logits: torch.Tensor, labels: torch.Tensor, kl: torch.Tensor) -> torch.Tensor:
        bce = F.binary_cross_entropy_with_logits(logits, labels)
        entropy = bernoulli_entropy(logits).mean()
        return bce - self.config.entropy_coef * entropy + self.discriminator.regularizer(kl)

    def labels(self, n_expert: int, n_policy: int, rng: np.random.Generator) -> torch.Tensor:
        eps = self.config.label_noise
        expert = 1.0 - rng.uniform(0.0, eps, n_expert) if eps else np.ones(n_expert)
        policy = rng.uniform(0.0, eps, n_policy) if eps else np.zeros(n_policy)
        return torch.as_tensor(np.concatenate([expert, policy]), dtype=torch.float32)

    def train(self, policy_inputs: np.ndarray, expert_inputs: np.ndarray, rng: np.random.Generator) -> dict:
        """``n_epochs`` passes over the policy data, each minibatch paired with as many expert samples."""
        policy_t = torch.as_tensor(policy_inputs)
        expert_t = torch.as_tensor(expert_inputs)
        self.discriminator.standardizer.update(torch.cat([policy_t, expert_t]))
        half = max(1, min(self.config.batch_size // 2, len(policy_t)))
        losses, kls = [], []
        for _ in range(self.config.n_epochs):
            order = rng.permutation(len(policy_t))
            for start in range(0, len(order), half):
                idx = order[start : start + half]
                expert_idx = rng.integers(len(expert_t), size=len(idx))
                batch = torch.cat([expert_t[expert_idx], policy_t[idx]])
                logits, kl = self.discriminator(batch, sample=True)
                loss = self.loss(logits, self.labels(len(idx), len(idx), rng), kl)
                self.optimizer.zero_grad()
                loss.backward()
                self.optimizer.step()
                kl_mean = float(kl.detach().mean())
                self.discriminator.dual_update(kl_mean)
                losses.append(float(loss.detach()))
                kls.append(kl_mean)
        return {
            "disc_loss": float(np.mean(losses)),
            "disc_kl": float(np.mean(kls)),
            **self.accuracy(
                policy_inputs,
                expert_inputs[rng.integers(len(expert_inputs), size=min(len(expert_inputs), 4096))],
            ),
        }

    @torch.no_grad()
    def accuracy(self, policy_inputs: np.ndarray, expert_inputs: np.ndarray) -> dict:
        expert_logits, _ = self.discriminator(torch.as_tensor(expert_inputs), sample=False)
        policy_logits, _ = self.discriminator(torch.as_tensor(policy_inputs), sample=False)
        return {
            "disc_acc_expert": float((expert_logits > 0).float().mean()),
            "disc_acc_policy": float((policy_logits < 0).float().mean()),
            "beta": self.discriminator.beta,
        }

    @torch.no_grad()
    def reward(self, inputs: np.ndarray) -> np.ndarray:
        logits, _ = self.discriminator(torch.as_tensor(inputs), sample=False)
        return imitation_reward(logits).numpy().astype(np.float64)

    def state_dict(self) -> dict:
        return {"discriminator": self.discriminator.state_dict(), "optimizer": self.optimizer.state_dict()}

    def load_state_dict(self, state: dict) -> None:
        self.discriminator.load_state_dict(state["discriminator"])
        self.optimizer.load_state_dict(state["optimizer"])

"""``DiscriminatorConfig``: every choice of the adversarial component as one typed, flat record,
so a method is a set of values (``presets.py``) and an experiment exposes them as options.

The parts it selects (see ``component.py``): the loss (``LOSSES``), its regularizers (Bernoulli
entropy, gradient penalty on normalized inputs, logit regularization, weight decay, the VDB
bottleneck), the reward (``REWARDS``), the input normalizer (``NORMALIZERS``) and how its
statistics are counted, the agent-sample replay buffer, and the discriminator's strength (steps
per update, how often it trains).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

from mushroom_loco.algorithms.adversarial.losses import GRADIENT_PENALTY_TARGETS, LOSSES
from mushroom_loco.algorithms.adversarial.rewards import REWARDS
from mushroom_loco.algorithms.normalization import NORMALIZERS

STATISTICS = ("once", "every_fit")


@dataclass(frozen=True)
class DiscriminatorConfig:
    """Hyper-parameters of the adversarial component; the defaults are the thesis's GAIL family
    with the two fixes of issue 14 (``clip_actions``, ``statistics="once"``). The
    discriminator's strength is set by ``fit_every`` (update ratio), ``n_epochs`` and ``max_steps``
    (steps per update) and ``grad_penalty``; a cap of 4 steps per 2000-sample fit made GAIL on the
    point mass *worse* (too weak a discriminator: score 0.3-0.4 instead of 1.0 over 144 k steps),
    so the GAIL family has no cap by default."""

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
    max_steps: int = field(
        default=0,
        metadata={
            "help": "at most this many Adam steps per discriminator update (0: no cap): its strength "
            "against the policy"
        },
    )
    fit_every: int = field(
        default=3, metadata={"help": "train the discriminator on every k-th policy fit (thesis 3)"}
    )
    loss: str = field(
        default="bce", metadata={"help": "bce (GAIL, MimicKit AMP, ADD) or least_squares (AMP, Peng 2021)"}
    )
    entropy_coef: float = field(
        default=1e-3, metadata={"help": "weight of the Bernoulli-entropy bonus in the discriminator loss"}
    )
    label_noise: float = field(
        default=0.0,
        metadata={"help": "ε: labels drawn from [1 − ε, 1] (expert) and [0, ε] (policy); 0: hard labels"},
    )
    grad_penalty: float = field(
        default=0.0, metadata={"help": "weight of E‖∇_x D‖² on normalized inputs (AMP 10, ADD 2)"}
    )
    grad_penalty_on: str = field(
        default="expert", metadata={"help": "samples the gradient penalty is taken on: expert, agent or both"}
    )
    logit_reg: float = field(
        default=0.0,
        metadata={"help": "weight of ‖W_out‖², the output layer's squared weights (MimicKit 0.01)"},
    )
    weight_decay: float = field(
        default=0.0, metadata={"help": "weight of Σ‖W‖² over all layers' weights (MimicKit 1e-4)"}
    )
    reward: str = field(
        default="log_one_minus",
        metadata={"help": "log_one_minus −log(1−D+1e-8), clipped_log −log(max(1−D, 1e-4)), least_squares"},
    )
    reward_scale: float = field(default=1.0, metadata={"help": "factor on the style reward (AMP, ADD 2)"})
    normalizer: str = field(
        default="running", metadata={"help": "input normalizer: running (mean/std), mean_abs (ADD), none"}
    )
    statistics: str = field(
        default="once",
        metadata={
            "help": "once: each sample enters the normalizer once; every_fit: all expert rows re-added at "
            "every update (before issue 14)"
        },
    )
    clip_actions: bool = field(
        default=True,
        metadata={"help": "state-action features use the action the env applied (clipped to its space)"},
    )
    replay_size: int = field(
        default=0, metadata={"help": "agent samples kept for the discriminator (0: the current fit's only)"}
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
            "lr > 0": self.lr > 0,
            "batch_size >= 2": self.batch_size >= 2,
            "n_epochs >= 1": self.n_epochs >= 1,
            "max_steps >= 0": self.max_steps >= 0,
            "fit_every >= 1": self.fit_every >= 1,
            "entropy_coef >= 0": self.entropy_coef >= 0,
            "0 <= label_noise < 0.5": 0 <= self.label_noise < 0.5,
            "grad_penalty >= 0": self.grad_penalty >= 0,
            "logit_reg >= 0": self.logit_reg >= 0,
            "weight_decay >= 0": self.weight_decay >= 0,
            "reward_scale > 0": self.reward_scale > 0,
            "replay_size >= 0": self.replay_size >= 0,
            "0 <= env_reward_fraction <= 1": 0 <= self.env_reward_fraction <= 1,
            "info_constraint >= 0": self.info_constraint >= 0,
            "beta_0 >= 0": self.beta_0 >= 0,
            f"loss in {LOSSES.names()}": self.loss in LOSSES,
            f"reward in {REWARDS.names()}": self.reward in REWARDS,
            f"normalizer in {tuple(NORMALIZERS)}": self.normalizer in NORMALIZERS,
            f"statistics in {STATISTICS}": self.statistics in STATISTICS,
            f"grad_penalty_on in {GRADIENT_PENALTY_TARGETS}": self.grad_penalty_on
            in GRADIENT_PENALTY_TARGETS,
        }
        bad = [rule for rule, ok in checks.items() if not ok]
        if bad:
            raise ValueError(f"invalid discriminator options: expected {', '.join(bad)}")

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, values: dict) -> DiscriminatorConfig:
        """A saved config; fields added after it was written take the values of before they
        existed (``LEGACY``), so an old checkpoint keeps training as it did."""
        return cls(**{**LEGACY, **values})


# What the fields added by issue 14 must be to behave as before it (old checkpoints, the records).
LEGACY = dict(max_steps=0, statistics="every_fit", clip_actions=False)

"""The policy optimizers the imitation agents run on: mushroom-rl's TRPO and PPO, built from
typed hyper-parameters, with state that saves and loads under ``torch.load(weights_only=True)``.

mushroom-rl 1.10.1 pickles whole optimizers in ``Agent.save``, which torch ≥ 2.6 refuses to
load; here only state dicts and tensors are stored, and the agent is rebuilt from its config.
Defaults follow the thesis: TRPO, max KL 5e-3, 25 CG steps, entropy 1e-3,
networks [512, 256], critic lr 1e-4, GAE λ 0.95.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import numpy as np
import torch
import torch.nn.functional as F
from mushroom_rl.algorithms.actor_critic import PPO, TRPO
from mushroom_rl.core import Agent, MDPInfo
from mushroom_rl.policy import GaussianTorchPolicy

from mushroom_loco.algorithms.networks import MLPNetwork
from mushroom_loco.algorithms.normalization import RunningStandardizer
from mushroom_loco.registry import Registry

THESIS_STD_FLOOR = 0.1  # imitation_lib's Standardizer: std = sqrt(max(var, 1e-2))

# kind -> builder(mdp_info, policy, critic_params, critic_fit_params, config)
POLICY_OPTIMIZERS: Registry[Callable[..., Agent]] = Registry("policy optimizer")


@dataclass(frozen=True)
class PolicyOptimizerConfig:
    """Hyper-parameters of the policy optimizer.

    kind: "trpo" or "ppo"; actor_hidden / critic_hidden: layer sizes; activation: of hidden
    layers; std_0: initial policy standard deviation; lam: GAE λ; critic_lr, critic_batch_size,
    critic_epochs: critic regression per fit; ent_coeff: entropy bonus. TRPO: max_kl, n_epochs_cg,
    n_epochs_line_search, cg_damping. PPO: actor_lr, ppo_epochs, ppo_batch_size, eps_ppo.
    """

    kind: str = field(
        default="trpo", metadata={"help": "policy optimizer, mushroom-rl's trpo or ppo (POLICY_OPTIMIZERS)"}
    )
    actor_hidden: tuple[int, ...] = field(
        default=(512, 256), metadata={"help": "hidden layer sizes of the Gaussian policy's mean MLP"}
    )
    critic_hidden: tuple[int, ...] = field(
        default=(512, 256), metadata={"help": "hidden layer sizes of the value-function MLP"}
    )
    activation: str = field(
        default="tanh",
        metadata={"help": "activation of the hidden layers of policy and critic (networks.ACTIVATIONS)"},
    )
    std_0: float = field(default=1.0, metadata={"help": "initial standard deviation of the Gaussian policy"})
    lam: float = field(default=0.95, metadata={"help": "GAE λ"})
    critic_lr: float = field(default=1e-4, metadata={"help": "Adam learning rate of the critic"})
    critic_batch_size: int = field(default=64, metadata={"help": "minibatch size of the critic regression"})
    critic_epochs: int = field(
        default=10, metadata={"help": "passes of the critic regression over each fit's data"}
    )
    ent_coeff: float = field(default=1e-3, metadata={"help": "weight of the policy's entropy bonus"})
    max_kl: float = field(default=5e-3, metadata={"help": "TRPO: KL bound of each policy update"})
    n_epochs_cg: int = field(default=25, metadata={"help": "TRPO: conjugate-gradient iterations per update"})
    n_epochs_line_search: int = field(
        default=10, metadata={"help": "TRPO: backtracking line-search steps per update"}
    )
    cg_damping: float = field(
        default=1e-2, metadata={"help": "TRPO: damping added to the Fisher-vector products"}
    )
    actor_lr: float = field(default=3e-4, metadata={"help": "PPO: Adam learning rate of the policy"})
    ppo_epochs: int = field(
        default=10, metadata={"help": "PPO: passes of the policy update over each fit's data"}
    )
    ppo_batch_size: int = field(default=64, metadata={"help": "PPO: minibatch size of the policy update"})
    eps_ppo: float = field(default=0.2, metadata={"help": "PPO: clip ε of the probability ratio"})
    standardize: bool = field(
        default=False,
        metadata={
            "help": "one running standardizer shared by policy and critic inputs, updated on each fit's "
            "states (the thesis's code; std floored at 0.1, no clipping)"
        },
    )

    def __post_init__(self) -> None:
        POLICY_OPTIMIZERS.get(self.kind)  # an unknown kind fails here, listing the valid ones
        object.__setattr__(self, "actor_hidden", tuple(int(h) for h in self.actor_hidden))
        object.__setattr__(self, "critic_hidden", tuple(int(h) for h in self.critic_hidden))

    def to_dict(self) -> dict:
        return asdict(self)


def build_policy_optimizer(mdp_info: MDPInfo, config: PolicyOptimizerConfig) -> Agent:
    """A fresh mushroom-rl TRPO or PPO agent with MLP actor and critic."""
    obs_shape = mdp_info.observation_space.shape
    act_shape = mdp_info.action_space.shape
    shared = {}
    if config.standardize:  # the same module object in both networks: one set of statistics
        shared["standardizer"] = RunningStandardizer(obs_shape[0], eps=THESIS_STD_FLOOR**2, clip=float("inf"))
    policy = GaussianTorchPolicy(
        MLPNetwork,
        obs_shape,
        act_shape,
        std_0=config.std_0,
        hidden=config.actor_hidden,
        activation=config.activation,
        **shared,
    )
    critic_params = dict(
        network=MLPNetwork,
        input_shape=obs_shape,
        output_shape=(1,),
        hidden=config.critic_hidden,
        activation=config.activation,
        output_gain=1.0,
        **shared,
        loss=F.mse_loss,
        batch_size=config.critic_batch_size,
        optimizer={"class": torch.optim.Adam, "params": {"lr": config.critic_lr}},
    )
    critic_fit = {"n_epochs": config.critic_epochs}
    return POLICY_OPTIMIZERS.get(config.kind)(mdp_info, policy, critic_params, critic_fit, config)


class CachedFisherTRPO(TRPO):
    """mushroom-rl's TRPO with the KL's gradient graph built once per fit.

    The policy's parameters stay put through the conjugate gradient's 25 Fisher-vector products and
    the line search's first one, so each product is one backward pass through that graph instead
    of a forward pass, the KL and two backward passes anew: the same arithmetic on the same values
    (the thesis's curves replay), in 0.6 of the time of a fit's dominant cost (62 → 38 ms a product).
    """

    _kl_gradient = None  # (obs, the flat ∇KL with its graph) during one fit's products

    def _fisher_vector_product_t(self, p, obs, old_pol_dist):
        if self._kl_gradient is None or self._kl_gradient[0] is not obs:
            kl = self._compute_kl(obs, old_pol_dist)
            grads = torch.autograd.grad(kl, self.policy.parameters(), create_graph=True)
            self._kl_gradient = (obs, torch.cat([grad.view(-1) for grad in grads]))
        kl_v = torch.sum(self._kl_gradient[1] * p)
        grads_v = torch.autograd.grad(kl_v, self.policy.parameters(), retain_graph=True)
        flat_grad_grad_kl = torch.cat([grad.contiguous().view(-1) for grad in grads_v]).data
        return flat_grad_grad_kl + p * self._cg_damping()

    def _line_search(self, *args) -> None:
        try:  # its first product is at the conjugate gradient's parameters, then they move
            super()._line_search(*args)
        finally:
            self._kl_gradient = None


def _trpo(
    mdp_info: MDPInfo,
    policy: GaussianTorchPolicy,
    critic_params: dict,
    critic_fit: dict,
    config: PolicyOptimizerConfig,
) -> TRPO:
    return CachedFisherTRPO(
        mdp_info,
        policy,
        critic_params,
        ent_coeff=config.ent_coeff,
        max_kl=config.max_kl,
        lam=config.lam,
        n_epochs_line_search=config.n_epochs_line_search,
        n_epochs_cg=config.n_epochs_cg,
        cg_damping=config.cg_damping,
        critic_fit_params=critic_fit,
    )


def _ppo(
    mdp_info: MDPInfo,
    policy: GaussianTorchPolicy,
    critic_params: dict,
    critic_fit: dict,
    config: PolicyOptimizerConfig,
) -> PPO:
    return PPO(
        mdp_info,
        policy,
        actor_optimizer={"class": torch.optim.Adam, "params": {"lr": config.actor_lr}},
        critic_params=critic_params,
        n_epochs_policy=config.ppo_epochs,
        batch_size=config.ppo_batch_size,
        eps_ppo=config.eps_ppo,
        lam=config.lam,
        ent_coeff=config.ent_coeff,
        critic_fit_params=critic_fit,
    )


POLICY_OPTIMIZERS.register("trpo", _trpo)
POLICY_OPTIMIZERS.register("ppo", _ppo)


def shared_standardizer(agent: Agent) -> RunningStandardizer | None:
    """The standardizer policy and critic share (``PolicyOptimizerConfig.standardize``), or None."""
    return getattr(agent.policy._mu.model.network, "standardizer", None)


def update_standardizer(agent: Agent, states: np.ndarray) -> None:
    """Add a fit's states to the shared standardizer's statistics (nothing without one)."""
    standardizer = shared_standardizer(agent)
    if standardizer is not None:
        standardizer.update(torch.as_tensor(np.asarray(states)))


def policy_optimizer_state(agent: Agent) -> dict:
    """Networks and optimizer states as tensors/primitives (loads with weights_only=True)."""
    state = {
        "actor": agent.policy._mu.model.network.state_dict(),
        "log_sigma": agent.policy._log_sigma.detach().clone(),
        "critic": agent._V.model.network.state_dict(),
        "critic_optimizer": agent._V.model._optimizer.state_dict(),
        "iteration": int(agent._iter),
    }
    if isinstance(agent, PPO):
        state["actor_optimizer"] = agent._optimizer.state_dict()
    return state


def load_policy_optimizer_state(agent: Agent, state: dict) -> None:
    agent.policy._mu.model.network.load_state_dict(state["actor"])
    agent.policy._log_sigma.data.copy_(state["log_sigma"])
    agent._V.model.network.load_state_dict(state["critic"])
    agent._V.model._optimizer.load_state_dict(state["critic_optimizer"])
    agent._iter = int(state["iteration"])
    if isinstance(agent, PPO):
        agent._optimizer.load_state_dict(state["actor_optimizer"])


def mean_action(agent: Agent, obs: np.ndarray) -> np.ndarray:
    """The policy's mean action (deterministic evaluation), batched or single."""
    with torch.no_grad():
        return np.asarray(agent.policy._mu(np.asarray(obs, dtype=np.float32)))


@torch.no_grad()
def sample_gaussian_policy(policy: GaussianTorchPolicy, states: np.ndarray) -> np.ndarray:
    """μ(s) + σ ⊙ ε for a batch (N, obs_dim): the numbers mushroom-rl's
    ``GaussianTorchPolicy.draw_action`` draws (it samples ε ~ N(0, I) of the same shape from
    torch's generator and applies the diagonal Cholesky factor), without building a
    MultivariateNormal per call."""
    mean = policy._mu(torch.as_tensor(states, dtype=torch.float32), output_tensor=True)
    eps = torch.empty_like(mean).normal_()
    return (mean + torch.exp(policy._log_sigma) * eps).numpy()

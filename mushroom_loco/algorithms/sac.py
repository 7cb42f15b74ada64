"""Soft actor-critic (Haarnoja et al. 2018, the automatic-temperature version) as a mushroom-rl
``Agent`` for one env (``Core``) or N batched worlds (``VectorCore``), the off-policy learner of
``dac.py``. One file, rsl_rl style: config, networks, replay buffer, the update.

Off-policy data is stored once and used many times: each fit adds its transitions to the replay
buffer and takes ``updates_per_step`` gradient steps per transition added (once ``warmup``
transitions are stored; before, actions are uniform in the action box). Rewards come from the
dataset, or, when a ``reward_model(states, actions, next_states)`` is set, are computed when a
minibatch is drawn — the current discriminator's opinion of old transitions, as DAC needs.

Episodes that end by a fall (``absorbing``) do not bootstrap; time-outs (``last`` without
``absorbing``) do, from the stored next state. With ``absorbing_state=True`` falls lead instead into
an absorbing state (DAC, Kostrikov et al. 2019): observations get an indicator column (0 on real
states), a fall's transition (s, a, s_abs) and the absorbing self-loop (s_abs, a, s_abs) are stored
as non-terminal, so what falling is worth is learned from the reward of being absorbed.
"""

from __future__ import annotations

import copy
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np
import torch
from mushroom_rl.core import Agent, MDPInfo
from mushroom_rl.utils.dataset import parse_dataset

from mushroom_loco.algorithms.checkpoint import (
    CheckpointError,
    load_checkpoint,
    mdp_info_from_state,
    mdp_info_state,
    save_checkpoint,
)
from mushroom_loco.algorithms.networks import mlp
from mushroom_loco.utils.memory import check_fits

ABSORBING_VALUES = ("learned", "exact")
# the agents whose files ``SAC.load`` reads (DAC's forms add only a discriminator, not saved)
SAC_FAMILY = ("SAC", "DAC", "DACfO", "VDAC", "VDACfO")
ABSORBING_SAMPLES = 64  # actions drawn at the absorbing state for its entropy term


@dataclass(frozen=True)
class SACConfig:
    """SAC's settings; the defaults are the paper's (256-256 ReLU nets, Adam 3e-4, batch 256,
    τ 0.005, target entropy −|A|)."""

    actor_hidden: tuple[int, ...] = field(default=(256, 256), metadata={"help": "actor hidden layer sizes"})
    critic_hidden: tuple[int, ...] = field(
        default=(256, 256), metadata={"help": "hidden sizes of each Q net"}
    )
    activation: str = field(default="relu", metadata={"help": "activation of the hidden layers"})
    lr: float = field(default=3e-4, metadata={"help": "Adam learning rate of actor, critics and temperature"})
    batch_size: int = field(default=256, metadata={"help": "transitions per gradient step"})
    tau: float = field(default=0.005, metadata={"help": "Polyak rate of the target critics"})
    replay_size: int = field(default=1_000_000, metadata={"help": "transitions the replay buffer keeps"})
    warmup: int = field(
        default=5_000,
        metadata={"help": "transitions stored (uniform random actions) before the first update"},
    )
    updates_per_step: float = field(default=1.0, metadata={"help": "gradient steps per transition added"})
    init_temperature: float = field(default=0.1, metadata={"help": "initial entropy temperature α"})
    target_entropy_per_dim: float = field(
        default=-1.0, metadata={"help": "target entropy per action dimension (−1: SAC's −|A|)"}
    )
    absorbing_value: str = field(
        default="learned",
        metadata={
            "help": "learned (DAC: the critics bootstrap the absorbing state like any other) or exact: "
            "its soft value (r_abs − α E log π) / (1 − γ) in closed form (a self-loop of one reward)"
        },
    )

    def __post_init__(self) -> None:
        if min(self.lr, self.batch_size, self.replay_size, self.tau) <= 0 or self.warmup < 0:
            raise ValueError(
                f"SACConfig needs positive lr, batch_size, replay_size, tau and warmup >= 0: {self}"
            )
        if self.updates_per_step <= 0 or self.init_temperature <= 0:
            raise ValueError(f"SACConfig needs updates_per_step > 0 and init_temperature > 0: {self}")
        if self.absorbing_value not in ABSORBING_VALUES:
            raise ValueError(
                f"SACConfig.absorbing_value: expected one of {ABSORBING_VALUES}, got {self.absorbing_value!r}"
            )


class TransitionBuffer:
    """A ring buffer of (s, a, s', done) rows, rewards optional (a reward model may replace them)."""

    def __init__(self, capacity: int, obs_dim: int, act_dim: int) -> None:
        self.capacity, self.n_added = int(capacity), 0
        self.states = np.zeros((self.capacity, obs_dim), np.float32)
        self.actions = np.zeros((self.capacity, act_dim), np.float32)
        self.rewards = np.zeros(self.capacity, np.float32)
        self.next_states = np.zeros((self.capacity, obs_dim), np.float32)
        self.dones = np.zeros(self.capacity, np.float32)

    def __len__(self) -> int:
        return min(self.n_added, self.capacity)

    def add(self, states, actions, rewards, next_states, dones) -> None:
        slots = (self.n_added + np.arange(len(states))) % self.capacity
        for array, values in zip(
            (self.states, self.actions, self.rewards, self.next_states, self.dones),
            (states, actions, rewards, next_states, dones),
        ):
            array[slots] = values
        self.n_added += len(states)

    def sample(self, n: int, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
        idx = rng.integers(len(self), size=n)
        return self.states[idx], self.actions[idx], self.rewards[idx], self.next_states[idx], self.dones[idx]


class SquashedGaussianActor(torch.nn.Module):
    """π(a|s): tanh of a Gaussian, scaled into the action box; log-probabilities with the tanh term."""

    def __init__(self, obs_dim: int, act_dim: int, config: SACConfig, low: np.ndarray, high: np.ndarray):
        super().__init__()
        self.body = mlp(obs_dim, 2 * act_dim, config.actor_hidden, config.activation)
        self.register_buffer("centre", torch.as_tensor((high + low) / 2, dtype=torch.float32))
        self.register_buffer("half_range", torch.as_tensor((high - low) / 2, dtype=torch.float32))

    def forward(self, obs: torch.Tensor, deterministic: bool = False, generator=None):
        mean, log_std = self.body(obs).chunk(2, dim=-1)
        log_std = log_std.clamp(-20.0, 2.0)
        if deterministic:
            u = mean
        else:
            noise = torch.randn(mean.shape, generator=generator)
            u = mean + log_std.exp() * noise
        squashed = torch.tanh(u)
        log_prob = (-0.5 * ((u - mean) / log_std.exp()) ** 2 - log_std - 0.5 * np.log(2 * np.pi)).sum(-1)
        log_prob = log_prob - torch.log(self.half_range * (1 - squashed.pow(2)) + 1e-6).sum(-1)
        return self.centre + self.half_range * squashed, log_prob


class SAC(Agent):
    """SAC on a mushroom-rl env (see the module docstring).

    Args:
        mdp_info (MDPInfo): the env's info (a bounded action box);
        config (SACConfig, None): the settings;
        absorbing_state (bool, False): DAC's absorbing state instead of terminal falls;
        seed (int, 0): seeds the actor's noise, the minibatches and the warm-up actions.
    """

    warm_started = False  # set by ``warm_start``; a class default, so older pickled agents read False

    def __init__(
        self, mdp_info: MDPInfo, config: SACConfig | None = None, absorbing_state: bool = False, seed: int = 0
    ) -> None:
        super().__init__(mdp_info, None)
        self.config = config or SACConfig()
        low, high = np.asarray(mdp_info.action_space.low), np.asarray(mdp_info.action_space.high)
        if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high)) and np.all(high > low)):
            raise ValueError(f"SAC squashes actions into a bounded box; the env's is [{low}, {high}]")
        self.obs_dim = int(mdp_info.observation_space.shape[0]) + int(absorbing_state)
        self.act_dim = int(low.shape[0])
        self.absorbing_state, self.gamma = bool(absorbing_state), float(mdp_info.gamma)
        self.low, self.high = low.astype(np.float32), high.astype(np.float32)
        c = self.config
        self.actor = SquashedGaussianActor(self.obs_dim, self.act_dim, c, low, high)
        self.critics = torch.nn.ModuleList(
            mlp(self.obs_dim + self.act_dim, 1, c.critic_hidden, c.activation) for _ in range(2)
        )
        self.target_critics = copy.deepcopy(self.critics).requires_grad_(False)
        self.log_alpha = torch.tensor(float(np.log(c.init_temperature)), requires_grad=True)
        self.target_entropy = c.target_entropy_per_dim * float(self.act_dim)
        self.actor_optimizer = torch.optim.Adam(self.actor.parameters(), lr=c.lr)
        self.critic_optimizer = torch.optim.Adam(self.critics.parameters(), lr=c.lr)
        self.alpha_optimizer = torch.optim.Adam([self.log_alpha], lr=c.lr)
        row_bytes = 4 * (2 * self.obs_dim + self.act_dim + 2)
        check_fits("replay transitions", c.replay_size, row_bytes, name="replay_size")
        self.buffer = TransitionBuffer(c.replay_size, self.obs_dim, self.act_dim)
        self.rng = np.random.default_rng(seed)
        self.generator = torch.Generator().manual_seed(int(seed))
        self.reward_model = None  # (states, actions, next_states) -> rewards, set by DAC
        self.deterministic = False
        self._pending_updates = 0.0
        self.fit_log: list[dict] = []

    # acting ----------------------------------------------------------------------------------
    def with_indicator(self, obs: np.ndarray, value: float = 0.0) -> np.ndarray:
        """Observations with the absorbing indicator column when the absorbing state is on."""
        obs = np.asarray(obs, dtype=np.float32)
        if not self.absorbing_state:
            return obs
        return np.concatenate([obs, np.full((*obs.shape[:-1], 1), value, np.float32)], axis=-1)

    def draw_action(self, state: np.ndarray) -> np.ndarray:
        single = np.ndim(state) == 1
        obs = np.atleast_2d(self.with_indicator(state))
        if not self.deterministic and not self.warm_started and self.buffer.n_added < self.config.warmup:
            actions = self.rng.uniform(self.low, self.high, (len(obs), self.act_dim))
        else:
            with torch.no_grad():
                actions = self.actor(torch.as_tensor(obs), self.deterministic, self.generator)[0].numpy()
        return actions[0] if single else actions

    def episode_start(self) -> None:
        pass

    # learning --------------------------------------------------------------------------------
    def fit(self, dataset: list, **info) -> None:
        """Store the transitions, then the gradient steps they are due; one ``fit_log`` entry per fit
        (empty while warming up)."""
        states, actions, rewards, next_states, absorbing, _ = parse_dataset(dataset)
        self.store(states, actions, rewards, next_states, absorbing.astype(bool))
        logs = []
        if len(self.buffer) >= max(self.config.warmup, self.config.batch_size):
            self._pending_updates += self.config.updates_per_step * len(states)
            n_updates, self._pending_updates = int(self._pending_updates), self._pending_updates % 1.0
            logs = [self.update() for _ in range(n_updates)]
        self.fit_log.append(
            {key: float(np.mean([log[key] for log in logs])) for key in (logs[0] if logs else ())}
        )

    def store(self, states, actions, rewards, next_states, absorbing) -> None:
        """Add transitions; falls become non-terminal moves into the absorbing state when it is on."""
        s, s2 = self.with_indicator(states), self.with_indicator(next_states)
        dones = absorbing.astype(np.float32)
        a = np.asarray(actions, np.float32)
        r = np.asarray(rewards, np.float32)
        if self.absorbing_state and absorbing.any():
            absorbed = self.with_indicator(np.zeros((int(absorbing.sum()), self.obs_dim - 1)), 1.0)
            s2[absorbing] = absorbed
            dones = np.zeros_like(dones)
            loop_actions = self.rng.uniform(self.low, self.high, (len(absorbed), self.act_dim))
            s, a, r = (
                np.concatenate([s, absorbed]),
                np.concatenate([a, loop_actions]),
                np.concatenate([r, np.zeros(len(absorbed), np.float32)]),
            )
            s2, dones = (
                np.concatenate([s2, absorbed]),
                np.concatenate([dones, np.zeros(len(absorbed), np.float32)]),
            )
        self.buffer.add(s, a, r, s2, dones)

    def update(self) -> dict[str, float]:
        c = self.config
        s, a, r, s2, done = self.buffer.sample(c.batch_size, self.rng)
        if self.reward_model is not None:
            r = np.asarray(self.reward_model(s, a, s2), np.float32)
        s, a, r, s2, done = (torch.as_tensor(x) for x in (s, a, r, s2, done))
        alpha = self.log_alpha.exp().detach()
        with torch.no_grad():
            target = r + self.gamma * (1.0 - done) * self._next_values(s2, alpha)
        sa = torch.cat([s, a], -1)
        critic_loss = sum(torch.nn.functional.mse_loss(q(sa).squeeze(-1), target) for q in self.critics)
        self.critic_optimizer.zero_grad()
        critic_loss.backward()
        self.critic_optimizer.step()

        new_a, log_p = self.actor(s, generator=self.generator)
        self.critics.requires_grad_(False)  # the actor's loss needs dQ/da, not the critics' gradients
        q_new = torch.min(*(q(torch.cat([s, new_a], -1)).squeeze(-1) for q in self.critics))
        self.critics.requires_grad_(True)
        actor_loss = (alpha * log_p - q_new).mean()
        self.actor_optimizer.zero_grad()
        actor_loss.backward()
        self.actor_optimizer.step()
        alpha_loss = -(self.log_alpha * (log_p.detach() + self.target_entropy)).mean()
        self.alpha_optimizer.zero_grad()
        alpha_loss.backward()
        self.alpha_optimizer.step()
        with torch.no_grad():
            for q, q_target in zip(self.critics, self.target_critics):
                for p, p_target in zip(q.parameters(), q_target.parameters()):
                    p_target.mul_(1.0 - c.tau).add_(c.tau * p)
        return {
            "critic_loss": float(critic_loss.detach()),
            "actor_loss": float(actor_loss.detach()),
            "alpha": float(alpha),
            "entropy": float(-log_p.detach().mean()),
            "reward": float(r.mean()),
        }

    def _next_values(self, s2: torch.Tensor, alpha: torch.Tensor) -> torch.Tensor:
        """Soft values of the next states: min of the target critics − α log π at a drawn action;
        with ``absorbing_value="exact"`` the absorbing state's rows get its closed-form value."""
        a2, log_p2 = self.actor(s2, generator=self.generator)
        values = (
            torch.min(*(q(torch.cat([s2, a2], -1)).squeeze(-1) for q in self.target_critics)) - alpha * log_p2
        )
        if self.absorbing_state and self.config.absorbing_value == "exact":
            absorbed = s2[:, -1] > 0.5
            if bool(absorbed.any()):
                values = torch.where(absorbed, self.absorbing_soft_value(alpha), values)
        return values

    def absorbing_soft_value(self, alpha: torch.Tensor) -> torch.Tensor:
        """(r_abs − α E[log π(·|s_abs)]) / (1 − γ): the absorbing state loops onto itself with one
        reward whatever the action, so its soft value needs no critic (which sees it rarely and,
        generalizing from the live states, overrates it: a DACfO A1 run fell on purpose once its
        critic valued falling above walking)."""
        absorbing = self.with_indicator(np.zeros((1, self.obs_dim - 1)), 1.0).astype(np.float32)
        reward = 0.0
        if self.reward_model is not None:
            reward = float(
                np.asarray(self.reward_model(absorbing, np.zeros((1, self.act_dim)), absorbing))[0]
            )
        states = torch.as_tensor(np.repeat(absorbing, ABSORBING_SAMPLES, axis=0))
        _, log_p = self.actor(states, generator=self.generator)
        return (reward - alpha * log_p.mean()) / (1.0 - self.gamma)

    def warm_start(self, path: str | Path) -> None:
        """Start from a trained agent's actor, critics and temperature (a task curriculum: the straight
        walker on the eight directions). Its actor acts from the first step, no uniform warm-up
        actions; updates still wait for ``warmup`` transitions, so the critics first see the new
        task's data. Optimizers, replay and (DAC's) discriminator start fresh.

        Raises CheckpointError for a file that is not a SAC agent, a deployment file (the actor
        alone: fresh critics would steer it anywhere), or one of other sizes, action box or
        absorbing state."""
        payload = _sac_payload(path)
        if "critics" not in payload:
            raise CheckpointError(
                f"{path} is a deployment file (the actor alone); a warm start needs a run's agent "
                "file with its critics (agent_best.pt or agent_epoch_<n>.pt of a run folder)"
            )
        if bool(payload["absorbing_state"]) != self.absorbing_state:
            raise CheckpointError(
                f"{path} has absorbing_state={payload['absorbing_state']}, this agent {self.absorbing_state}"
            )
        for name in ("centre", "half_range"):
            theirs, ours = payload["actor"].get(name), getattr(self.actor, name)
            if theirs is None or theirs.shape != ours.shape or not torch.equal(theirs, ours):
                raise CheckpointError(f"{path} acts in another action box than this env's")
        try:
            self.actor.load_state_dict(payload["actor"])
            self.critics.load_state_dict(payload["critics"])
            self.target_critics.load_state_dict(payload["target_critics"])
        except RuntimeError as error:  # torch names every mismatched tensor
            raise CheckpointError(f"{path} has other network sizes than this agent: {error}") from error
        self.log_alpha.data.copy_(payload["log_alpha"])
        self.warm_started = True

    # saving ----------------------------------------------------------------------------------
    def save(self, path: str | Path, full_save: bool = False, policy_only: bool = False) -> Path:
        """The networks and the temperature as a weights-only torch file; ``load`` gives an agent that
        acts as this one (``full_save`` is mushroom-rl's signature: a run's resume file, not this one,
        holds the optimizers and the replay). ``policy_only``: a
        deployment file (the model zoo's): the actor alone, a third of the size; it acts, it cannot
        train on."""
        payload = {
            "agent_class": type(self).__name__,
            "config": asdict(self.config),
            "absorbing_state": self.absorbing_state,
            "mdp_info": mdp_info_state(self.mdp_info),
            "actor": self.actor.state_dict(),
        }
        if not policy_only:
            payload["critics"] = self.critics.state_dict()
            payload["target_critics"] = self.target_critics.state_dict()
            payload["log_alpha"] = self.log_alpha.detach().clone()
        return save_checkpoint(path, payload)

    @classmethod
    def load(cls, path: str | Path) -> SAC:
        payload = _sac_payload(path)
        config = payload["config"]
        config = SACConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in config.items()})
        # an agent to act with: no replay memory to speak of
        agent = SAC(
            mdp_info_from_state(payload["mdp_info"]),
            replace(config, replay_size=1),
            payload["absorbing_state"],
        )
        agent.actor.load_state_dict(payload["actor"])
        if "critics" in payload:  # not a deployment file (``policy_only``)
            agent.critics.load_state_dict(payload["critics"])
            agent.target_critics.load_state_dict(payload["target_critics"])
            agent.log_alpha.data.copy_(payload["log_alpha"])
        agent.buffer.n_added = agent.config.warmup  # acts with its actor, not the warm-up's uniform draws
        return agent


def _sac_payload(path: str | Path) -> dict:
    """A SAC-family agent file's contents; CheckpointError for any other agent's file."""
    payload = load_checkpoint(path)
    if payload.get("agent_class") not in SAC_FAMILY:
        raise CheckpointError(f"{path} holds a {payload.get('agent_class')} agent, not a SAC agent")
    return payload

"""``AdversarialComponent``: the discriminator of every adversarial method, built from parts.

One update (``train``): count the new samples in the input normalizer (each once, or the
``every_fit`` way of before issue 14), add the agent samples to the replay buffer (if any), then
Adam steps on minibatches of equal halves — positives (``PositiveSamples``: expert rows, motion
library, ADD's zero) and agent samples (the current fit's, in shuffled passes, or drawn from the
replay buffer) — with the loss ``LOSSES[config.loss]`` − entropy bonus + VDB bottleneck +
gradient penalty (on the *normalized* inputs) + logit regularization + weight decay. ``reward``
maps agent features to ``reward_scale · REWARDS[config.reward](logits)``.

The presets of GAIL, GAILfO, VAIL, VAILfO, AMP (least squares, BCE) and ADD are value sets of
``DiscriminatorConfig`` (``presets.py``); no method has a branch of its own here.
"""

from __future__ import annotations

import numpy as np
import torch

from mushroom_loco.algorithms.adversarial.config import DiscriminatorConfig
from mushroom_loco.algorithms.adversarial.losses import (
    LOSSES,
    bernoulli_entropy,
    gradient_penalty,
    penalty_rows,
    squared_weights,
)
from mushroom_loco.algorithms.adversarial.positives import PositiveSamples
from mushroom_loco.algorithms.adversarial.replay import ReplayBuffer
from mushroom_loco.algorithms.adversarial.rewards import REWARDS
from mushroom_loco.algorithms.discriminators import Discriminator, VariationalDiscriminator
from mushroom_loco.algorithms.normalization import NORMALIZERS


class AdversarialComponent:
    """Owns the discriminator, its optimizer, normalizer and replay buffer; trains it against the
    positives and turns agent features into rewards.

    Args:
        n_input (int): features per sample;
        config (DiscriminatorConfig): the parts and their settings;
        positives (PositiveSamples, None): the positive source (None: a loaded component that only
            rewards; ``train`` then fails);
        variational (bool, False): use the variational discriminator bottleneck (VAIL).
    """

    def __init__(
        self,
        n_input: int,
        config: DiscriminatorConfig,
        positives: PositiveSamples | None = None,
        variational: bool = False,
    ) -> None:
        if positives is not None and positives.size != n_input:
            raise ValueError(f"positive samples have {positives.size} features, the agent's {n_input}")
        self.config, self.positives, self.n_input = config, positives, n_input
        normalizer = NORMALIZERS[config.normalizer](n_input)
        kwargs = dict(hidden=config.hidden, activation=config.activation, normalizer=normalizer)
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
        self.replay = ReplayBuffer(config.replay_size, n_input) if config.replay_size else None
        self._loss = LOSSES.get(config.loss)
        self._reward = REWARDS.get(config.reward)

    @property
    def normalizer(self) -> torch.nn.Module:
        return self.discriminator.standardizer

    # training --------------------------------------------------------------------------------
    def labels(self, n_positive: int, n_agent: int, rng: np.random.Generator) -> torch.Tensor:
        eps = self.config.label_noise
        positive = 1.0 - rng.uniform(0.0, eps, n_positive) if eps else np.ones(n_positive)
        agent = rng.uniform(0.0, eps, n_agent) if eps else np.zeros(n_agent)
        return torch.as_tensor(np.concatenate([positive, agent]), dtype=torch.float32)

    def loss(
        self, batch: torch.Tensor, n_positive: int, rng: np.random.Generator
    ) -> tuple[torch.Tensor, dict]:
        """The full loss of one minibatch (positives first) and its parts for the log."""
        c = self.config
        inputs = self.normalizer(batch)
        if c.grad_penalty:
            inputs = inputs.detach().requires_grad_(True)
        logits, kl = self.discriminator.from_normalized(inputs, sample=True)
        labels = self.labels(n_positive, len(batch) - n_positive, rng)
        loss = self._loss(logits, labels)
        if c.entropy_coef:
            loss = loss - c.entropy_coef * bernoulli_entropy(logits).mean()
        loss = loss + self.discriminator.regularizer(kl)
        parts = {"kl": kl.detach().mean()}
        if c.grad_penalty:
            penalty = gradient_penalty(logits, inputs, penalty_rows(c.grad_penalty_on, n_positive))
            loss = loss + c.grad_penalty * penalty
            parts["grad_penalty"] = penalty.detach()
        if c.logit_reg:
            loss = loss + c.logit_reg * torch.sum(self.discriminator.output_weight**2)
        if c.weight_decay:
            loss = loss + c.weight_decay * squared_weights(self.discriminator)
        return loss, parts

    def _count_statistics(self, agent: torch.Tensor, rng: np.random.Generator) -> None:
        if self.config.statistics == "every_fit":
            fixed = self.positives.all_rows()
            self.normalizer.update(agent if fixed is None else torch.cat([agent, fixed]))
            return
        self.normalizer.update(agent)
        new_positives = self.positives.statistics_rows(len(agent), rng)
        if new_positives is not None:
            self.normalizer.update(new_positives)

    def _agent_batches(self, n_agent: int, half: int, rng: np.random.Generator):
        """Index arrays into the agent pool: shuffled passes over the current samples, or uniform
        draws from the replay buffer; at most ``max_steps`` of them."""
        c = self.config
        n_steps = 0
        if self.replay is None:
            for _ in range(c.n_epochs):
                order = rng.permutation(n_agent)
                for start in range(0, len(order), half):
                    if c.max_steps and n_steps == c.max_steps:
                        return
                    n_steps += 1
                    yield order[start : start + half]
        else:
            per_pass = -(-n_agent // half)
            total = c.n_epochs * per_pass if not c.max_steps else min(c.max_steps, c.n_epochs * per_pass)
            for _ in range(total):
                yield None

    def train(self, agent_inputs: np.ndarray, rng: np.random.Generator) -> dict:
        """One discriminator update on the agent's features (N, n_input); returns its log."""
        if self.positives is None:
            raise ValueError("this adversarial component has no positive samples to train against")
        agent = torch.as_tensor(np.asarray(agent_inputs, dtype=np.float32))
        self._count_statistics(agent, rng)
        pool = agent
        if self.replay is not None:
            self.replay.add(agent)
        half = max(1, min(self.config.batch_size // 2, len(agent)))
        losses, kls, penalties = [], [], []
        for idx in self._agent_batches(len(agent), half, rng):
            agent_batch = pool[idx] if idx is not None else self.replay.sample(half, rng)
            positive = self.positives.sample(len(agent_batch), rng)
            loss, parts = self.loss(torch.cat([positive, agent_batch]), len(positive), rng)
            self.optimizer.zero_grad()
            loss.backward()
            self.optimizer.step()
            kl_mean = float(parts["kl"])
            self.discriminator.dual_update(kl_mean)
            losses.append(float(loss.detach()))
            kls.append(kl_mean)
            if "grad_penalty" in parts:
                penalties.append(float(parts["grad_penalty"]))
        log = {
            "disc_loss": float(np.mean(losses)),
            "disc_kl": float(np.mean(kls)),
            "disc_steps": len(losses),
            **self.accuracy(agent, self.positives.evaluation_rows(rng)),
        }
        if penalties:
            log["disc_grad_penalty"] = float(np.mean(penalties))
        return log

    @torch.no_grad()
    def accuracy(self, agent_inputs, positive_inputs) -> dict:
        """Share of positives scored above 0 and of agent samples below 0 (logits; ±1 for least
        squares both separate at 0), and the mean D outputs."""
        positive_logits, _ = self.discriminator(torch.as_tensor(positive_inputs), sample=False)
        agent_logits, _ = self.discriminator(torch.as_tensor(agent_inputs), sample=False)
        return {
            "disc_acc_expert": float((positive_logits > 0).float().mean()),
            "disc_acc_policy": float((agent_logits < 0).float().mean()),
            "disc_out_expert": float(positive_logits.mean()),
            "disc_out_policy": float(agent_logits.mean()),
            "beta": self.discriminator.beta,
        }

    # rewards ---------------------------------------------------------------------------------
    @torch.no_grad()
    def logits(self, inputs: np.ndarray) -> np.ndarray:
        logits, _ = self.discriminator(torch.as_tensor(np.asarray(inputs, dtype=np.float32)), sample=False)
        return logits.numpy()

    @torch.no_grad()
    def reward(self, inputs: np.ndarray) -> np.ndarray:
        logits, _ = self.discriminator(torch.as_tensor(np.asarray(inputs, dtype=np.float32)), sample=False)
        return self.reward_from_logits(logits)

    @torch.no_grad()
    def reward_from_logits(self, logits: torch.Tensor | np.ndarray) -> np.ndarray:
        """The (scaled) style reward of logits already computed (e.g. by ``logits``)."""
        reward = self._reward(torch.as_tensor(logits))
        if self.config.reward_scale != 1.0:
            reward = reward * self.config.reward_scale
        return reward.numpy().astype(np.float64)

    # saving ----------------------------------------------------------------------------------
    def state_dict(self, with_replay: bool = True) -> dict:
        """Networks, optimizer, positives' counters and (unless ``with_replay=False``: an agent file
        for scoring, not for exact resumption) the replay buffer, up to capacity × n_input floats."""
        state = {"discriminator": self.discriminator.state_dict(), "optimizer": self.optimizer.state_dict()}
        if self.replay is not None and with_replay:
            state["replay"] = self.replay.state_dict()
        if hasattr(self.positives, "state_dict"):
            state["positives"] = self.positives.state_dict()
        return state

    def load_state_dict(self, state: dict) -> None:
        self.discriminator.load_state_dict(state["discriminator"])
        self.optimizer.load_state_dict(state["optimizer"])
        if self.replay is not None and "replay" in state:
            self.replay.load_state_dict(state["replay"])
        if "positives" in state and hasattr(self.positives, "load_state_dict"):
            self.positives.load_state_dict(state["positives"])

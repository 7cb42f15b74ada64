"""Discriminator-actor-critic: off-policy adversarial imitation (Kostrikov et al.,
"Discriminator-Actor-Critic", ICLR 2019) without a task reward, in the thesis's four forms: the
discriminator on (s, a) as GAIL (``DAC``, DAC's own) or on (s, s') as GAILfO (``DACfO``: no expert
actions needed), each also with VAIL's variational bottleneck (``VDAC``, ``VDACfO``).

SAC (``sac.py``) learns from a replay buffer whose rewards are recomputed by the current
discriminator whenever a minibatch is drawn. The discriminator (``AdversarialComponent``: BCE with
a gradient penalty, DAC's setting) is trained every fit on expert pairs against pairs drawn
from the agent's whole replay — the off-policy correction DAC makes over GAIL's on-policy batches.
Falls lead into the absorbing state (observations carry an indicator column; expert pairs never
fall, so they carry 0), whose reward the discriminator also learns (the state-action forms see a
zero action there: the absorbing state's reward does not depend on the action, as its self-loop's
closed-form value assumes); the reward is the logit
log D − log(1 − D), which can be negative, so neither surviving nor dying is rewarded by its sign.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from mushroom_rl.core import MDPInfo

from mushroom_loco.algorithms.adversarial import (
    AdversarialComponent,
    DiscriminatorConfig,
    ExpertSamples,
    TransitionFeatures,
)
from mushroom_loco.algorithms.demonstrations import DemonstrationError, Demonstrations
from mushroom_loco.algorithms.sac import SAC, SACConfig

# DAC's discriminator: BCE, gradient penalty 10 on expert and agent rows, the logit reward, agent
# pairs drawn from the replay buffer, as many steps per fit as the fit's new pairs fill half-batches
DAC_DISCRIMINATOR = DiscriminatorConfig(
    hidden=(256, 256),
    activation="tanh",
    lr=1e-4,
    batch_size=512,
    n_epochs=1,
    max_steps=0,
    fit_every=1,
    loss="bce",
    entropy_coef=0.0,
    grad_penalty=10.0,
    grad_penalty_on="both",
    reward="logit",
    replay_size=1_000_000,
)


class DAC(SAC):
    """SAC on the discriminator's reward of (s, a) pairs, with DAC's absorbing state.

    Args:
        mdp_info (MDPInfo): the env's info;
        demonstrations (Demonstrations): the expert's pairs (states, next_states and, for the
            state-action forms, actions in the env's action space);
        sac (SACConfig, None): the learner's settings;
        discriminator (DiscriminatorConfig, None): None: ``DAC_DISCRIMINATOR``;
        obs_mask (np.ndarray, None): the observation entries the discriminator sees;
        seed (int, 0): seeds SAC and the discriminator's minibatches.
    """

    state_only = False  # (s, a); the fO forms (s, s')
    variational = False  # VAIL's bottleneck on the discriminator

    def __init__(
        self,
        mdp_info: MDPInfo,
        demonstrations: Demonstrations,
        sac: SACConfig | None = None,
        discriminator: DiscriminatorConfig | None = None,
        obs_mask: np.ndarray | None = None,
        seed: int = 0,
    ) -> None:
        super().__init__(mdp_info, sac, absorbing_state=True, seed=seed)
        name, raw_dim = type(self).__name__, self.obs_dim - 1
        if demonstrations is None or demonstrations.states.shape[1] != raw_dim:
            got = None if demonstrations is None else demonstrations.states.shape[1]
            raise DemonstrationError(f"{name} needs expert states of the env's {raw_dim} features, got {got}")
        if not self.state_only:
            got = None if demonstrations.actions is None else demonstrations.actions.shape[1]
            if got != self.act_dim:
                raise DemonstrationError(
                    f"{name} imitates actions: it needs expert actions of the env's {self.act_dim} "
                    f"dimensions, got {got} (the fO forms need none)"
                )
        mask = np.ones(raw_dim, bool) if obs_mask is None else np.asarray(obs_mask, bool)
        if mask.shape != (raw_dim,):
            raise ValueError(f"obs_mask must have shape ({raw_dim},), got {mask.shape}")
        # the indicator column is always seen: it is what tells the absorbing state apart
        self.features = TransitionFeatures(self.obs_dim, self.act_dim, self.state_only, np.append(mask, True))
        expert = self.pairs(
            self.with_indicator(demonstrations.states),
            demonstrations.actions,
            self.with_indicator(demonstrations.next_states),
        )
        config = discriminator or DAC_DISCRIMINATOR
        if not config.replay_size:
            config = replace(config, replay_size=self.config.replay_size)
        self.discriminator = AdversarialComponent(
            self.features.size, config, ExpertSamples(expert), variational=self.variational
        )
        self.reward_model = self.style_reward
        self.disc_log: list[dict] = []

    def pairs(self, states: np.ndarray, actions: np.ndarray | None, next_states: np.ndarray) -> np.ndarray:
        """The discriminator's inputs of transitions (observations with the indicator column); the
        state-action forms zero the action at the absorbing state."""
        if not self.state_only:
            actions = np.asarray(actions, np.float32) * (1.0 - states[:, -1:])
        return self.features(states, actions, next_states)

    def fit(self, dataset: list, **info) -> None:
        """SAC's fit; its log entry gets the discriminator's statistics of this fit's update."""
        n_disc = len(self.disc_log)
        super().fit(dataset, **info)
        entry = self.fit_log[-1]
        updates = self.disc_log[n_disc:]
        for key in ("disc_loss", "disc_acc_expert", "disc_acc_policy", "disc_kl", "beta"):
            if updates and key in updates[0]:
                entry[key] = float(np.mean([u[key] for u in updates]))
        if "reward" in entry:
            entry["imitation_reward"] = entry["reward"]

    def style_reward(self, states: np.ndarray, actions: np.ndarray, next_states: np.ndarray) -> np.ndarray:
        return self.discriminator.reward(self.pairs(states, actions, next_states))

    def store(self, states, actions, rewards, next_states, absorbing) -> None:
        """As SAC's, and the new pairs (the absorbing ones included) train the discriminator."""
        before = self.buffer.n_added
        super().store(states, actions, rewards, next_states, absorbing)
        slots = (before + np.arange(self.buffer.n_added - before)) % self.buffer.capacity
        buffer = self.buffer
        pairs = self.pairs(buffer.states[slots], buffer.actions[slots], buffer.next_states[slots])
        self.disc_log.append(self.discriminator.train(pairs, self.rng))


class DACfO(DAC):
    """DAC with the discriminator on (s, s') as GAILfO: no expert actions needed."""

    state_only = True


class VDAC(DAC):
    """DAC with VAIL's variational discriminator bottleneck, on (s, a)."""

    variational = True


class VDACfO(DACfO):
    """DACfO with VAIL's variational discriminator bottleneck, on (s, s')."""

    variational = True

"""GAIL and GAILfO as mushroom-rl agents, on TRPO or PPO.

GAIL: Ho & Ermon, "Generative Adversarial Imitation Learning", 2016 — discriminator on (s, a).
GAILfO: Torabi et al., "Generative Adversarial Imitation from Observation", 2018 — on (s, s').
AMP (Peng et al. 2021) on (s, s') with its least-squares preset, and ``AMP_BCE`` (MimicKit's form).
``AdversarialImitation`` is the shared agent: a policy optimizer whose rewards the adversarial
component replaces before every fit; VAIL/VAILfO (``vail.py``) swap in the bottleneck. A class is
its features (state-action or state-only), its bottleneck and its preset (``adversarial.presets``),
the discriminator's defaults when none is given.
"""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

import numpy as np
import torch
from mushroom_rl.core import Agent, MDPInfo
from mushroom_rl.utils.dataset import parse_dataset

from mushroom_loco.algorithms.adversarial import (
    AdversarialComponent,
    DiscriminatorConfig,
    ExpertSamples,
    TransitionFeatures,
    preset,
)
from mushroom_loco.algorithms.checkpoint import (
    load_checkpoint,
    mdp_info_from_state,
    mdp_info_state,
    rng_from_state,
    rng_state,
    save_checkpoint,
)
from mushroom_loco.algorithms.demonstrations import DemonstrationError, Demonstrations
from mushroom_loco.algorithms.policy_optimizers import (
    PolicyOptimizerConfig,
    build_policy_optimizer,
    load_policy_optimizer_state,
    mean_action,
    policy_optimizer_state,
    sample_gaussian_policy,
    update_standardizer,
)
from mushroom_loco.registry import Registry

# Every concrete agent class by name, for loading checkpoints (filled by ``__init_subclass__``).
AGENT_CLASSES: Registry[type[AdversarialImitation]] = Registry("agent class")


class AdversarialImitation(Agent):
    """A policy optimizer trained on the rewards of an adversarial reward model.

    Args:
        mdp_info (MDPInfo): the environment's info;
        demonstrations (Demonstrations, None): expert observation pairs (and actions for the
            state-action variants); None only for a loaded agent that will not train further;
        policy_optimizer (PolicyOptimizerConfig, None): TRPO (default) or PPO settings;
        discriminator (DiscriminatorConfig, None): discriminator and reward settings (None: the
            class's preset);
        obs_mask (np.ndarray, None): bool mask of the observation parts the discriminator sees;
        seed (int, None): seeds the minibatch and label-noise generator.
    """

    state_only: ClassVar[bool] = False
    variational: ClassVar[bool] = False
    preset: ClassVar[str] = "GAIL"

    def __init_subclass__(cls, **kwargs) -> None:
        super().__init_subclass__(**kwargs)
        AGENT_CLASSES.register(cls.__name__, cls)

    def __init__(
        self,
        mdp_info: MDPInfo,
        demonstrations: Demonstrations | None,
        policy_optimizer: PolicyOptimizerConfig | None = None,
        discriminator: DiscriminatorConfig | None = None,
        obs_mask: np.ndarray | None = None,
        seed: int | None = None,
    ) -> None:
        self.policy_config = policy_optimizer or PolicyOptimizerConfig()
        self.discriminator_config = discriminator or preset(self.preset)
        self.optimizer = build_policy_optimizer(mdp_info, self.policy_config)
        obs_dim = mdp_info.observation_space.shape[0]
        act_dim = mdp_info.action_space.shape[0]
        self.features = TransitionFeatures(obs_dim, act_dim, self.state_only, obs_mask)
        self.demonstrations = demonstrations
        expert_inputs = self._check_demonstrations(demonstrations, obs_dim)
        self.reward_model = AdversarialComponent(
            self.features.size,
            self.discriminator_config,
            None if expert_inputs is None else ExpertSamples(expert_inputs),
            self.variational,
        )
        self._rng = np.random.default_rng(seed)
        self.n_fits = 0
        self.deterministic = False
        self.fit_log: list[dict] = []
        super().__init__(mdp_info, self.optimizer.policy)

    def _check_demonstrations(self, demos: Demonstrations | None, obs_dim: int) -> np.ndarray | None:
        if demos is None:
            return None
        masked = int(self.features.mask.sum())
        if demos.states.shape[1] not in (obs_dim, masked):
            raise DemonstrationError(
                f"demonstration states have {demos.states.shape[1]} features, "
                f"the environment observes {obs_dim} (the discriminator's mask keeps {masked})"
            )
        if not self.state_only and demos.actions is None:
            raise DemonstrationError(
                f"{type(self).__name__} imitates states and actions; "
                "the demonstrations carry no actions (use the fO variant)"
            )
        if demos.states.shape[1] == masked != obs_dim:  # rows of the masked parts only (e.g. 37-D
            # thesis states beside a 49-D policy observation): already the discriminator's state part
            full = TransitionFeatures(masked, self.features.act_dim, self.state_only)
            return full(demos.states, demos.actions, demos.next_states)
        return self.features(demos.states, demos.actions, demos.next_states)

    # mushroom-rl interface -------------------------------------------------------------------
    def draw_action(self, state: np.ndarray) -> np.ndarray:
        if self.deterministic:
            return mean_action(self.optimizer, state)
        state = np.asarray(state)
        actions = sample_gaussian_policy(self.optimizer.policy, np.atleast_2d(state))
        return actions[0] if state.ndim == 1 else actions

    def episode_start(self) -> None:
        self.optimizer.episode_start()

    def fit(self, dataset: list, **info) -> None:
        """Train the discriminator (every ``fit_every``-th call), relabel rewards, fit the policy."""
        if self.reward_model.positives is None:
            raise DemonstrationError("this agent has no demonstrations; pass them to load() to keep training")
        states, actions, env_rewards, next_states, _, _ = parse_dataset(dataset)
        inputs = self.features(states, self.applied(actions), next_states)
        update_standardizer(self.optimizer, states)  # a no-op unless policy_optimizer.standardize
        log: dict = {"fit": self.n_fits}
        if self.n_fits % self.discriminator_config.fit_every == 0:
            log.update(self.reward_model.train(inputs, self._rng))
        imitation = self.reward_model.reward(inputs)
        w = self.discriminator_config.env_reward_fraction
        rewards = (1.0 - w) * imitation + w * env_rewards
        relabeled = [(s, a, r, s2, ab, last) for (s, a, _, s2, ab, last), r in zip(dataset, rewards)]
        self.optimizer.fit(relabeled)
        log.update(imitation_reward=float(imitation.mean()), env_reward=float(np.mean(env_rewards)))
        self.fit_log.append(log)
        self.n_fits += 1

    def applied(self, actions: np.ndarray) -> np.ndarray:
        """The actions as the env applies them (clipped to its action space), which is what the
        expert's recorded actions are; the raw Gaussian draws only with ``clip_actions=False``."""
        if not self.discriminator_config.clip_actions or self.state_only:
            return actions
        space = self.mdp_info.action_space
        return np.clip(actions, space.low, space.high)

    def discriminator_output(
        self, states: np.ndarray, actions: np.ndarray | None, next_states: np.ndarray
    ) -> np.ndarray:
        """D(x) ∈ (0, 1) of transitions (expert-likeness), for analysis and tests."""
        logits = self.reward_model.logits(self.features(states, actions, next_states))
        return torch.sigmoid(torch.as_tensor(logits)).numpy()

    # saving ----------------------------------------------------------------------------------
    def save(self, path: str | Path, full_save: bool = False) -> Path:
        """Write a checkpoint that loads with ``torch.load(weights_only=True)`` (no demonstrations)."""
        return save_checkpoint(
            path,
            {
                "agent_class": type(self).__name__,
                "mdp_info": mdp_info_state(self.mdp_info),
                "policy_config": self.policy_config.to_dict(),
                "discriminator_config": self.discriminator_config.to_dict(),
                "obs_mask": torch.as_tensor(self.features.mask),
                "policy_optimizer": policy_optimizer_state(self.optimizer),
                "reward_model": self.reward_model.state_dict(),
                "n_fits": self.n_fits,
                "rng": rng_state(self._rng),
                "torch_rng": torch.get_rng_state(),
            },
        )

    @classmethod
    def load(cls, path: str | Path, demonstrations: Demonstrations | None = None) -> AdversarialImitation:
        """Rebuild a saved agent; pass the demonstrations to continue training it."""
        payload = load_checkpoint(path, None if cls is AdversarialImitation else cls.__name__)
        agent_cls = AGENT_CLASSES.get(payload["agent_class"])
        agent = agent_cls(
            mdp_info_from_state(payload["mdp_info"]),
            demonstrations,
            policy_optimizer=PolicyOptimizerConfig(**payload["policy_config"]),
            discriminator=DiscriminatorConfig.from_dict(payload["discriminator_config"]),
            obs_mask=payload["obs_mask"].numpy(),
        )
        load_policy_optimizer_state(agent.optimizer, payload["policy_optimizer"])
        agent.reward_model.load_state_dict(payload["reward_model"])
        agent.n_fits = payload["n_fits"]
        agent._rng = rng_from_state(payload["rng"])
        torch.set_rng_state(payload["torch_rng"])
        return agent


class GAIL(AdversarialImitation):
    """Discriminator on (s, a); needs the expert's actions."""

    state_only = False


class GAILfO(AdversarialImitation):
    """Discriminator on (s, s'): imitation from observation, no expert actions needed."""

    state_only = True
    preset = "GAILfO"


class AMP(AdversarialImitation):
    """Adversarial motion priors on (s, s'), least squares (Peng 2021; AMP_for_hardware)."""

    state_only = True
    preset = "AMP"


class AMP_BCE(AdversarialImitation):  # noqa: N801  (the method's name)
    """AMP on (s, s') in MimicKit's BCE form."""

    state_only = True
    preset = "AMP_BCE"

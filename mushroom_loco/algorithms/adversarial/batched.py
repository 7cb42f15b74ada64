"""The adversarial component in batched on-policy training (AMP, ADD on ``BatchedPPO``).

``StyleReward`` plugs into ``OnPolicyRunner``: at every step it reads one env observation group of
all worlds (``info["obs_<group>"]``: ``"disc"`` for AMP, ``"disc_diff"`` for ADD's reference −
agent difference), keeps a K-frame window per world (``FrameWindow``, restarted at each reset so a
window never spans two episodes), scores it with the discriminator as that step's reward of one
reward group, and stores the features; after the rollout, one discriminator update on them
(every ``fit_every``-th iteration).

``StateFeatures`` computes a group from states (dataset rows, motion-library samples) with the
env's own observation terms, picklable with the env, so the demo side of AMP is the same function
of state as the agent side.
"""

from __future__ import annotations

import numpy as np

from mushroom_loco.algorithms.adversarial.component import AdversarialComponent
from mushroom_loco.algorithms.adversarial.features import FrameWindow


class StateFeatures:
    """(qpos, qvel) → the observation group ``group`` of a batched env's core, by its terms."""

    def __init__(self, core, group: str) -> None:
        if group not in core.observations:
            raise ValueError(
                f"the env has no observation group {group!r}; it has {sorted(core.observations)}"
            )
        self.core, self.group = core, group

    def __call__(self, qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
        from mushroom_loco.kinematics.view import StateView

        core = self.core
        view = StateView(
            core.layout, core.robot, core.model, np.asarray(qpos, float), np.asarray(qvel, float)
        )
        return core.observations[self.group](view)


class StyleReward:
    """Discriminator rewards for one reward group of a batched rollout.

    Args:
        component (AdversarialComponent): the discriminator, its positives and its config;
        group (str): the env observation group the features come from;
        n_frames (int): K frames per window (AMP's (s, s') is 2; ADD scores the current difference: 1);
        reward_group (str): the reward group whose slot the style reward fills;
        reward_weight (float): factor on the component's reward (the env's rewards are per second
            × dt; pass dt to put the style reward on the same footing);
        seed (int): the minibatch generator of the discriminator updates.
    """

    def __init__(
        self,
        component: AdversarialComponent,
        group: str,
        n_frames: int,
        reward_group: str = "style",
        reward_weight: float = 1.0,
        seed: int = 0,
    ) -> None:
        self.component, self.group, self.n_frames = component, group, int(n_frames)
        self.reward_group, self.reward_weight = reward_group, float(reward_weight)
        self.rng = np.random.default_rng(seed)
        self.window: FrameWindow | None = None
        self._features: list[np.ndarray] = []
        self._rewards: list[np.ndarray] = []
        self.n_updates = 0

    def start(self, env, ids: np.ndarray | None = None) -> None:
        """(Re)start the windows of worlds ``ids`` (all by default) from their current state."""
        rows = env.observe(self.group)
        if self.window is None:
            size = self.input_size(rows.shape[1])
            if size != self.component.n_input:
                raise ValueError(
                    f"{self.n_frames} frames of group {self.group!r} ({rows.shape[1]} features) make {size} "
                    f"inputs, not the discriminator's {self.component.n_input}"
                )
            self.window = FrameWindow(len(rows), rows.shape[1], self.n_frames)
        ids = np.arange(len(rows)) if ids is None else np.flatnonzero(ids) if ids.dtype == bool else ids
        self.window.reset(ids, rows[ids])

    def input_size(self, group_size: int) -> int:
        """Discriminator inputs of a window of ``n_frames`` rows of ``group_size`` features."""
        return group_size * self.n_frames

    def step(self, info: dict) -> np.ndarray:
        """The style reward (N,) of the step whose ``info`` this is; stores its features."""
        features = self.window.push(info[f"obs_{self.group}"])
        self._features.append(features)
        reward = self.component.reward(features)
        self._rewards.append(reward)
        return self.reward_weight * reward

    def update(self) -> dict:
        """After a rollout: a discriminator update on its features (every ``fit_every``-th call)."""
        features = np.concatenate(self._features)
        log = {"style_reward": float(np.mean(self._rewards))}
        self._features, self._rewards = [], []
        if self.n_updates % self.component.config.fit_every == 0:
            log.update(self.component.train(features, self.rng))
        self.n_updates += 1
        return log

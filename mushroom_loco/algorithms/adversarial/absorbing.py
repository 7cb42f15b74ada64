"""The absorbing-state treatment of Kostrikov et al. ("Discriminator-Actor-Critic", ICLR 2019) for
the batched style reward: a fall leads into an absorbing state that the discriminator scores like
any other, so what falling is worth is learned instead of fixed at zero.

Every discriminator input gets one more column per frame, the absorbing indicator (0 on real
states). Expert pairs never fall, so their indicator is 0; each fall of the agent adds the pair
(s_abs, s_abs) — zeros with the indicator 1 — to the agent's samples. The falling step's reward
gains the value of staying absorbed for ever, γ / (1 − γ) · r(s_abs, s_abs), as the bootstrap the
falling world no longer gets. With a reward that can be negative (``logit``) a fall then costs
what the discriminator thinks of it, and standing still is not free either: the survival and
termination biases of −log(1 − D) and log D both go away.
"""

from __future__ import annotations

import numpy as np

from mushroom_loco.algorithms.adversarial.batched import StyleReward
from mushroom_loco.algorithms.adversarial.component import AdversarialComponent


def with_indicator(rows: np.ndarray, n_frames: int, value: float = 0.0) -> np.ndarray:
    """(N, K·size) frame windows → (N, K·(size + 1)), each frame followed by the indicator ``value``."""
    rows = np.asarray(rows, dtype=np.float32)
    frames = rows.reshape(len(rows), n_frames, -1)
    flag = np.full((len(rows), n_frames, 1), value, dtype=np.float32)
    return np.concatenate([frames, flag], axis=2).reshape(len(rows), -1)


def absorbing_row(size: int, n_frames: int) -> np.ndarray:
    """(1, K·(size + 1)): the absorbing state's window, zeros with every indicator at 1."""
    return with_indicator(np.zeros((1, n_frames * size)), n_frames, 1.0)


class AbsorbingStyleReward(StyleReward):
    """``StyleReward`` whose discriminator also scores the absorbing state after a fall.

    Args:
        component: the discriminator, ``n_input`` = K·(group size + 1), its positives with the
            indicator columns (``with_indicator``);
        gamma: the discount the falling step's absorbing value is summed with;
        (the rest as ``StyleReward``).
    """

    def __init__(
        self,
        component: AdversarialComponent,
        group: str,
        n_frames: int,
        gamma: float,
        reward_group: str = "style",
        reward_weight: float = 1.0,
        seed: int = 0,
    ) -> None:
        super().__init__(component, group, n_frames, reward_group, reward_weight, seed)
        if not 0 <= gamma < 1:
            raise ValueError(f"the absorbing state's value needs 0 <= gamma < 1, got {gamma}")
        self.gamma = float(gamma)
        self.n_falls = 0

    def input_size(self, group_size: int) -> int:
        return (group_size + 1) * self.n_frames  # each frame with its absorbing indicator

    def step(self, info: dict) -> np.ndarray:
        """The style reward (N,) of the step; a falling world's adds γ/(1 − γ)·r(absorbing)."""
        features = with_indicator(self.window.push(info[f"obs_{self.group}"]), self.n_frames)
        reward = self.component.reward(features)
        falls = np.asarray(info.get("absorbing", np.zeros(len(reward), dtype=bool)), dtype=bool)
        self._features.append(features)
        if falls.any():
            absorbing = absorbing_row(self.window.size, self.n_frames)
            reward = reward + falls * (self.gamma / (1.0 - self.gamma)) * self.component.reward(absorbing)[0]
            self._features.append(np.repeat(absorbing, int(falls.sum()), axis=0))
            self.n_falls += int(falls.sum())
        self._rewards.append(reward)
        return self.reward_weight * reward

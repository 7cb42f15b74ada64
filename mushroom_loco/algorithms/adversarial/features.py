"""What the discriminator sees of the agent's experience (feature sources):

TransitionFeatures  (s[mask], a) or (s[mask], s'[mask]) of single transitions: the GAIL family
                    on a mushroom-rl dataset, the mask picking observation parts
FrameWindow         the last K frames of an env observation group (e.g. ``"disc"``), per world,
                    for batched rollouts: AMP's (s, s') is K = 2, MimicKit's history K = 10
a group as it is    ``info["obs_disc_diff"]``: ADD's reference − agent difference, computed by
                    the env from time-aligned states (no class needed: the rows are the features)
"""

from __future__ import annotations

import numpy as np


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
        self.state_only, self.act_dim = state_only, int(act_dim)
        n_obs = int(mask.sum())
        self.size = 2 * n_obs if state_only else n_obs + act_dim

    def __call__(self, states: np.ndarray, actions: np.ndarray | None, next_states: np.ndarray) -> np.ndarray:
        second = next_states[:, self.mask] if self.state_only else actions
        if second is None:
            raise ValueError("state-action imitation needs actions; the demonstrations have none")
        return np.concatenate([states[:, self.mask], second], axis=1).astype(np.float32)


class FrameWindow:
    """Per-world windows of the last ``n_frames`` rows of a feature group, oldest first.

    ``reset(ids, rows)`` fills a world's window with its first frame (a new episode has no past);
    ``push(rows)`` appends the frame after a step for all worlds and returns the (N, K·size)
    windows. Call ``push`` with the *post-step* features before resetting finished worlds, so a
    window never spans two episodes.
    """

    def __init__(self, n_worlds: int, size: int, n_frames: int = 2) -> None:
        if n_frames < 1:
            raise ValueError(f"a frame window needs n_frames >= 1, got {n_frames}")
        self.n_frames, self.size = int(n_frames), int(size)
        self.frames = np.zeros((n_worlds, self.n_frames, self.size), dtype=np.float32)

    def reset(self, ids: np.ndarray, rows: np.ndarray) -> None:
        self.frames[ids] = np.asarray(rows, dtype=np.float32)[:, None, :]

    def push(self, rows: np.ndarray) -> np.ndarray:
        self.frames[:, :-1] = self.frames[:, 1:]
        self.frames[:, -1] = rows
        return self.frames.reshape(len(self.frames), -1).copy()

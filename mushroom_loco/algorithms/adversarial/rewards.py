"""Style rewards from discriminator logits l (D = sigmoid(l) for the BCE-trained ones):

  log_one_minus   −log(1 − D + 1e-8)          GAIL family (the thesis)
  clipped_log     −log(max(1 − D, 1e-4))      MimicKit AMP and ADD
  least_squares   max(0, 1 − ¼(l − 1)²)       AMP (Peng 2021), on the raw output l
  logit           log D − log(1 − D) = l, clipped to ±10   AIRL (Fu et al. 2018); with absorbing
                  states (``absorbing.py``, Kostrikov et al. 2019) neither living nor falling pays

each multiplied by the config's ``reward_scale``.
"""

from __future__ import annotations

from collections.abc import Callable

import torch

from mushroom_loco.registry import Registry

REWARDS: Registry[Callable[[torch.Tensor], torch.Tensor]] = Registry("discriminator reward")


def log_one_minus(logits: torch.Tensor) -> torch.Tensor:
    return -torch.log(1.0 - torch.sigmoid(logits) + 1e-8)


def clipped_log(logits: torch.Tensor) -> torch.Tensor:
    return -torch.log(torch.clamp(1.0 - torch.sigmoid(logits), min=1e-4))


def least_squares(logits: torch.Tensor) -> torch.Tensor:
    return torch.clamp(1.0 - 0.25 * (logits - 1.0) ** 2, min=0.0)


def logit(logits: torch.Tensor) -> torch.Tensor:
    return torch.clamp(logits, -LOGIT_REWARD_CLIP, LOGIT_REWARD_CLIP)


LOGIT_REWARD_CLIP = 10.0
REWARDS.register("log_one_minus", log_one_minus)
REWARDS.register("logit", logit)
REWARDS.register("clipped_log", clipped_log)
REWARDS.register("least_squares", least_squares)

"""The adversarial component shared by GAIL, GAILfO, VAIL, VAILfO, AMP and ADD, and its parts."""

from mushroom_loco.algorithms.adversarial.component import AdversarialComponent
from mushroom_loco.algorithms.adversarial.config import LEGACY, DiscriminatorConfig
from mushroom_loco.algorithms.adversarial.features import FrameWindow, TransitionFeatures
from mushroom_loco.algorithms.adversarial.losses import LOSSES, bernoulli_entropy, gradient_penalty
from mushroom_loco.algorithms.adversarial.positives import (
    ExpertSamples,
    MotionLibrarySamples,
    PositiveSamples,
    ZeroSamples,
)
from mushroom_loco.algorithms.adversarial.presets import PRESETS, preset, preset_with_changes
from mushroom_loco.algorithms.adversarial.replay import ReplayBuffer
from mushroom_loco.algorithms.adversarial.rewards import REWARDS

__all__ = [
    "LEGACY",
    "LOSSES",
    "PRESETS",
    "REWARDS",
    "AdversarialComponent",
    "DiscriminatorConfig",
    "ExpertSamples",
    "FrameWindow",
    "MotionLibrarySamples",
    "PositiveSamples",
    "ReplayBuffer",
    "TransitionFeatures",
    "ZeroSamples",
    "bernoulli_entropy",
    "gradient_penalty",
    "preset",
    "preset_with_changes",
]

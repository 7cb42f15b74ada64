"""Imitation algorithms as mushroom-rl agents."""

from mushroom_loco.algorithms.adversarial import (
    PRESETS,
    AdversarialComponent,
    DiscriminatorConfig,
    TransitionFeatures,
    preset,
)
from mushroom_loco.algorithms.agent_files import load_agent_file
from mushroom_loco.algorithms.checkpoint import CheckpointError
from mushroom_loco.algorithms.demonstrations import DemonstrationError, Demonstrations
from mushroom_loco.algorithms.discriminators import Discriminator, VariationalDiscriminator
from mushroom_loco.algorithms.gail import AMP, AMP_BCE, GAIL, AdversarialImitation, GAILfO
from mushroom_loco.algorithms.on_policy_runner import OnPolicyRunner
from mushroom_loco.algorithms.policy_optimizers import PolicyOptimizerConfig
from mushroom_loco.algorithms.ppo import BatchedPPO, PPOConfig
from mushroom_loco.algorithms.rollout_storage import RolloutStorage
from mushroom_loco.algorithms.vail import VAIL, VAILfO

__all__ = [
    "AMP",
    "AMP_BCE",
    "GAIL",
    "PRESETS",
    "VAIL",
    "AdversarialImitation",
    "AdversarialComponent",
    "BatchedPPO",
    "CheckpointError",
    "DemonstrationError",
    "Demonstrations",
    "Discriminator",
    "DiscriminatorConfig",
    "GAILfO",
    "OnPolicyRunner",
    "PPOConfig",
    "PolicyOptimizerConfig",
    "RolloutStorage",
    "TransitionFeatures",
    "VAILfO",
    "VariationalDiscriminator",
    "load_agent_file",
    "preset",
]

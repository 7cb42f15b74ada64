"""What an APEX or MAP method is (``Method``: the action prior, the critics, where the imitation
reward comes from) and the discriminator style reward of the adversarial ones on a batched env."""

from __future__ import annotations

from dataclasses import dataclass

from mushroom_loco.algorithms.adversarial import (
    AdversarialComponent,
    DiscriminatorConfig,
    MotionLibrarySamples,
    ZeroSamples,
    preset_with_changes,
)
from mushroom_loco.algorithms.adversarial.batched import StateFeatures, StyleReward
from mushroom_loco.datasets import MotionLibrary


@dataclass(frozen=True)
class Method:
    """What distinguishes APEX from its baselines: the action prior, the number of critics, and
    where the imitation reward comes from (the env's terms, or a discriminator ``adversarial`` on
    the observation group ``features``, K = ``n_frames`` frames per sample); ``tracking`` turns on
    the env's reference tracking (future frames observed, pose-error termination)."""

    prior: bool
    multi_critic: bool
    adversarial: str | None = None  # a preset of adversarial.PRESETS
    features: str = "disc"
    n_frames: int = 2
    tracking: bool = False
    reward_weights: str | None = None  # overrides the experiment's reward_weights


def discriminator_config(method: Method, changes: DiscriminatorConfig) -> DiscriminatorConfig | None:
    """The method's preset with the fields of ``changes`` that differ from their defaults applied
    (None for a method without a discriminator)."""
    if method.adversarial is None:
        return None
    return preset_with_changes(method.adversarial, changes)


def reference_library(core) -> MotionLibrary:
    """A ``MotionLibrary`` of the env's reference clip(s), clamped at their ends (the clips are
    not cyclic; see ``datasets.MotionLibrary``)."""
    hooks = [h for h in core.hooks if hasattr(h, "clips") or hasattr(h, "clip")]
    if not hooks:
        raise ValueError("an adversarial method needs an env with a reference clip (a Go2 reference task)")
    clips = getattr(hooks[0], "clips", None) or (hooks[0].clip,)
    return MotionLibrary(list(clips), loop=False)


def style_reward(
    method: Method, config: DiscriminatorConfig, env, seed: int, weight: float | None = None
) -> StyleReward:
    """The discriminator of an adversarial method on a batched env: AMP's positives are K-frame
    windows of the reference clips' features by the env's own terms, ADD's the zero difference.
    ``weight`` scales the reward; None: the control step dt (per second, like every Go2 reward:
    APEX's weights are × dt)."""
    size = env.observations[method.features].dim * method.n_frames
    if method.features == "disc_diff":
        positives = ZeroSamples(size)
    else:
        positives = MotionLibrarySamples(
            reference_library(env.core), StateFeatures(env.core, method.features), method.n_frames
        )
    component = AdversarialComponent(size, config, positives)
    scale = env.dt if weight is None else weight
    return StyleReward(component, method.features, method.n_frames, "style", scale, seed=seed)

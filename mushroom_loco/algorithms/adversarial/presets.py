"""The adversarial methods as named value sets of ``DiscriminatorConfig``.

  GAIL, GAILfO, VAIL, VAILfO  the thesis's discriminator: BCE + 1e-3 entropy,
                               −log(1 − D); the VAIL pair adds the bottleneck (agent class)
  AMP                          least squares (Peng 2021; AMP_for_hardware): D(expert) → +1,
                               D(agent) → −1, gradient penalty 10 on expert samples, reward
                               2·max(0, 1 − ¼(d − 1)²), r = 0.7 r_style + 0.3 r_task, replay
  AMP_BCE                      MimicKit's AMP: BCE, gradient penalty 5 on expert and agent samples,
                               logit regularization 0.01, weight decay 1e-4, reward
                               −2·log(max(1 − D, 1e-4)), replay
  ADD                          MimicKit's ADD: the positive is the zero difference, a mean-|x|
                               normalizer (zero stays zero), BCE, gradient penalty 2 on both
                               sides, the same reward
  MAP_AMP                      MAP's G1 AMP: AMP_BCE with the gradient penalty lowered to 0.5 (its
                               "loss weight 2.0" has no counterpart under Adam's scale invariance)

Weight decay is the older MimicKit form (a loss term on the weights; the newer one is SGD's
weight_decay); step counts are capped (``max_steps``) rather than MimicKit's 2 epochs of
2 × num_envs minibatches, a strength our small budgets need (issue 14's collapse finding).

What the features are (s, a), (s, s'), a K-frame window or the reference − agent difference and
where the positives come from is the caller's choice (``positives.py``, ``features.py``); the
presets fix the discriminator's loss, reward and strength.
"""

from __future__ import annotations

from dataclasses import fields, replace

from mushroom_loco.algorithms.adversarial.config import DiscriminatorConfig
from mushroom_loco.registry import Registry

PRESETS: Registry[DiscriminatorConfig] = Registry("adversarial preset")

_THESIS = DiscriminatorConfig()
for _name in ("GAIL", "GAILfO", "VAIL", "VAILfO"):
    PRESETS.register(_name, _THESIS)

_STYLE = dict(  # what the AMP and ADD presets share: MimicKit/AMP_for_hardware's training scale
    hidden=(1024, 512),
    activation="relu",
    lr=1e-4,
    batch_size=4096,
    entropy_coef=0.0,
    fit_every=1,
    max_steps=8,
    reward_scale=2.0,
)
PRESETS.register(
    "AMP",
    replace(
        _THESIS,
        **_STYLE,
        loss="least_squares",
        grad_penalty=10.0,
        grad_penalty_on="expert",
        reward="least_squares",
        replay_size=1_000_000,
        env_reward_fraction=0.3,
    ),
)
# MimicKit's BCE discriminator, shared by its AMP and ADD
_MIMICKIT = dict(
    _STYLE, loss="bce", grad_penalty_on="both", logit_reg=0.01, weight_decay=1e-4, reward="clipped_log"
)
PRESETS.register("AMP_BCE", replace(_THESIS, **_MIMICKIT, grad_penalty=5.0, replay_size=200_000))
PRESETS.register("ADD", replace(_THESIS, **_MIMICKIT, grad_penalty=2.0, normalizer="mean_abs"))
# MAP (section 4) weakens MimicKit's AMP discriminator for the G1: gradient penalty 0.5
PRESETS.register("MAP_AMP", replace(PRESETS.get("AMP_BCE"), grad_penalty=0.5))


def preset(name: str, **overrides) -> DiscriminatorConfig:
    """The preset ``name`` with some fields changed, e.g. ``preset("AMP", lr=5e-5)``."""
    known = {f.name for f in fields(DiscriminatorConfig)}
    unknown = sorted(set(overrides) - known)
    if unknown:
        raise TypeError(f"unknown discriminator options {unknown}; expected some of {sorted(known)}")
    return replace(PRESETS.get(name), **overrides)


def preset_with_changes(name: str, config: DiscriminatorConfig) -> DiscriminatorConfig:
    """The preset ``name`` with the fields of ``config`` that differ from ``DiscriminatorConfig()``'s
    defaults: how an experiment's ``disc_`` options apply (experiment_launcher passes every option,
    so an option left at its default means "the method's preset value")."""
    defaults = DiscriminatorConfig()
    changed = {
        f.name: getattr(config, f.name)
        for f in fields(config)
        if getattr(config, f.name) != getattr(defaults, f.name)
    }
    return replace(PRESETS.get(name), **changed)

"""The shipped G1 clip library: name → walk plan (all start and end standing).

Every clip has >= 12 s of stepping. The fast walk steps quicker rather than longer: with flat
feet and a level pelvis, the leg reach at this pelvis height limits a step to about 0.33 m.
"""

from __future__ import annotations

import math

from .footsteps import WalkPlan

PELVIS_HEIGHT = 0.72

CLIP_PLANS: dict[str, WalkPlan] = {
    "walk_0.3": WalkPlan(step_length=0.15, step_duration=0.5, n_steps=24, pelvis_height=PELVIS_HEIGHT),
    "walk_0.5": WalkPlan(step_length=0.25, step_duration=0.5, n_steps=24, pelvis_height=PELVIS_HEIGHT),
    "walk_0.8": WalkPlan(
        step_length=0.32,
        step_duration=0.4,
        n_steps=30,
        double_support_fraction=0.1,
        pelvis_height=PELVIS_HEIGHT,
    ),
    "curve_0.5_left": WalkPlan(
        step_length=0.25, step_duration=0.5, n_steps=24, turn_rate=0.3, pelvis_height=PELVIS_HEIGHT
    ),
    "turn_in_place_left": WalkPlan(
        step_length=0.0, step_duration=0.5, n_steps=24, turn_rate=0.5, pelvis_height=PELVIS_HEIGHT
    ),
    "lateral_0.2_left": WalkPlan(
        step_length=0.1,
        step_duration=0.5,
        n_steps=24,
        direction=math.pi / 2,
        step_width=0.25,
        pelvis_height=PELVIS_HEIGHT,
    ),
    "walk_0.5_swing_arms": WalkPlan(
        step_length=0.25, step_duration=0.5, n_steps=24, arms="swing", pelvis_height=PELVIS_HEIGHT
    ),
}

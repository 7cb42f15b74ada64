"""The qpos/qvel layout of a robot's model, re-exported where the environments have always found
it; it lives in ``mushroom_loco.robots.layout`` so that datasets and tools can use it without
importing the environments (and through them mushroom-rl, torch and PyBullet)."""

from mushroom_loco.robots.layout import StateLayout, as_index

__all__ = ["StateLayout", "as_index"]

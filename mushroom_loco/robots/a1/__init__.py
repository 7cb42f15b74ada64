"""Unitree A1 (12 DoF quadruped): spec and MJCF written from Unitree's published numbers."""

from mushroom_loco.robots.a1.spec import A1

__all__ = ["A1"]

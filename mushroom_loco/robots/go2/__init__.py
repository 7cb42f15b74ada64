"""Unitree Go2 (12 DoF quadruped): spec and MJCF written from Unitree's published numbers."""

from mushroom_loco.robots.go2.spec import GO2

__all__ = ["GO2"]

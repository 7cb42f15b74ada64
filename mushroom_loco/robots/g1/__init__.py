"""Unitree G1 (29 DoF humanoid, rev 1.0): spec and MJCF written from Unitree's published numbers."""

from mushroom_loco.robots.g1.spec import G1

__all__ = ["G1"]

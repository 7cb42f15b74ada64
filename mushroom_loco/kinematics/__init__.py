"""Kinematics of a robot's state: where qpos/qvel entries live (``StateLayout``) and the quantities
terms read from (N, ...) states (``StateView``). Environments and dataset importers both use them,
so neither has to import the other."""

from mushroom_loco.kinematics.layout import StateLayout, as_index
from mushroom_loco.kinematics.view import LayoutSlices, StateView

__all__ = ["LayoutSlices", "StateLayout", "StateView", "as_index"]

"""Reference clips shipped as package data of a robot (``robots/<robot>/reference/<name>.npz``),
loaded by name and validated against the robot; ``go2_clips`` and ``g1_clips`` name them."""

from __future__ import annotations

from pathlib import Path

from mushroom_loco import robots
from mushroom_loco.datasets import TrajectoryDataset, load_dataset
from mushroom_loco.registry import Registry
from mushroom_loco.robots import get_robot


def clip_folder(robot: str) -> Path:
    """Where a robot's shipped clips lie."""
    return Path(robots.__file__).parent / robot / "reference"


def shipped_clip(robot: str, clips: Registry[str], name: str) -> TrajectoryDataset:
    """The clip ``name`` of ``clips`` (a registry of the robot's shipped clips), loaded and validated.

    Raises :class:`~mushroom_loco.registry.UnknownNameError` (a KeyError and ValueError) listing the
    valid names for an unknown one.
    """
    clips.get(name)
    return load_dataset(clip_folder(robot) / f"{name}.npz", robot=get_robot(robot))

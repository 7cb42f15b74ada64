"""Go2 reference motions shipped with the package: the APEX authors' clips (marmotlab/APEX, MIT,
© 2024 MARMot Lab @ NUS-ME) converted by :mod:`mushroom_loco.datasets.importers.apex`; see README.md
in robots/go2/reference for sources and conversion.
"""

from __future__ import annotations

from pathlib import Path

from mushroom_loco import robots
from mushroom_loco.datasets import TrajectoryDataset, load_dataset
from mushroom_loco.registry import Registry
from mushroom_loco.robots import get_robot

CLIP_FOLDER = Path(robots.__file__).parent / "go2" / "reference"
"""Where the clips lie: package data of the robot (``robots/go2/reference``)."""

CLIP_SOURCES: Registry[str] = Registry("Go2 reference clip")
"""Clip name → the APEX ``imitation_data/`` file it was converted from."""
for _name, _file in (
    ("trot", "animal_mocap/go2_retarget_trot.csv"),
    ("pace", "animal_mocap/go2_retarget_pace.csv"),
    ("canter", "animal_mocap/go2_retarget_canter_2ms.csv"),
    ("pronk", "walk_these_ways/wtw_pronking.csv"),
    ("gait_switch", "gait_switch/amble_pronk_pace_trot_canter.csv"),
):
    CLIP_SOURCES.register(_name, _file)


def clip_names() -> tuple[str, ...]:
    return CLIP_SOURCES.names()


def reference_clip(name: str) -> TrajectoryDataset:
    """The shipped clip ``name`` (one of :func:`clip_names`), loaded and validated against the Go2.

    Raises :class:`~mushroom_loco.registry.UnknownNameError` (a KeyError and ValueError) listing the
    valid names for an unknown one.
    """
    CLIP_SOURCES.get(name)
    return load_dataset(CLIP_FOLDER / f"{name}.npz", robot=get_robot("go2"))


__all__ = ["CLIP_SOURCES", "clip_names", "reference_clip"]

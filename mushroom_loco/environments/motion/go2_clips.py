"""Go2 reference motions shipped with the package: the APEX authors' clips (marmotlab/APEX, MIT,
© 2024 MARMot Lab @ NUS-ME) converted by :mod:`mushroom_loco.datasets.importers.apex`; see README.md
in robots/go2/reference for sources and conversion.
"""

from __future__ import annotations

from mushroom_loco.datasets import TrajectoryDataset
from mushroom_loco.environments.motion.clips import clip_folder, shipped_clip
from mushroom_loco.registry import Registry

CLIP_FOLDER = clip_folder("go2")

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
    """The shipped clip ``name`` (one of :func:`clip_names`), validated against the Go2."""
    return shipped_clip("go2", CLIP_SOURCES, name)


__all__ = ["CLIP_SOURCES", "clip_names", "reference_clip"]

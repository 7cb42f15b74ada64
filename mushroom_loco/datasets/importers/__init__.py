"""Importers of other projects' reference motions into :class:`~mushroom_loco.datasets.TrajectoryDataset`.

- :mod:`.apex`: the APEX authors' Go2 CSVs (marmotlab/APEX, MIT); also a converter CLI,
  ``python -m mushroom_loco.datasets.importers.apex --out DIR [NAME=]FILE...``.
- :mod:`.amp_for_hardware`: AMP_for_hardware's A1 motions (JSON ``.txt``; the mocap is CC BY-NC 4.0,
  so none is shipped: users bring their own download).
- :mod:`.locomujoco`: LocoMuJoCo v0.4's A1 and early-G1 trajectories (NPZ of ``q_``/``dq_`` arrays,
  MIT); ``robot="g1"`` retargets the early G1's legs and waist onto our 29-DoF G1.
- :mod:`.lafan1`: Unitree's LAFAN1 retargeted G1 motions (CSV of 36 columns at 30 FPS; LAFAN1 is
  CC BY-NC-ND 4.0, so none is shipped: users bring their own download).
- :mod:`.registry`: ``IMPORTERS``, all of them by name (``IMPORTERS.get("apex")(path, **options)``).

Names are imported on first use, so that running a submodule with ``python -m`` does not import it twice.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "apex": ("APEX_COLUMNS", "load_apex_csv", "read_apex_columns"),
    "amp_for_hardware": (
        "AMP_COLUMNS",
        "AMP_FIELDS",
        "LEG_ORDERS",
        "ROOT_OFFSETS",
        "load_amp_motion",
        "read_amp_motion",
    ),
    "lafan1": ("LAFAN1_COLUMNS", "LAFAN1_JOINTS", "load_lafan1_csv", "read_lafan1_csv"),
    "locomujoco": (
        "G1_ARM_JOINTS",
        "G1_JOINT_SOURCES",
        "G1_LEG_OFFSETS",
        "LOCOMUJOCO_A1_TRUNK_HEIGHT",
        "LOCOMUJOCO_G1_PELVIS_HEIGHT",
        "load_locomujoco_npz",
        "read_locomujoco_npz",
    ),
    "registry": ("IMPORTERS", "Importer"),
}
_MODULE_OF = {name: module for module, names in _EXPORTS.items() for name in names}

__all__ = sorted(_MODULE_OF)


def __getattr__(name: str) -> Any:
    if name in _MODULE_OF:
        return getattr(importlib.import_module(f".{_MODULE_OF[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

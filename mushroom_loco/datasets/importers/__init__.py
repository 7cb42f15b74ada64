"""Importers of other projects' reference motions into :class:`~mushroom_loco.datasets.TrajectoryDataset`.

- :mod:`.apex`: the APEX authors' Go2 CSVs (marmotlab/APEX, MIT); also a converter CLI,
  ``python -m mushroom_loco.datasets.importers.apex --out DIR [NAME=]FILE...``.

Names are imported on first use, so that running a submodule with ``python -m`` does not import it twice.
"""

from __future__ import annotations

from typing import Any

__all__ = ["APEX_COLUMNS", "load_apex_csv", "read_apex_columns"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        from . import apex

        return getattr(apex, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

"""``IMPORTERS``: every reference-motion importer by name, so that a command line can list them and run
one as ``IMPORTERS.get(name)(path, **options)`` without knowing its module.

Each importer takes the file path and keyword options, always including ``robot`` (a name of
:mod:`mushroom_loco.robots`) and ``frequency`` (Hz to resample to; None keeps the file's rate), and
returns a validated :class:`TrajectoryDataset`. A motion that cannot be mapped (missing joint,
unknown robot, wrong width, NaNs) raises :class:`DatasetError` whose ``field`` names the part.
"""

from __future__ import annotations

import inspect
import math
import os
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from mushroom_loco.datasets.format import DatasetError, TrajectoryDataset
from mushroom_loco.datasets.importers.amp_for_hardware import load_amp_motion, resolve_robot
from mushroom_loco.datasets.importers.apex import load_apex_csv
from mushroom_loco.datasets.importers.lafan1 import load_lafan1_csv
from mushroom_loco.datasets.importers.locomujoco import load_locomujoco_npz
from mushroom_loco.datasets.resampling import resample
from mushroom_loco.datasets.validation import validate
from mushroom_loco.registry import Registry
from mushroom_loco.robots import RobotSpec


@dataclass(frozen=True)
class Importer:
    """One importer: ``load(path, **options)``, a one-line description and the usual file suffixes."""

    name: str
    load: Callable[..., TrajectoryDataset]
    description: str
    suffixes: tuple[str, ...] = ()

    @property
    def options(self) -> dict[str, Any]:
        """Keyword options besides the path, name -> default (a CLI can coerce strings by its type)."""
        parameters = list(inspect.signature(self.load).parameters.values())[1:]
        return {p.name: p.default for p in parameters}

    def __call__(self, path: str | os.PathLike[str], **options: Any) -> TrajectoryDataset:
        unknown = sorted(set(options) - set(self.options))
        if unknown:
            raise TypeError(
                f"importer {self.name!r} takes the options {', '.join(self.options)}; "
                f"got {', '.join(unknown)}"
            )
        if "frequency" in options:
            _check_frequency(options["frequency"])
        return self.load(path, **options)


def _check_frequency(frequency: Any) -> None:
    """The common ``frequency`` option: None (keep the file's rate) or a positive, finite number of Hz."""
    if frequency is None:
        return
    if isinstance(frequency, bool) or not isinstance(frequency, (int, float)) or not math.isfinite(frequency):
        raise DatasetError(
            "frequency", f"expected a number of Hz to resample to (or None), got {frequency!r}"
        )
    if frequency <= 0:
        raise DatasetError("frequency", f"expected a rate > 0 Hz, got {frequency!r}")


def load_apex(
    path: str | os.PathLike[str],
    robot: str | RobotSpec = "go2",
    frequency: float | None = None,
    source: str | None = None,
) -> TrajectoryDataset:
    """:func:`~.apex.load_apex_csv` with the common ``robot`` (unknown name: DatasetError) and
    ``frequency`` options; the CSVs are 50 Hz."""
    spec = resolve_robot(robot)
    dataset = load_apex_csv(path, robot=spec, source=source)
    if frequency is not None and not math.isclose(float(frequency), dataset.frequency, rel_tol=1e-9):
        dataset = resample(dataset, float(frequency))
        validate(dataset, robot=spec)
    return dataset


IMPORTERS: Registry[Importer] = Registry("importer")
for _importer in (
    Importer(
        "apex",
        load_apex,
        "APEX (marmotlab/APEX, MIT) Go2 reference gaits: CSV of 40 or 52 columns at 50 Hz",
        (".csv",),
    ),
    Importer(
        "amp_for_hardware",
        load_amp_motion,
        "AMP_for_hardware A1 mocap motions: JSON .txt of 61-value frames (data CC BY-NC 4.0, bring your own)",
        (".txt", ".json"),
    ),
    Importer(
        "locomujoco",
        load_locomujoco_npz,
        "LocoMuJoCo v0.4 A1 and early-G1 trajectories (robfiras/loco-mujoco, MIT): NPZ of q_/dq_ arrays "
        "at 500 Hz; robot=a1 or g1",
        (".npz",),
    ),
    # No suffix: .csv stays APEX's for --format auto; LAFAN1 files need --format lafan1.
    Importer(
        "lafan1",
        load_lafan1_csv,
        "Unitree LAFAN1 retargeted G1 29-DoF motions: headerless CSV of 36 columns at 30 FPS "
        "(data CC BY-NC-ND 4.0, bring your own; a .csv: pass --format lafan1)",
    ),
):
    IMPORTERS.register(_importer.name, _importer)

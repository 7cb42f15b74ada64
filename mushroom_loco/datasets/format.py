"""The in-memory trajectory dataset and the error raised when one is malformed.

The on-disk ``.npz`` layout mirrors this dataclass one array per field, so what is
validated in memory is exactly what gets written (see :mod:`.io`).
"""

from __future__ import annotations

import copy as _copy
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from mushroom_loco.kinematics.layout import StateLayout
from mushroom_loco.robots.spec import FREE_NQ

FORMAT_VERSION = 1

REQUIRED_ARRAYS = ("qpos", "qvel", "split_points")
# Optional arrays with one row per sample; ``action_mode`` is optional too but is a 0-d string.
ROW_ARRAYS = ("actions", "goals", "feet_pos", "contacts")
OPTIONAL_FIELDS = ROW_ARRAYS + ("action_mode",)
# Every key an ``.npz`` file may carry; anything else is treated as a typo.
FILE_KEYS = frozenset(REQUIRED_ARRAYS + OPTIONAL_FIELDS + ("metadata", "last"))

REQUIRED_METADATA = ("format_version", "robot", "joint_names", "frequency", "source")
ACTION_MODES = ("torque", "position")


class DatasetError(ValueError):
    """A dataset that does not follow the format.

    ``field`` names the offending key (``"qvel"``, ``"metadata.frequency"``, ...) so that
    callers and tests can react to *which* part is wrong, not only read the message.
    """

    def __init__(self, field: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field = field
        self.message = message

    def __reduce__(self) -> tuple[Any, ...]:  # keep it picklable for multiprocessing
        return (type(self), (self.field, self.message))


@dataclass(eq=False)
class TrajectoryDataset:
    """Trajectories of a floating-base robot, stacked row-wise.

    Trajectory ``i`` is rows ``split_points[i]:split_points[i + 1]`` of every array.
    Arrays are not validated on construction (operations build intermediate datasets);
    call :func:`mushroom_loco.datasets.validate` or save/load to check them.
    """

    qpos: np.ndarray
    qvel: np.ndarray
    split_points: np.ndarray
    metadata: dict[str, Any] = field(default_factory=dict)
    actions: np.ndarray | None = None
    action_mode: str | None = None
    goals: np.ndarray | None = None
    feet_pos: np.ndarray | None = None
    contacts: np.ndarray | None = None

    @property
    def frequency(self) -> float:
        """Sampling frequency in Hz (rows per second)."""
        return float(self.metadata["frequency"])

    @property
    def dt(self) -> float:
        return 1.0 / self.frequency

    @property
    def robot(self) -> str:
        return str(self.metadata["robot"])

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(self.metadata["joint_names"])

    @property
    def goal_names(self) -> tuple[str, ...] | None:
        names = self.metadata.get("goal_names")
        return None if names is None else tuple(names)

    @property
    def layout(self) -> StateLayout:
        """Where base and hinges live in qpos/qvel: the free joint first, then the joints."""
        return StateLayout.floating_base(self.qpos.shape[1] - FREE_NQ)

    @property
    def n_trajectories(self) -> int:
        return int(len(self.split_points) - 1)

    def __len__(self) -> int:
        return int(self.qpos.shape[0])

    def trajectory_lengths(self) -> np.ndarray:
        return np.diff(np.asarray(self.split_points, dtype=np.int64))

    def trajectory_slices(self) -> list[slice]:
        sp = [int(s) for s in self.split_points]
        return [slice(a, b) for a, b in zip(sp[:-1], sp[1:], strict=True)]

    def trajectory(self, i: int) -> TrajectoryDataset:
        """Trajectory ``i`` (negative indices allowed) as a one-trajectory dataset."""
        n = self.n_trajectories
        if not -n <= i < n:
            raise IndexError(f"trajectory index {i} out of range for {n} trajectories")
        sl = self.trajectory_slices()[i]
        return self.take_rows(np.arange(sl.start, sl.stop), np.array([0, sl.stop - sl.start]))

    @property
    def last(self) -> np.ndarray:
        """Bool (N,) array, True on the final row of each trajectory (absorbing/reset flags)."""
        last = np.zeros(len(self), dtype=bool)
        ends = np.asarray(self.split_points[1:], dtype=np.int64) - 1
        last[ends[ends >= 0]] = True
        return last

    @property
    def first(self) -> np.ndarray:
        """Bool (N,) array, True on the first row of each trajectory."""
        first = np.zeros(len(self), dtype=bool)
        first[np.asarray(self.split_points[:-1], dtype=np.int64)] = True
        return first

    def present_fields(self) -> tuple[str, ...]:
        """Names of the optional fields that are set, in a fixed order."""
        return tuple(name for name in OPTIONAL_FIELDS if getattr(self, name) is not None)

    def row_arrays(self) -> dict[str, np.ndarray]:
        """All per-row arrays that are present, keyed by field name."""
        out = {"qpos": self.qpos, "qvel": self.qvel}
        for name in ROW_ARRAYS:
            value = getattr(self, name)
            if value is not None:
                out[name] = value
        return out

    def take_rows(self, rows: np.ndarray, split_points: np.ndarray) -> TrajectoryDataset:
        """New dataset made of ``rows`` (fancy index, so arrays are copies) and new split points."""
        arrays = {name: np.asarray(value)[rows] for name, value in self.row_arrays().items()}
        return TrajectoryDataset(
            split_points=np.asarray(split_points, dtype=np.int64),
            metadata=_copy.deepcopy(self.metadata),
            action_mode=self.action_mode,
            **arrays,
        )

    def replace(self, **changes: Any) -> TrajectoryDataset:
        """Shallow copy with some fields replaced (like ``dataclasses.replace``)."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return TrajectoryDataset(**values)

    def copy(self) -> TrajectoryDataset:
        """Deep copy: arrays and metadata can be modified without touching the original."""
        values = {}
        for f in fields(self):
            value = getattr(self, f.name)
            values[f.name] = value.copy() if isinstance(value, np.ndarray) else _copy.deepcopy(value)
        return TrajectoryDataset(**values)

    def __repr__(self) -> str:
        extra = ", ".join(self.present_fields())
        return (
            f"TrajectoryDataset(robot={self.metadata.get('robot')!r}, samples={len(self)}, "
            f"trajectories={self.n_trajectories}, frequency={self.metadata.get('frequency')!r}"
            + (f", with {extra}" if extra else "")
            + ")"
        )

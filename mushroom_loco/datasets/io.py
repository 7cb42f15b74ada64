"""Reading and writing datasets as ``.npz`` files.

Files are read with ``allow_pickle=False`` (a dataset must never be able to run code) and
written atomically, so an interrupted save never leaves a truncated file behind.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import tempfile
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np

from .format import FILE_KEYS, ROW_ARRAYS, DatasetError, TrajectoryDataset
from .validation import RobotLike, validate


def save_dataset(dataset: TrajectoryDataset, path: str | os.PathLike[str]) -> Path:
    """Validate ``dataset`` and write it to exactly ``path`` (no suffix is added); return the path.

    The data goes to a temporary file in the same folder, is fsynced, then renamed over
    ``path``: readers see either the old file or the complete new one.
    """
    validate(dataset)
    path = Path(path)
    arrays = _to_arrays(dataset)
    folder = path.parent if str(path.parent) else Path(".")
    folder.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            _write_npz(f, arrays)
            f.flush()
            os.fsync(f.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp_name, 0o666 & ~umask)  # mkstemp makes 0600; a dataset is meant to be shared
        os.replace(tmp_name, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp_name)
        raise
    _fsync_folder(folder)
    return path


def _fsync_folder(folder: Path) -> None:
    """Make the rename itself durable; not possible on every platform, so best effort."""
    try:
        dir_fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dir_fd)
    except OSError:
        pass
    finally:
        os.close(dir_fd)


def _to_arrays(ds: TrajectoryDataset) -> dict[str, np.ndarray]:
    arrays: dict[str, np.ndarray] = {
        "qpos": ds.qpos,
        "qvel": ds.qvel,
        "split_points": np.asarray(ds.split_points, dtype=np.int64),
        "metadata": np.array(json.dumps(ds.metadata, sort_keys=True, allow_nan=False)),
    }
    for name in ROW_ARRAYS:
        value = getattr(ds, name)
        if value is not None:
            arrays[name] = value
    if ds.action_mode is not None:
        arrays["action_mode"] = np.array(ds.action_mode)
    return arrays


def load_dataset(
    path: str | os.PathLike[str],
    robot: RobotLike | None = None,
    frequency: float | None = None,
    velocity_tolerance: float | None = 0.3,
) -> TrajectoryDataset:
    """Read a dataset file and :func:`validate` it (against ``robot`` / ``frequency`` when given).

    Without ``robot`` the file's own ``metadata.robot`` is looked up among mushroom_loco's robots and
    the data checked against it (joint names, widths); a name that is not one of them is refused —
    pass the :class:`~mushroom_loco.robots.RobotSpec` of a robot of your own.

    Raises FileNotFoundError if ``path`` does not exist and :class:`DatasetError` for
    anything unreadable or malformed (``.field`` says which key).
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(errno.ENOENT, f"no dataset file at {path}", str(path))
    raw = _read_npz(path)

    unknown = sorted(set(raw) - FILE_KEYS)
    if unknown:
        raise DatasetError(
            unknown[0],
            f"unknown key(s) {unknown} in {path}; allowed keys are {sorted(FILE_KEYS)} (typo?)",
        )
    for key in ("qpos", "qvel", "metadata"):
        if key not in raw:
            raise DatasetError(key, f"required key {key!r} is missing from {path}")
    split_points = _split_points_from_file(raw, path)

    metadata = _parse_metadata(raw["metadata"])
    action_mode = None
    if "action_mode" in raw:
        action_mode = _scalar_string(raw["action_mode"], "action_mode")
    dataset = TrajectoryDataset(
        qpos=raw["qpos"],
        qvel=raw["qvel"],
        split_points=split_points,
        metadata=metadata,
        action_mode=action_mode,
        **{name: raw[name] for name in ROW_ARRAYS if name in raw},
    )
    if robot is None:
        robot = _registered_robot(dataset.robot, path)
    validate(dataset, robot=robot, frequency=frequency, velocity_tolerance=velocity_tolerance)
    return dataset


def _registered_robot(name: Any, path: Path) -> RobotLike:
    from mushroom_loco.registry import UnknownNameError
    from mushroom_loco.robots import get_robot

    try:
        return get_robot(name)
    except UnknownNameError as err:
        raise DatasetError(
            "metadata.robot",
            f"{path} was recorded for robot {name!r}, not a robot of mushroom_loco ({err}); to load data "
            "of a robot of your own pass its RobotSpec as robot=",
        ) from None


def _write_npz(f, arrays: dict[str, np.ndarray]) -> None:
    """``np.savez_compressed`` with a fixed timestamp on every member, so that the same dataset
    always gives the same bytes (same seed → identical file)."""
    with zipfile.ZipFile(f, mode="w", compression=zipfile.ZIP_DEFLATED) as archive:
        for key, value in arrays.items():
            info = zipfile.ZipInfo(f"{key}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            with archive.open(info, "w", force_zip64=True) as member:
                np.lib.format.write_array(member, np.asanyarray(value), allow_pickle=False)


def _read_npz(path: Path) -> dict[str, np.ndarray]:
    return read_npz_arrays(path)


def read_npz_arrays(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Every array of an ``.npz`` file by name, read without pickle.

    Each member's ``.npy`` header is checked against the member's stored size before any array is
    allocated: a header that claims more data than the file holds (damage, or a crafted file) is a
    :class:`DatasetError` naming the key, never a ``MemoryError`` inside numpy.
    """
    path = Path(path)
    try:
        loaded = np.load(path, allow_pickle=False)
    except (zipfile.BadZipFile, ValueError, OSError, EOFError) as err:
        raise DatasetError("file", f"{path} is not a readable .npz archive ({err})") from None
    if not isinstance(loaded, np.lib.npyio.NpzFile):
        raise DatasetError("file", f"{path} holds a single .npy array, expected an .npz archive")
    out = {}
    with loaded as npz:
        for key in npz.files:
            try:
                _check_member_size(npz.zip, key, path)
                out[key] = npz[key]
            except ValueError as err:  # object arrays need pickle, which is refused
                if isinstance(err, DatasetError):
                    raise
                raise DatasetError(
                    key, f"cannot read {key!r} without pickle ({err}); store plain arrays"
                ) from None
            except (zipfile.BadZipFile, zlib.error, OSError, EOFError, KeyError) as err:
                raise DatasetError("file", f"{path} is corrupt: cannot read {key!r} ({err})") from None
    return out


def _check_member_size(archive: zipfile.ZipFile, key: str, path: Path) -> None:
    """Refuse a member whose ``.npy`` header claims more bytes than the member holds."""
    name = key if key in archive.namelist() else f"{key}.npy"
    info = archive.getinfo(name)
    with archive.open(info) as member:
        try:
            version = np.lib.format.read_magic(member)
            if version == (1, 0):
                shape, _, dtype = np.lib.format.read_array_header_1_0(member, max_header_size=10_000)
            elif version == (2, 0):
                shape, _, dtype = np.lib.format.read_array_header_2_0(member, max_header_size=10_000)
            else:
                return  # a newer header layout: numpy's own reader checks it
        except ValueError as err:
            raise DatasetError(
                key, f"{path}: the header of {key!r} is not a valid .npy header ({err})"
            ) from None
        header_bytes = member.tell()
    if dtype.hasobject:
        return  # refused as needing pickle when read
    claimed = int(np.prod(shape, dtype=object)) * dtype.itemsize
    held = info.file_size - header_bytes
    if claimed > held:
        raise DatasetError(
            key,
            f"{path}: the header of {key!r} claims shape {tuple(shape)} of {dtype} ({claimed} bytes) but "
            f"the file holds {held} bytes for it: damaged or not written by save_dataset",
        )


def _split_points_from_file(raw: dict[str, np.ndarray], path: Path) -> np.ndarray:
    n = int(raw["qpos"].shape[0]) if raw["qpos"].ndim >= 1 else 0
    from_last = None
    if "last" in raw:
        last = raw["last"]
        if last.dtype != np.bool_ or last.shape != (n,):
            raise DatasetError(
                "last", f"expected a bool array of shape ({n},), got {last.dtype} {last.shape}"
            )
        if n == 0 or not last[-1]:
            raise DatasetError("last", "the final row must be marked True (it ends the last trajectory)")
        from_last = np.concatenate([[0], np.flatnonzero(last) + 1]).astype(np.int64)
    if "split_points" in raw:
        sp = raw["split_points"]
        if from_last is not None and not np.array_equal(sp, from_last):
            raise DatasetError(
                "split_points", f"{path} has both split_points and last and they disagree; keep one"
            )
        return sp
    if from_last is None:
        raise DatasetError("split_points", f"required key 'split_points' (or 'last') is missing from {path}")
    return from_last


def _scalar_string(arr: np.ndarray, field: str) -> str:
    if arr.shape != () or arr.dtype.kind != "U":
        raise DatasetError(field, f"expected a 0-d unicode string array, got {arr.dtype} {arr.shape}")
    return str(arr[()])


def _parse_metadata(arr: np.ndarray) -> dict[str, Any]:
    text = _scalar_string(arr, "metadata")
    try:
        metadata = json.loads(text)
    except json.JSONDecodeError as err:
        raise DatasetError("metadata", f"is not valid JSON ({err})") from None
    if not isinstance(metadata, dict):
        raise DatasetError("metadata", f"expected a JSON object, got {type(metadata).__name__}")
    return metadata

"""Atomic file writes: write under a temporary name in the same folder, then rename, so an
interrupted run never leaves a half-written file where a finished one is expected; a disk that
fills on the way says which file and how many bytes, and the previous file stays as it was."""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
from collections.abc import Iterator
from pathlib import Path

_DISK_FULL_ERRNOS = (errno.ENOSPC, errno.EDQUOT)
# torch's writer reports a full disk as a RuntimeError ("file write failed"); below this much free
# space such a failure is taken for a full disk
_NEARLY_FULL_BYTES = 16 * 2**20


class DiskFullError(OSError):
    """The disk (or quota) filled while ``path`` was written; ``needed`` bytes (or at least that
    many, when the size was not known up front) against ``free`` bytes left."""

    def __init__(self, path: Path, needed: int, free: int, known_size: bool = True) -> None:
        amount = f"{needed} bytes" if known_size else f"more than the {needed} bytes written before it filled"
        super().__init__(
            errno.ENOSPC,
            f"no space left to write {path}: it needs {amount}, the disk holding it has {free} bytes free; "
            "free space (or point the run elsewhere) and start the same command again: it resumes from "
            "the last complete checkpoint",
            str(path),
        )
        self.path, self.needed, self.free = path, needed, free


def free_bytes(folder: Path) -> int:
    try:
        return shutil.disk_usage(folder).free
    except OSError:
        return -1


def _is_disk_full(err: BaseException, folder: Path) -> bool:
    if isinstance(err, OSError) and err.errno in _DISK_FULL_ERRNOS:
        return True
    return (
        isinstance(err, RuntimeError)
        and "write" in str(err).lower()
        and 0 <= free_bytes(folder) < _NEARLY_FULL_BYTES
    )


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yields a temporary path beside ``path`` (same suffix); renamed onto ``path`` on success.

    A write that fails for a full disk is re-raised as :class:`DiskFullError` naming ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.tmp{os.getpid()}{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    except (OSError, RuntimeError) as err:
        if isinstance(err, DiskFullError) or not _is_disk_full(err, path.parent):
            raise
        written = tmp.stat().st_size if tmp.exists() else 0
        raise DiskFullError(path, written, free_bytes(path.parent), known_size=False) from err
    finally:
        tmp.unlink(missing_ok=True)


def write_bytes_atomically(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; refused before writing when the disk cannot hold it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    free = free_bytes(path.parent)
    if 0 <= free < len(data):
        raise DiskFullError(path, len(data), free)
    with atomic_path(path) as tmp:
        try:
            with tmp.open("wb") as f:
                f.write(data)
        except OSError as err:
            if err.errno in _DISK_FULL_ERRNOS:
                raise DiskFullError(path, len(data), free_bytes(path.parent)) from err
            raise
    return path

"""Refuse sizes that cannot fit this machine's memory before anything is allocated.

Linux overcommits: a run asking for more than the machine holds is not stopped by a ``MemoryError``
but later by the OOM killer, after minutes or hours of work. So the big allocations (the worlds'
``MjData``, rollout storage, a fit's transitions) are priced first and refused with the numbers.
"""

from __future__ import annotations

import os

from mushroom_loco.utils.errors import OptionError

# a run may take at most this share of the machine's memory (the rest: Python, torch, the OS)
MEMORY_SHARE = 0.8


class MemoryBoundError(OptionError):
    """A requested size whose memory exceeds what this machine has."""


def physical_memory() -> int:
    """Bytes of RAM of this machine (0 where the platform does not say)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return 0


def format_bytes(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if abs(n) < 1024 or unit == "PiB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1024
    raise AssertionError("unreachable")


def check_fits(what: str, count: int, bytes_each: int, name: str) -> None:
    """Refuse ``count`` items of ``bytes_each`` bytes when they exceed ``MEMORY_SHARE`` of the RAM.

    ``what`` describes the items, ``name`` the option to lower (both appear in the message)."""
    total = physical_memory()
    if total <= 0 or bytes_each <= 0:
        return
    needed = int(count) * int(bytes_each)
    budget = int(MEMORY_SHARE * total)
    if needed > budget:
        at_most = max(budget // bytes_each, 0)
        raise MemoryBoundError(
            f"{name}: {count} {what} need about {format_bytes(needed)} ({format_bytes(bytes_each)} each) but "
            f"this machine has {format_bytes(total)} of memory ({MEMORY_SHARE:.0%} usable by a run): at "
            f"most about {at_most} here"
        )


# Resident bytes of an MjData beyond its state arrays (the touched part of its buffer and arena),
# measured with MuJoCo 4.0.1 in a fresh process over 500 worlds: Go2 494 KB and G1 549 KB per world
# against 29 KB and 63 KB of arrays. Measured in-process it would read low (freed pages are reused).
_DATA_BASE_BYTES = 448 * 1024


def world_bytes(model) -> int:
    """Resident bytes of one world's ``MjData`` for ``model`` (MuJoCo reserves more, ``nbuffer`` +
    ``narena``, but touches only part of it): its state arrays plus ``_DATA_BASE_BYTES``."""
    import mujoco
    import numpy as np

    key = (model.nq, model.nv, model.nbody, model.ngeom, model.nsite, model.nu, model.nbuffer)
    if key not in _MEASURED:
        data = mujoco.MjData(model)
        arrays = (getattr(data, name, None) for name in dir(data) if not name.startswith("_"))
        _MEASURED[key] = _DATA_BASE_BYTES + sum(a.nbytes for a in arrays if isinstance(a, np.ndarray))
    return _MEASURED[key]


_MEASURED: dict[tuple, int] = {}

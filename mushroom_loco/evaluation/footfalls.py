"""Which feet move together: duty factors and the pairing of foot-contact signals (trot: the
diagonal pairs, pace: the lateral pairs, pronk: all four feet, bound: the front and the rear pair),
for evaluations (terrain tiles, the multi-gait policy) and plots alike."""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

# pairs of legs by how they are placed (the leg prefix of a foot name: F/R front or rear, R/L side)
PAIR_KINDS = ("diagonal", "lateral", "front-rear")


@dataclass(frozen=True)
class GaitStatistics:
    """``duty``: fraction of steps each foot is in contact; ``correlation``: Pearson correlation of
    two feet's contact signals (+1 together, −1 alternating, NaN if a foot never changes);
    ``in_phase``: the pairs correlated above the threshold; ``pairing``: "diagonal" (trot),
    "lateral" (pace), "front-rear" (bound), "all" (pronk), "none" or "mixed"."""

    duty: dict[str, float]
    correlation: dict[tuple[str, str], float]
    in_phase: tuple[tuple[str, str], ...]
    pairing: str


def contact_statistics(
    contacts: np.ndarray, foot_names: Sequence[str], in_phase_threshold: float = 0.3
) -> GaitStatistics:
    """Duty factors and pairings of (T, n_feet) boolean contacts. Feet are named by their leg
    prefix (``FR_foot`` → FR: front right); the pairing label needs four such feet."""
    contacts = np.asarray(contacts, dtype=bool)
    legs = [_leg(name) for name in foot_names]
    if contacts.ndim != 2 or contacts.shape[1] != len(legs) or len(contacts) == 0:
        raise ValueError(
            f"expected (T > 0, {len(legs)}) contacts for feet {legs}, got shape {contacts.shape}"
        )
    signals = contacts.astype(float)
    correlation = {}
    for i, j in itertools.combinations(range(len(legs)), 2):
        a, b = signals[:, i] - signals[:, i].mean(), signals[:, j] - signals[:, j].mean()
        norm = np.sqrt((a @ a) * (b @ b))
        correlation[(legs[i], legs[j])] = float(a @ b / norm) if norm > 0 else float("nan")
    in_phase = tuple(pair for pair, c in correlation.items() if c > in_phase_threshold)
    return GaitStatistics(
        duty={leg: float(d) for leg, d in zip(legs, signals.mean(axis=0))},
        correlation=correlation,
        in_phase=in_phase,
        pairing=_pairing(legs, set(in_phase)),
    )


def _leg(foot_name: str) -> str:
    return foot_name.split("_")[0]


def _pair_kind(a: str, b: str) -> str | None:
    if len(a) != 2 or len(b) != 2 or not {a[0], b[0]} <= {"F", "R"} or not {a[1], b[1]} <= {"L", "R"}:
        return None
    if a[0] != b[0] and a[1] != b[1]:
        return "diagonal"
    return "lateral" if a[1] == b[1] else "front-rear"


def _pairing(legs: list[str], in_phase: set[tuple[str, str]]) -> str:
    pairs = list(itertools.combinations(legs, 2))
    if not in_phase:
        return "none"
    if len(in_phase) == len(pairs):
        return "all"
    kinds = {pair: _pair_kind(*pair) for pair in pairs}
    if len(legs) == 4 and None not in kinds.values():
        for kind in PAIR_KINDS:
            if in_phase == {pair for pair, k in kinds.items() if k == kind}:
                return kind
    return "mixed"

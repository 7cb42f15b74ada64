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


def footfall_summary(contacts: np.ndarray, foot_names: Sequence[str], dt: float) -> dict:
    """A rollout's footfalls as the APEX tables print them: pairing, duty factors, the pairs in
    phase and the cadence. ``touchdowns_per_s`` (mean over feet) counts a contact only after
    ``walking.MIN_AIR_TIME`` in the air, as the A1 and terrain evaluators do: a foot that chatters
    off the ground for one control step takes no step. ``chatter_per_s`` is the rest of the air →
    contact transitions, so that a raw transition count (what the APEX report printed before) is
    their sum."""
    from mushroom_loco.evaluation.walking import touchdowns_per_second

    contacts = np.asarray(contacts, dtype=bool)
    stats = contact_statistics(contacts, foot_names)
    if len(contacts) < 2:
        steps = transitions = float("nan")
    else:
        steps = float(np.mean(touchdowns_per_second(contacts, dt)))
        transitions = float(np.sum(contacts[1:] & ~contacts[:-1]) / contacts.shape[1] / (len(contacts) * dt))
    return {
        "steps": int(len(contacts)),
        "pairing": stats.pairing,
        "duty": {leg: round(d, 2) for leg, d in stats.duty.items()},
        "in_phase": ["-".join(pair) for pair in stats.in_phase],
        "touchdowns_per_s": round(steps, 2),
        "chatter_per_s": round(transitions - steps, 2),
    }

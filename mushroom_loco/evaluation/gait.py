"""The gait judged by numbers, as the thesis judged it by eye from foot-height plots.

From foot contacts and foot heights over time (a rollout's or a dataset's):

- touchdowns per second per foot (``walking.touchdowns_per_second``: chatter shorter than
  ``MIN_AIR_TIME`` in the air is no step);
- duty factor: the fraction of the time each foot is on the ground;
- double steps: swings that are no real step but a bounce, a foot lifted off and put down again
  without clearing the ground — a swing whose peak above the foot's stance level is below
  ``MINI_STEP_FRACTION`` of that foot's median swing peak (or below ``MIN_CLEARANCE``). Reported as
  the fraction of a foot's swings that are such mini steps;
- periodicity: the normalized autocorrelation of each foot's height trace at its first peak
  between ``MIN_PERIOD`` and ``MAX_PERIOD`` s — 1 for a gait that repeats exactly, near 0 for none —
  and that lag, the gait period;
- steps per stride: touchdowns per second × the gait period — 1 for a foot that steps once per
  stride; a foot that puts down twice in a stride (a double step with clearance) raises it.

``gait_score(R, metrics) = R · periodicity · (1 − double-step fraction) / max(1, steps per stride)``:
the thesis's return, discounted for a gait that is not periodic, bounces or steps twice per stride
(a best-agent choice can use it). ``cadence_score(R_gait, touchdowns, expert's touchdowns)`` further
divides by max(ρ, 1/ρ), ρ the policy's touchdowns per second over the expert's: a gait that steps
twice as fast (or half as fast) as the demonstrations scores half (``R_cadence``).
"""

from __future__ import annotations

import numpy as np

from mushroom_loco.evaluation.walking import MIN_AIR_TIME, touchdowns_per_second

MINI_STEP_FRACTION = 0.35  # of the foot's median swing peak: below it a swing is a bounce
MIN_CLEARANCE = 0.01  # m: a swing that lifts the foot less than this is a bounce whatever the median
MIN_PERIOD, MAX_PERIOD = 0.2, 2.0  # s: the gait periods looked for (cadences of 0.5-5 strides/s)
HARMONIC_SLACK = 0.1  # a peak this close to the highest counts as the period's (see ``periodicity``)


def swings(contacts: np.ndarray, dt: float, min_air_time: float = MIN_AIR_TIME) -> list[tuple[int, int]]:
    """(start, stop) row ranges of one foot's complete swings: air phases that follow a contact, end
    in one and last at least ``min_air_time`` (shorter ones are contact chatter, not steps)."""
    contacts = np.asarray(contacts, dtype=bool)
    min_steps = max(1, int(np.ceil(min_air_time / dt - 1e-9)))
    edges = np.diff(contacts.astype(np.int8))
    lift_offs = np.flatnonzero(edges == -1) + 1  # first row in the air
    touchdowns = np.flatnonzero(edges == 1) + 1  # first row back on the ground
    out = []
    for start in lift_offs:
        later = touchdowns[touchdowns > start]
        if len(later) and later[0] - start >= min_steps:
            out.append((int(start), int(later[0])))
    return out


def double_step_fraction(
    contacts: np.ndarray, heights: np.ndarray, dt: float, min_air_time: float = MIN_AIR_TIME
) -> np.ndarray:
    """(n_feet,) fraction of each foot's swings that are mini steps (NaN for a foot without swings).

    ``contacts`` (T, n_feet) flags and ``heights`` (T, n_feet) foot heights (m); a swing's peak is
    measured from the foot's median height while in contact."""
    contacts, heights = np.asarray(contacts, dtype=bool), np.asarray(heights, dtype=float)
    if contacts.shape != heights.shape or contacts.ndim != 2:
        raise ValueError(
            f"expected contacts and heights of one (T, n_feet) shape, got {contacts.shape}, {heights.shape}"
        )
    out = np.full(contacts.shape[1], np.nan)
    for foot in range(contacts.shape[1]):
        phases = swings(contacts[:, foot], dt, min_air_time)
        if not phases:
            continue
        stance = np.median(heights[contacts[:, foot], foot]) if contacts[:, foot].any() else 0.0
        peaks = np.array([heights[a:b, foot].max() - stance for a, b in phases])
        threshold = max(MIN_CLEARANCE, MINI_STEP_FRACTION * float(np.median(peaks)))
        out[foot] = float(np.mean(peaks < threshold))
    return out


def periodicity(heights: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """((n_feet,) strength, (n_feet,) period in s) of each foot's height trace: the normalized
    autocorrelation's highest peak with a lag in [MIN_PERIOD, MAX_PERIOD] (NaN when the trace is
    shorter than two such periods or does not move)."""
    heights = np.asarray(heights, dtype=float)
    if heights.ndim != 2:
        raise ValueError(f"expected (T, n_feet) foot heights, got shape {heights.shape}")
    lo, hi = max(1, int(round(MIN_PERIOD / dt))), int(round(MAX_PERIOD / dt))
    n = len(heights)
    strength, period = np.full(heights.shape[1], np.nan), np.full(heights.shape[1], np.nan)
    if n < 2 * lo + 2:
        return strength, period
    for foot in range(heights.shape[1]):
        x = heights[:, foot] - heights[:, foot].mean()
        energy = float(x @ x)
        if energy <= 1e-12:
            continue
        top = min(hi, n // 2)
        lags = np.arange(lo, top + 1)
        # unbiased: each lag's products over its overlap, scaled back to the full length
        r = np.array([float(x[:-k] @ x[k:]) * n / (n - k) for k in lags]) / energy
        peaks = [
            i for i in range(len(r)) if (i == 0 or r[i] >= r[i - 1]) and (i == len(r) - 1 or r[i] >= r[i + 1])
        ]
        if not peaks:
            continue
        # the period, not a multiple of it: the first peak nearly as high as the highest (a periodic
        # trace has peaks of about equal height at T, 2T, ...; noise may make a later one higher)
        top_value = max(r[i] for i in peaks)
        first = next(i for i in peaks if r[i] >= top_value - HARMONIC_SLACK)
        strength[foot], period[foot] = float(np.clip(r[first], -1.0, 1.0)), float(lags[first] * dt)
    return strength, period


def gait_metrics(contacts: np.ndarray, heights: np.ndarray, dt: float) -> dict[str, float]:
    """The numbers of one rollout or trajectory, averaged over the feet (NaN-free where defined)."""
    contacts = np.asarray(contacts, dtype=bool)
    doubles = double_step_fraction(contacts, heights, dt)
    strength, period = periodicity(heights, dt)
    rates = touchdowns_per_second(contacts, dt) if len(contacts) >= 2 else np.full(contacts.shape[1], np.nan)
    return {
        "touchdowns_per_s": _mean(rates),
        "duty_factor": float(np.mean(contacts)),
        "double_step_fraction": _mean(doubles, empty=0.0),
        "periodicity": _mean(strength, empty=0.0),
        "gait_period_s": _mean(period),
        "steps_per_stride": _mean(rates * period),
    }


def gait_score(r_value: float, metrics: dict[str, float]) -> float:
    """R discounted for a gait that does not repeat, bounces or steps twice a stride (module docstring)."""
    steps = metrics.get("steps_per_stride", 1.0)
    extra = max(1.0, steps) if np.isfinite(steps) else 1.0
    return float(r_value * max(metrics["periodicity"], 0.0) * (1.0 - metrics["double_step_fraction"]) / extra)


def cadence_score(
    r_gait: float, touchdowns_per_s: float, expert_touchdowns_per_s: float
) -> tuple[float, float]:
    """(ρ, R_gait / max(ρ, 1/ρ)): ρ the cadence over the expert's; a policy that never steps
    (ρ = 0 or NaN) scores 0."""
    if not expert_touchdowns_per_s > 0:
        raise ValueError(f"expected the expert's touchdowns per second > 0, got {expert_touchdowns_per_s}")
    ratio = touchdowns_per_s / expert_touchdowns_per_s
    if not ratio > 0:
        return float(ratio) if np.isfinite(ratio) else float("nan"), 0.0
    return float(ratio), float(r_gait / max(ratio, 1.0 / ratio))


def mean_gait_metrics(parts: list[dict[str, float]]) -> dict[str, float]:
    """The mean of several rollouts' ``gait_metrics`` (NaNs skipped key by key)."""
    keys = parts[0].keys() if parts else ()
    return {key: _mean(np.array([p[key] for p in parts])) for key in keys}


def _mean(values: np.ndarray, empty: float = float("nan")) -> float:
    values = np.asarray(values, dtype=float)
    finite = values[np.isfinite(values)]
    return float(finite.mean()) if finite.size else empty

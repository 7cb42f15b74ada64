"""Episode metrics from a mushroom-rl dataset and the env's ``info`` lists.

R (thesis, eq. 5.1): Σ_t exp(−‖v* − v_t‖²) over an episode of at most 1000 steps
(1000 = perfect tracking for the whole horizon); also the mean episode length and J, the mean
discounted return of the dataset's rewards.
"""

from __future__ import annotations

import numpy as np


def episode_bounds(dataset: list) -> list[tuple[int, int]]:
    """(start, stop) row ranges of the episodes in a dataset (``last`` closes each)."""
    lasts = np.flatnonzero([sample[5] for sample in dataset])
    starts = np.r_[0, lasts[:-1] + 1]
    return list(zip(starts.tolist(), (lasts + 1).tolist()))


def episode_metrics(
    dataset: list, info: dict, gamma: float, dt: float | None = None, expert_touchdowns: float | None = None
) -> dict[str, float]:
    """Mean R, episode length and discounted return J over the dataset's complete episodes; with the
    feet recorded in ``info`` (``foot_contacts``, ``foot_heights``: ``LocoWorlds.record_feet``) and
    the control step ``dt``, also the gait's numbers (``gait.gait_metrics``) and ``R_gait``; with the
    expert's touchdowns per second, ``cadence_ratio`` and ``R_cadence`` (``gait.cadence_score``)."""
    bounds = episode_bounds(dataset)
    if not bounds:
        raise ValueError("the dataset holds no complete episode")
    tracking = np.asarray(info["tracking_reward"], dtype=float)
    rewards = np.array([sample[2] for sample in dataset], dtype=float)
    r_values, lengths, returns = [], [], []
    for start, stop in bounds:
        r_values.append(tracking[start:stop].sum())
        lengths.append(stop - start)
        returns.append(float(np.sum(rewards[start:stop] * gamma ** np.arange(stop - start))))
    metrics = {"R": float(np.mean(r_values)), "length": float(np.mean(lengths)), "J": float(np.mean(returns))}
    if dt is not None and "foot_contacts" in info:
        from mushroom_loco.evaluation.gait import cadence_score, gait_metrics, gait_score, mean_gait_metrics

        contacts, heights = np.asarray(info["foot_contacts"], bool), np.asarray(info["foot_heights"], float)
        gait = mean_gait_metrics(
            [gait_metrics(contacts[a:b], heights[a:b], dt) for a, b in bounds if b - a >= 2]
        )
        metrics.update(gait)
        metrics["R_gait"] = gait_score(metrics["R"], gait) if gait else 0.0
        if expert_touchdowns is not None:
            touchdowns = gait.get("touchdowns_per_s", float("nan")) if gait else float("nan")
            metrics["cadence_ratio"], metrics["R_cadence"] = cadence_score(
                metrics["R_gait"], touchdowns, expert_touchdowns
            )
    return metrics


def wilson_interval(successes: int, trials: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval of a success rate (95 % at z = 1.96): a rate of a few worlds per tile
    is a coarse estimate (5/8 spans 0.31-0.86), and unlike the normal approximation the interval stays
    inside [0, 1] at 0/n and n/n."""
    if trials < 1 or not 0 <= successes <= trials:
        raise ValueError(f"need 0 <= successes <= trials and trials >= 1, got {successes} of {trials}")
    p, z2 = successes / trials, z * z
    centre = (p + z2 / (2 * trials)) / (1 + z2 / trials)
    half = z / (1 + z2 / trials) * np.sqrt(p * (1 - p) / trials + z2 / (4 * trials * trials))
    return float(max(0.0, centre - half)), float(min(1.0, centre + half))

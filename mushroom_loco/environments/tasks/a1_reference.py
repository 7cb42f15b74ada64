"""The MPC expert's trajectories as reference clips of the A1 (APEX-style motion imitation on the
thesis's robot): loopable excerpts of whole gait cycles, one per trajectory, and the reward groups
that track them.

The expert starts from standing and needs a few seconds to settle into its trot, and a trajectory
does not end where it began, so a clip is ``n_cycles`` whole gait periods (period = stance
duration / duty factor, from the dataset's generator metadata) cut from ``start`` seconds on: its
last frame flows into its first as one gait cycle flows into the next (the base's xy does not
matter — reference state initialization puts each world at the origin — and the tracked
quantities are joint angles, feet relative to the base in the heading frame, and orientation).
"""

from __future__ import annotations

import numpy as np

from mushroom_loco.datasets import TrajectoryDataset
from mushroom_loco.environments.motion.multi_gait import MultiGaitReference
from mushroom_loco.environments.motion.reference import ReferenceMotion

IMITATION_WEIGHTS = {
    "imitation_joint_angles": 1.0,
    "imitation_foot_positions": 1.0,
    "imitation_orientation": 0.5,
}
TASK_WEIGHTS = {"lin_vel_tracking": 1.0}


def gait_period(dataset: TrajectoryDataset) -> float:
    """Seconds of one gait cycle of an MPC dataset (its generator's stance duration / duty factor)."""
    timing = dataset.metadata.get("generator", {}).get("gait_timing")
    if not timing:
        raise ValueError("the dataset's metadata has no generator gait_timing; pass period= explicitly")
    return float(timing["stance_duration"]) / float(timing["duty_factor"])


def walking_cycles(
    dataset: TrajectoryDataset, start: float = 4.0, n_cycles: int = 8, period: float | None = None
) -> list[TrajectoryDataset]:
    """One loopable clip per trajectory: ``n_cycles`` gait periods from ``start`` s on."""
    period = gait_period(dataset) if period is None else float(period)
    frames = int(round(n_cycles * period * dataset.frequency))
    first = int(round(start * dataset.frequency))
    clips = []
    for part in dataset.trajectory_slices():
        if part.stop - part.start < first + frames:
            raise ValueError(
                f"a trajectory of {(part.stop - part.start) / dataset.frequency:.1f} s is too short for "
                f"{n_cycles} cycles of {period} s from {start} s"
            )
        rows = np.arange(part.start + first, part.start + first + frames)
        arrays = {
            name: getattr(dataset, name)[rows]
            for name in ("qpos", "qvel", "actions", "goals", "feet_pos", "contacts")
            if getattr(dataset, name) is not None
        }
        clips.append(
            TrajectoryDataset(
                split_points=np.array([0, frames]),
                action_mode=dataset.action_mode,
                metadata={
                    **dataset.metadata,
                    "reference_cycles": {"start": start, "n": n_cycles, "period": period},
                },
                **arrays,
            )
        )
    return clips


def reference_hook(dataset: TrajectoryDataset, rsi: bool = True) -> ReferenceMotion:
    """The clips of ``walking_cycles`` as one hook: a ``ReferenceMotion`` for one trajectory, else a
    ``MultiGaitReference`` drawing a clip per episode (the 8-direction task: a direction each)."""
    clips = walking_cycles(dataset)
    if len(clips) == 1:
        return ReferenceMotion(clips[0], rsi=rsi)
    return MultiGaitReference([(f"trajectory_{k}", clip) for k, clip in enumerate(clips)], rsi=rsi)


def imitation_reward_groups(reference: ReferenceMotion) -> dict[str, dict]:
    """Per-step weights: "imitation" tracks the clip (APEX's terms with the authors' orientation
    term), "task" the goal velocity (legged_gym's kernel); each group gets its own critic."""
    return {
        "imitation": {name: (w, {"reference": reference}) for name, w in IMITATION_WEIGHTS.items()},
        "task": dict(TASK_WEIGHTS),
    }

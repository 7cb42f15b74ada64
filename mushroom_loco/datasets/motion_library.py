"""Clips of reference motion, queried at continuous times: the demonstrations of AMP/ADD
discriminators and the targets of reference tracking.

Every trajectory of every dataset given is one clip. A clip is sampled at the datasets' common
rate; between two frames the state is interpolated (positions, joints and velocities linearly,
the base orientation by slerp), so states can be drawn at any time, and windows of K states
``t, t + Δ, ..., t + (K - 1)Δ`` at any spacing Δ. Features are computed by a function the caller
passes, e.g. ``lambda q, v: env.obs_from_state(q, v, group="disc")``, so demonstration features
come from the very observation terms the agent's do (this module never imports the environments).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from mushroom_loco.kinematics.layout import StateLayout, as_index

from .format import DatasetError, TrajectoryDataset
from .validation import validate

FeatureFn = Callable[[np.ndarray, np.ndarray], np.ndarray]

# A time whose frame index t·f is within this many frames of an integer k is read as frame k, so
# t = k·dt returns frame k bit for bit although k·dt·f is not always exactly k in floating point.
FRAME_SNAP = 1e-9
# Base quaternions whose norm is further than this from 1 are normalized on construction (the rest are
# kept as they are, so that frames come back bit for bit).
QUATERNION_RENORMALIZE = 1e-12
# Below this angle (rad) between two quaternions slerp's sin(θ) ratios lose precision: nlerp is exact there.
SLERP_SMALL_ANGLE = 1e-8


class MotionLibrary:
    """Reference clips of one robot, sampled by weight and read at continuous times.

    Args:
        clips (TrajectoryDataset or Sequence[TrajectoryDataset]): every trajectory of every dataset is
            one clip, in order (dataset 0's trajectories first). All must share robot, joints (hence
            the state layout) and frequency; each is checked with ``validate(velocity_tolerance=None)``
            (velocity consistency is :func:`~mushroom_loco.datasets.load_dataset`'s check);
        weights (Sequence[float], None): one per clip, finite, >= 0, not all 0; sampling probabilities
            are the weights over their sum. None: all clips equally likely;
        loop (bool or Sequence[bool], True): per clip (or one for all), whether time wraps around it.

    Interpolation. For t between frames i and i + 1 (a = t·f − i): position, hinges and all of qvel
    are ``(1 − a)·x_i + a·x_i+1``; the base quaternion is the shortest-arc slerp of q_i and q_i+1
    (unit norm; its sign is that of the nearer frame). qvel is the clip's own, interpolated: it is
    not re-derived from positions, so it is consistent with them as far as the dataset is (the
    world-frame linear / body-frame angular convention of MuJoCo's free joint is kept). Quaternions
    off unit norm by more than 1e-12 are normalized on construction (datasets are unit to 1e-5).

    Looping clips (period = duration = (L − 1)·dt: the last frame is identified with frame 0 of the
    next cycle, so the clip should end where it starts, up to a planar displacement). In cycle k
    (t in [k·T, (k + 1)·T), any integer k, negative included) the state is that of t − k·T with the
    root x, y shifted by k·(p_xy[L − 1] − p_xy[0]), so the root travels on without jumping. The yaw
    is NOT re-aligned per cycle: a clip that ends turned from its start jumps in heading at the wrap
    (and its displacement is not rotated either); z, hinges and velocities are taken as they are.

    Clamped clips: times are clipped to [0, duration].
    """

    def __init__(
        self,
        clips: Sequence[TrajectoryDataset] | TrajectoryDataset,
        weights: Sequence[float] | None = None,
        loop: bool | Sequence[bool] = True,
    ) -> None:
        datasets = [clips] if isinstance(clips, TrajectoryDataset) else list(clips)
        if not datasets:
            raise ValueError("MotionLibrary needs at least one dataset")
        for dataset in datasets:
            validate(dataset, velocity_tolerance=None)
        _check_compatible(datasets)
        first = datasets[0]
        self._robot = first.robot
        self._joint_names = first.joint_names
        self._frequency = first.frequency
        self._layout = first.layout

        qpos, qvel, lengths = [], [], []
        for d, dataset in enumerate(datasets):
            for i, sl in enumerate(dataset.trajectory_slices()):
                if sl.stop - sl.start < 2:
                    raise DatasetError(
                        "split_points",
                        f"trajectory {i} of dataset {d} (clip {len(lengths)}) has {sl.stop - sl.start} "
                        "frame; a clip needs at least 2 frames to have a duration",
                    )
                qpos.append(dataset.qpos[sl])
                qvel.append(dataset.qvel[sl])
                lengths.append(sl.stop - sl.start)
        self._qpos = np.concatenate(qpos, axis=0)
        self._qvel = np.concatenate(qvel, axis=0)
        quat = as_index(self._layout.base_quat)
        norms = np.linalg.norm(self._qpos[:, quat], axis=1)
        off = np.abs(norms - 1.0) > QUATERNION_RENORMALIZE
        self._qpos[off, quat] /= norms[off, None]
        self._lengths = np.asarray(lengths, dtype=np.int64)
        self._starts = np.concatenate([[0], np.cumsum(self._lengths)[:-1]]).astype(np.int64)
        self._probabilities = _probabilities(weights, self.n_clips)
        self._loop = _loop_flags(loop, self.n_clips)
        # Root x, y travelled over one cycle (0 for clamped clips): the shift added per cycle.
        xy = as_index(self._layout.base_pos[:2])
        ends = self._starts + self._lengths - 1
        self._cycle_shift = (self._qpos[ends, xy] - self._qpos[self._starts, xy]) * self._loop[:, None]

    # --- description -------------------------------------------------------------------------

    @property
    def n_clips(self) -> int:
        return int(len(self._lengths))

    @property
    def dt(self) -> float:
        """Time between two frames of every clip (s)."""
        return 1.0 / self._frequency

    @property
    def frequency(self) -> float:
        """Frames per second of every clip (Hz)."""
        return self._frequency

    @property
    def durations(self) -> np.ndarray:
        """(n_clips,) duration (L − 1)·dt of each clip (s): the loop period of looping clips."""
        return (self._lengths - 1) / self._frequency

    @property
    def lengths(self) -> np.ndarray:
        """(n_clips,) number of frames L of each clip."""
        return self._lengths.copy()

    @property
    def loops(self) -> np.ndarray:
        """(n_clips,) bool, whether each clip loops (else its times are clamped)."""
        return self._loop.copy()

    @property
    def probabilities(self) -> np.ndarray:
        """(n_clips,) probability of each clip in :meth:`sample_clips` (the normalized weights)."""
        return self._probabilities.copy()

    @property
    def robot(self) -> str:
        return self._robot

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self._joint_names

    @property
    def layout(self) -> StateLayout:
        """Where base and hinges live in the qpos/qvel this library returns."""
        return self._layout

    def __repr__(self) -> str:
        return (
            f"MotionLibrary(robot={self._robot!r}, clips={self.n_clips}, frequency={self._frequency}, "
            f"duration={float(self.durations.sum()):.3g} s, looping={int(self._loop.sum())})"
        )

    # --- sampling ----------------------------------------------------------------------------

    def sample_clips(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """(n,) int64 clip ids drawn independently with :attr:`probabilities`."""
        return rng.choice(self.n_clips, size=int(n), p=self._probabilities).astype(np.int64)

    def sample_times(self, clip_ids: np.ndarray, rng: np.random.Generator, margin: float = 0.0) -> np.ndarray:
        """Times uniform in [0, duration − margin] of each clip in ``clip_ids`` (same shape).

        margin (float, 0.0): time kept free at the end, e.g. (K − 1)·Δ so that a K-frame window
        starting at the time stays inside a clamped clip; must be below every requested duration.
        """
        clip_ids = self._clip_ids(clip_ids)
        margin = float(margin)
        if not (math.isfinite(margin) and margin >= 0.0):
            raise ValueError(f"margin must be a finite number of seconds >= 0, got {margin}")
        return self._uniform_times(clip_ids, np.full(clip_ids.shape, margin), rng)

    def _uniform_times(
        self, clip_ids: np.ndarray, margins: np.ndarray, rng: np.random.Generator
    ) -> np.ndarray:
        return rng.uniform(size=clip_ids.shape) * self._spans(clip_ids, margins)

    def _spans(self, clip_ids: np.ndarray, margins: np.ndarray) -> np.ndarray:
        """duration − margin of each clip id, checked to be > 0."""
        span = self.durations[clip_ids] - margins
        bad = span <= 0.0
        if np.any(bad):
            first = np.flatnonzero(bad.reshape(-1))[0]
            c = int(clip_ids.reshape(-1)[first])
            raise ValueError(
                f"margin {float(margins.reshape(-1)[first]):g} s does not fit in clip {c} of "
                f"{self.durations[c]:g} s: it must be shorter than the clip's duration"
            )
        return span

    # --- states ------------------------------------------------------------------------------

    def state(self, clip_ids: np.ndarray, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(qpos, qvel) of clips ``clip_ids`` at ``times`` (s), broadcast together: (..., nq), (..., nv).

        Times may be any finite number: looping clips wrap (see the class docstring), clamped
        clips clip them to [0, duration].
        """
        clip_ids, times = np.broadcast_arrays(self._clip_ids(clip_ids), np.asarray(times, dtype=np.float64))
        if not np.all(np.isfinite(times)):
            raise ValueError("times must be finite")
        lead = times.shape
        clip_ids, times = clip_ids.reshape(-1), times.reshape(-1)

        segments = (self._lengths[clip_ids] - 1).astype(np.float64)
        frame = times * self._frequency
        nearest = np.rint(frame)
        frame = np.where(np.abs(frame - nearest) <= FRAME_SNAP, nearest, frame)
        loop = self._loop[clip_ids]
        cycle = np.where(loop, np.floor(frame / segments), 0.0)
        local = np.clip(frame - cycle * segments, 0.0, segments)
        i0 = np.minimum(np.floor(local), segments - 1.0)
        a = local - i0
        row = self._starts[clip_ids] + i0.astype(np.int64)

        layout = self._layout
        quat = as_index(layout.base_quat)
        w1 = a[:, None]
        w0 = 1.0 - w1
        q0, q1 = self._qpos[row], self._qpos[row + 1]
        qpos = w0 * q0 + w1 * q1
        qpos[:, quat] = _slerp(q0[:, quat], q1[:, quat], a)
        qpos[:, as_index(layout.base_pos[:2])] += cycle[:, None] * self._cycle_shift[clip_ids]
        qvel = w0 * self._qvel[row] + w1 * self._qvel[row + 1]
        return qpos.reshape(lead + (layout.nq,)), qvel.reshape(lead + (layout.nv,))

    def window(
        self, clip_ids: np.ndarray, times: np.ndarray, n_frames: int, frame_dt: float | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """States at t, t + Δ, ..., t + (K − 1)·Δ: qpos (n, K, nq), qvel (n, K, nv), oldest first.

        clip_ids, times (np.ndarray): (n,) each (broadcast together);
        n_frames (int): K >= 1 (K = 2 gives the (s, s') pairs of a transition discriminator);
        frame_dt (float, None): Δ in s, the library's dt when None (e.g. the env's control period).
        """
        clip_ids, times = np.broadcast_arrays(self._clip_ids(clip_ids), np.asarray(times, dtype=np.float64))
        if times.ndim != 1:
            raise ValueError(f"window takes 1-d clip_ids and times, got shape {times.shape}")
        offsets = np.arange(_n_frames(n_frames)) * self._frame_dt(frame_dt)
        return self.state(clip_ids[:, None], times[:, None] + offsets)

    # --- features ----------------------------------------------------------------------------

    def features(
        self,
        feature_fn: FeatureFn,
        clip_ids: np.ndarray,
        times: np.ndarray,
        n_frames: int = 1,
        frame_dt: float | None = None,
    ) -> np.ndarray:
        """(n, K·feature_dim) features of the K-frame windows at ``times``, frames concatenated oldest first.

        feature_fn (Callable): ``feature_fn(qpos (m, nq), qvel (m, nv)) -> (m, feature_dim)``, called
            once on all n·K states; e.g. ``lambda q, v: env.obs_from_state(q, v, group="disc")``;
        n_frames, frame_dt: as in :meth:`window`.
        """
        qpos, qvel = self.window(clip_ids, times, n_frames, frame_dt)
        n, k = qpos.shape[:2]
        flat = np.asarray(feature_fn(qpos.reshape(n * k, -1), qvel.reshape(n * k, -1)))
        if flat.ndim != 2 or flat.shape[0] != n * k:
            raise ValueError(
                f"feature_fn must return an array of shape ({n * k}, feature_dim) for {n * k} states, "
                f"got {flat.shape}"
            )
        return flat.reshape(n, k * flat.shape[1])

    def sample_features(
        self,
        feature_fn: FeatureFn,
        n: int,
        rng: np.random.Generator,
        n_frames: int = 1,
        frame_dt: float | None = None,
    ) -> np.ndarray:
        """(n, K·feature_dim) features of n windows: clips by weight, start times uniform.

        A clamped clip's start times leave (K − 1)·Δ free at its end, so its windows never stop at
        the last frame; looping clips start anywhere in [0, duration]. Raises ValueError if a clamped
        clip with nonzero probability is too short for the window.
        """
        span = (_n_frames(n_frames) - 1) * self._frame_dt(frame_dt)
        margins = np.where(self._loop, 0.0, span)
        possible = np.flatnonzero(self._probabilities > 0)
        self._spans(possible, margins[possible])  # every clip that can be drawn, not only those drawn
        clip_ids = self.sample_clips(n, rng)
        times = self._uniform_times(clip_ids, margins[clip_ids], rng)
        return self.features(feature_fn, clip_ids, times, n_frames, frame_dt)

    # --- argument checks ---------------------------------------------------------------------

    def _clip_ids(self, clip_ids: np.ndarray) -> np.ndarray:
        ids = np.asarray(clip_ids)
        if not np.issubdtype(ids.dtype, np.integer):
            raise ValueError(f"clip ids must be integers, got dtype {ids.dtype}")
        if ids.size and (ids.min() < 0 or ids.max() >= self.n_clips):
            raise ValueError(
                f"clip ids must be in [0, {self.n_clips}), got values in [{ids.min()}, {ids.max()}]"
            )
        return ids.astype(np.int64, copy=False)

    def _frame_dt(self, frame_dt: float | None) -> float:
        if frame_dt is None:
            return self.dt
        frame_dt = float(frame_dt)
        if not (math.isfinite(frame_dt) and frame_dt > 0.0):
            raise ValueError(f"frame_dt must be a positive number of seconds, got {frame_dt}")
        return frame_dt


def _slerp(q0: np.ndarray, q1: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Shortest-arc spherical interpolation of unit quaternions (m, 4) at fractions a (m,).

    q(a) = sin((1 − a)θ)/sin θ · q0 + sin(aθ)/sin θ · q1', with q1' = ±q1 on q0's side and θ the angle
    between q0 and q1' (θ = 2·atan2(|q1' − q0|, |q1' + q0|), accurate at any angle). The result is
    renormalized and takes the sign of the nearer input, so a = 0 gives q0 and a = 1 gives q1.
    """
    flip = np.sum(q0 * q1, axis=1) < 0.0
    q1 = np.where(flip[:, None], -q1, q1)
    theta = 2.0 * np.arctan2(np.linalg.norm(q1 - q0, axis=1), np.linalg.norm(q1 + q0, axis=1))
    small = theta < SLERP_SMALL_ANGLE
    sin_theta = np.where(small, 1.0, np.sin(theta))
    w0 = np.where(small, 1.0 - a, np.sin((1.0 - a) * theta) / sin_theta)
    w1 = np.where(small, a, np.sin(a * theta) / sin_theta)
    out = w0[:, None] * q0 + w1[:, None] * q1
    out /= np.linalg.norm(out, axis=1, keepdims=True)
    out[flip & (a > 0.5)] *= -1.0
    # Frames themselves, untouched by the renormalization's last-bit rounding.
    out = np.where((a == 0.0)[:, None], q0, out)
    return np.where((a == 1.0)[:, None], np.where(flip[:, None], -q1, q1), out)


def _check_compatible(datasets: list[TrajectoryDataset]) -> None:
    """DatasetError naming the first property in which a dataset differs from dataset 0."""
    ref = datasets[0]
    for d, dataset in enumerate(datasets[1:], start=1):
        if dataset.robot != ref.robot:
            raise DatasetError(
                "metadata.robot",
                f"all clips must be of one robot: dataset 0 is {ref.robot!r}, "
                f"dataset {d} is {dataset.robot!r}",
            )
        if dataset.qpos.shape[1] != ref.qpos.shape[1] or dataset.qvel.shape[1] != ref.qvel.shape[1]:
            raise DatasetError(
                "qpos",
                "all clips must share the state layout: dataset 0 has (nq, nv) = "
                f"{(ref.qpos.shape[1], ref.qvel.shape[1])}, dataset {d} has "
                f"{(dataset.qpos.shape[1], dataset.qvel.shape[1])}",
            )
        if dataset.joint_names != ref.joint_names:
            raise DatasetError(
                "joint_names",
                "all clips must list the same joints in the same order: "
                f"dataset 0 has {list(ref.joint_names)}, dataset {d} has {list(dataset.joint_names)}",
            )
        if not math.isclose(dataset.frequency, ref.frequency, rel_tol=1e-9):
            raise DatasetError(
                "metadata.frequency",
                f"all clips must share one frequency: dataset 0 is at {ref.frequency} Hz, dataset {d} "
                f"at {dataset.frequency} Hz; resample with "
                f"mushroom_loco.datasets.resample(dataset, {ref.frequency})",
            )


def _probabilities(weights: Sequence[float] | None, n_clips: int) -> np.ndarray:
    if weights is None:
        return np.full(n_clips, 1.0 / n_clips)
    w = np.asarray(weights, dtype=np.float64)
    if w.shape != (n_clips,):
        raise ValueError(f"expected one weight per clip ({n_clips} clips), got shape {w.shape}")
    if not np.all(np.isfinite(w)) or np.any(w < 0.0):
        raise ValueError(f"weights must be finite and >= 0, got {w.tolist()}")
    total = float(w.sum())
    if total <= 0.0:
        raise ValueError("weights must not all be 0: at least one clip must be possible to sample")
    return w / total


def _loop_flags(loop: bool | Sequence[bool], n_clips: int) -> np.ndarray:
    if isinstance(loop, (bool, np.bool_)):
        return np.full(n_clips, bool(loop))
    flags = np.asarray(loop)
    if flags.shape != (n_clips,) or flags.dtype != np.bool_:
        raise ValueError(f"loop must be a bool or one bool per clip ({n_clips} clips), got {list(loop)!r}")
    return flags.copy()


def _n_frames(n_frames: int) -> int:
    if isinstance(n_frames, bool) or int(n_frames) != n_frames or n_frames < 1:
        raise ValueError(f"n_frames must be an integer >= 1, got {n_frames!r}")
    return int(n_frames)


__all__ = ["FeatureFn", "MotionLibrary"]

"""Demonstration generation: run the MPC expert with the PID overlay in a simulator backend for
each (direction, noise seed), record states at ``record_rate``, resample to the env rate, augment
yaw if asked, and return one validated ``TrajectoryDataset`` whose metadata records every setting.

Noise (thesis: "we add some noise to the actions to make the states more diverse"): zero-mean
Gaussian joint-torque noise, N(0, (noise_std · torque_limit)²) per joint and physics step, drawn
from ``default_rng([seed, noise_seed])``; noise seed 0 is noise-free.

Trajectories are independent: their randomness derives from ``seed`` and the trajectory's
(direction, noise seed) only and the start yaws are drawn up front, so ``n_workers`` processes
give the same bytes as one.
"""

from __future__ import annotations

import multiprocessing
import os
import time
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from dataclasses import asdict, dataclass

import numpy as np
from tqdm import tqdm

from mushroom_loco.datasets import TrajectoryDataset, augment_yaw, concatenate, resample, validate
from mushroom_loco.environments.mdp.goals import EIGHT_DIRECTIONS, DirectionSpeedGoal
from mushroom_loco.environments.mdp.speed_ellipse import THESIS_SPEED_FRACTION
from mushroom_loco.expert_generation.backends.registry import make_backend
from mushroom_loco.expert_generation.controller import ControllerConfig, LocomotionController
from mushroom_loco.expert_generation.gaits import get_gait
from mushroom_loco.expert_generation.pid_overlay import PIDGains, PIDVelocityOverlay, ellipse_limit
from mushroom_loco.expert_generation.robot_settings import get_expert_settings
from mushroom_loco.robots import get_robot
from mushroom_loco.rotations import quat_to_rpy


class ExpertFellError(RuntimeError):
    """The expert fell while generating; nothing is written."""


@dataclass(frozen=True)
class GenerationConfig:
    """Every setting of a generation run (all of it lands in the dataset's metadata).

    robot, backend ("mujoco" | "pybullet"), gait (``GAITS``), stance_solver ("mpc" | "qp");
    directions: world-frame walking directions in rad (default the thesis's 8); speed_fraction of
    the speed ellipse along each direction relative to the start heading (0.85: 0.51 m/s forward,
    0.34 m/s sideways) or an absolute ``speed`` (m/s) checked against the ellipse; n_noise_seeds
    (seed 0 noise-free) and noise_std (fraction of the torque limit); samples_per_trajectory at
    record_rate (Hz); env_rate: resample to this rate (None keeps the record rate);
    yaw_augmentation: extra copies rotated by these angles (rad); random_start_yaw: each
    trajectory starts at a yaw drawn uniformly in (−π, π]; physics_dt (s, None: the robot's
    ``EXPERT_SETTINGS`` entry; the chosen value is stored); seed; n_workers: processes the
    trajectories run in (1: in this process; any number gives the same dataset).
    """

    robot: str = "a1"
    backend: str = "mujoco"
    gait: str = "trot"
    stance_solver: str = "mpc"
    directions: tuple[float, ...] = EIGHT_DIRECTIONS
    speed_fraction: float = THESIS_SPEED_FRACTION
    speed: float | None = None
    n_noise_seeds: int = 3
    noise_std: float = 0.02
    samples_per_trajectory: int = 50_000
    record_rate: float = 500.0
    env_rate: float | None = 100.0
    yaw_augmentation: tuple[float, ...] = ()
    random_start_yaw: bool = False
    physics_dt: float | None = None
    seed: int = 0
    n_workers: int = 1

    def __post_init__(self) -> None:
        get_robot(self.robot)
        get_gait(self.gait)
        if self.physics_dt is None:
            object.__setattr__(self, "physics_dt", get_expert_settings(self.robot).physics_dt)
        if self.n_workers < 1:
            raise ValueError(f"n_workers must be >= 1, got {self.n_workers}")
        if self.samples_per_trajectory < 4 or self.n_noise_seeds < 1 or not self.directions:
            raise ValueError(
                "need samples_per_trajectory >= 4, n_noise_seeds >= 1 and at least one direction"
            )
        ratio = 1.0 / (self.record_rate * self.physics_dt)
        if self.record_rate <= 0 or abs(ratio - round(ratio)) > 1e-9:
            raise ValueError(
                f"record_rate {self.record_rate} Hz must divide the physics rate {1 / self.physics_dt} Hz"
            )
        if self.speed is None and not 0.0 < self.speed_fraction <= 1.0:
            raise ValueError(f"speed_fraction must be in (0, 1], got {self.speed_fraction}")


def trajectory_speed(config: GenerationConfig, direction: float, start_yaw: float) -> float:
    """Commanded speed along a world direction; refuses speeds outside the body-frame ellipse."""
    limit = ellipse_limit(direction - start_yaw, PIDGains())
    speed = config.speed_fraction * limit if config.speed is None else config.speed
    if speed > limit + 1e-9:
        raise ValueError(
            f"speed {speed:.3f} m/s along direction {direction:.3f} rad (body frame "
            f"{direction - start_yaw:.3f} rad) exceeds the speed ellipse's {limit:.3f} m/s"
        )
    return speed


@dataclass
class TrajectoryRecord:
    qpos: np.ndarray
    qvel: np.ndarray
    actions: np.ndarray
    goals: np.ndarray
    feet_pos: np.ndarray
    contacts: np.ndarray
    solve_times: list[float]
    wall_time: float


def run_trajectory(
    config: GenerationConfig, direction: float, noise_seed: int, start_yaw: float
) -> TrajectoryRecord:
    """One trajectory of the expert walking along ``direction`` (world frame)."""
    robot = get_robot(config.robot)
    speed = trajectory_speed(config, direction, start_yaw)
    backend = make_backend(config.backend, robot, config.physics_dt)
    controller = LocomotionController(
        robot, get_gait(config.gait), ControllerConfig.for_robot(robot, config.stance_solver)
    )
    rng = np.random.default_rng([config.seed, noise_seed])
    limits = np.asarray(robot.torque_limits)
    noise_scale = config.noise_std * limits if noise_seed > 0 else np.zeros_like(limits)
    velocity = speed * np.array([np.cos(direction), np.sin(direction)])
    goal = np.array([np.cos(direction), np.sin(direction), speed])
    every = int(round(1.0 / (config.record_rate * config.physics_dt)))
    n = config.samples_per_trajectory
    rows = {key: [] for key in ("qpos", "qvel", "actions", "feet_pos", "contacts")}
    t0 = time.perf_counter()
    try:
        state = backend.reset(start_yaw)
        controller.reset(state)
        overlay = PIDVelocityOverlay(velocity, state.base_position[:2], start_yaw)
        for step in range(n * every):
            rpy = quat_to_rpy(state.base_quat)
            if state.base_position[2] < 0.5 * robot.default_base_height or np.abs(rpy[:2]).max() > 0.6:
                raise ExpertFellError(
                    f"the expert fell at t = {state.time:.2f} s walking along {direction:.2f} rad "
                    f"({config.backend}, gait {config.gait}, noise seed {noise_seed})"
                )
            command = overlay.command(
                state.base_position[:2],
                rpy[2],
                state.base_lin_vel[:2],
                state.base_ang_vel[2],
                config.physics_dt,
            )
            torques = np.clip(
                controller.torques(state, command, config.physics_dt)
                + noise_scale * rng.standard_normal(len(limits)),
                -limits,
                limits,
            )
            if step % every == 0:
                qpos, qvel = backend.mujoco_state()
                rows["qpos"].append(qpos)
                rows["qvel"].append(qvel)
                rows["actions"].append(torques / limits)
                rows["feet_pos"].append(state.foot_positions.copy())
                rows["contacts"].append(state.contacts.copy())
            backend.apply_torques(torques)
            backend.step()
            state = backend.read()
    finally:
        backend.close()
    return TrajectoryRecord(
        qpos=np.array(rows["qpos"]),
        qvel=np.array(rows["qvel"]),
        actions=np.array(rows["actions"]),
        goals=np.tile(goal, (n, 1)),
        feet_pos=np.array(rows["feet_pos"]),
        contacts=np.array(rows["contacts"]),
        solve_times=controller.solve_times,
        wall_time=time.perf_counter() - t0,
    )


def _run_job(job: tuple[GenerationConfig, float, int, float]) -> TrajectoryRecord:
    return run_trajectory(*job)


# OpenBLAS/OpenMP pools of one thread in the workers: the MPC's ~120 × 120 products gain nothing
# from threads, and K workers × N threads on N cores spin against each other (measured on a busy
# 2-core machine: four 5 s Go2 trajectories in one process took 7.7 s with one thread, 25.8 s with two).
_WORKER_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


@contextmanager
def _worker_environment():
    """``_WORKER_ENV`` (where the caller has not set those variables) while workers are spawned:
    a spawned process reads them before it loads numpy; the caller's environment is restored."""
    added = {key: value for key, value in _WORKER_ENV.items() if key not in os.environ}
    os.environ.update(added)
    try:
        yield
    finally:
        for key in added:
            del os.environ[key]


def _run_all(jobs: list[tuple[GenerationConfig, float, int, float]], n_workers: int, quiet: bool):
    """Records of ``jobs`` in their order, here or in ``n_workers`` spawned processes (spawn, not
    fork: the parent may hold MuJoCo/PyBullet/OpenBLAS state that a fork copies mid-use)."""
    progress = dict(total=len(jobs), disable=quiet, desc="expert trajectories")
    if n_workers == 1 or len(jobs) == 1:
        return [_run_job(job) for job in tqdm(jobs, **progress)]
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(min(n_workers, len(jobs)), mp_context=context) as pool:
        with _worker_environment():  # the pool starts its processes as the jobs are submitted
            results = pool.map(_run_job, jobs)
        return list(tqdm(results, **progress))


def generate(config: GenerationConfig, quiet: bool = False) -> tuple[TrajectoryDataset, dict]:
    """The dataset of every (direction, noise seed) trajectory, and run statistics."""
    robot = get_robot(config.robot)
    yaw_rng = np.random.default_rng([config.seed, 7919])
    pairs = [(d, k) for d in config.directions for k in range(config.n_noise_seeds)]
    # drawn here, in job order, so that the workers' split does not change them
    start_yaws = [float(yaw_rng.uniform(-np.pi, np.pi)) if config.random_start_yaw else 0.0 for _ in pairs]
    jobs = [(config, d, k, yaw) for (d, k), yaw in zip(pairs, start_yaws)]
    records = _run_all(jobs, config.n_workers, quiet)
    stats = {"trajectories": []}
    for (_, direction, noise_seed, start_yaw), record in zip(jobs, records):
        stats["trajectories"].append(
            {
                "direction": direction,
                "noise_seed": noise_seed,
                "start_yaw": start_yaw,
                "wall_time_s": record.wall_time,
                "simulated_s": config.samples_per_trajectory / config.record_rate,
                "solve_time_median_ms": 1e3 * float(np.median(record.solve_times)),
                "solve_time_p95_ms": 1e3 * float(np.percentile(record.solve_times, 95)),
            }
        )
    lengths = [len(r.qpos) for r in records]
    metadata = {
        "format_version": 1,
        "robot": robot.name,
        "joint_names": list(robot.joint_names),
        "frequency": float(config.record_rate),
        "source": f"mushroom_loco MPC expert ({config.backend})",
        "goal_names": list(DirectionSpeedGoal.names),
        "generator": {
            # n_workers is left out: it does not change the data, and the file must not either
            **{key: value for key, value in asdict(config).items() if key != "n_workers"},
            "directions": list(config.directions),
            "yaw_augmentation": list(config.yaw_augmentation),
            "start_yaws": start_yaws,
            "gait_timing": asdict(get_gait(config.gait)),
            "expert_settings": asdict(get_expert_settings(config.robot)),
            "actions": "applied torques / torque limit (env torque-action convention)",
            "noise": "zero-mean Gaussian torque noise, std = noise_std * torque limit; seed 0 none",
        },
    }
    dataset = TrajectoryDataset(
        qpos=np.concatenate([r.qpos for r in records]),
        qvel=np.concatenate([r.qvel for r in records]),
        split_points=np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64),
        metadata=metadata,
        actions=np.concatenate([r.actions for r in records]),
        action_mode="torque",
        goals=np.concatenate([r.goals for r in records]),
        feet_pos=np.concatenate([r.feet_pos for r in records]),
        contacts=np.concatenate([r.contacts for r in records]),
    )
    validate(dataset, robot=robot, frequency=config.record_rate)
    if config.env_rate is not None and config.env_rate != config.record_rate:
        dataset = resample(dataset, config.env_rate)
    if config.yaw_augmentation:
        dataset = concatenate([dataset, augment_yaw(dataset, config.yaw_augmentation)])
    validate(dataset, robot=robot)
    return dataset, stats

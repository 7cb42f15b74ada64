"""Command line: generate expert demonstrations and write one validated dataset.

python -m mushroom_loco.expert_generation --robot a1 --backend pybullet --out data/a1_8dir.npz
python -m mushroom_loco.expert_generation --robot go2 --gait pace --workers 2 --out data/go2_pace.npz
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from mushroom_loco.datasets import load_dataset, save_dataset
from mushroom_loco.environments.mdp.goals import EIGHT_DIRECTIONS
from mushroom_loco.environments.mdp.speed_ellipse import THESIS_SPEED_FRACTION
from mushroom_loco.expert_generation.backends.registry import BACKENDS
from mushroom_loco.expert_generation.gaits import GAITS
from mushroom_loco.expert_generation.pipeline import GenerationConfig, generate
from mushroom_loco.expert_generation.stance_forces import STANCE_SOLVERS
from mushroom_loco.registry import UnknownNameError
from mushroom_loco.robots import ROBOTS

MAX_SAMPLES = 10_000_000  # per trajectory: 5.5 h of walking at 500 Hz, ~1 GB of arrays; more is a typo


def parse_args(
    argv: list[str] | None, prog: str | None = None
) -> tuple[argparse.Namespace, GenerationConfig]:
    from mushroom_loco.utils.command_line import (  # each option's default on its help line
        HelpFormatter,
        bounded,
        nonnegative_float,
        output_file,
        positive_float,
        positive_int,
    )

    parser = argparse.ArgumentParser(prog=prog, description=__doc__, formatter_class=HelpFormatter)
    parser.add_argument("--out", type=output_file, required=True, help="dataset file (.npz) to write")
    parser.add_argument("--robot", default="a1", help=", ".join(ROBOTS.names()))
    parser.add_argument("--backend", default="mujoco", help=", ".join(BACKENDS.names()))
    parser.add_argument("--gait", default="trot", help=", ".join(GAITS.names()))
    parser.add_argument(
        "--stance-solver",
        default="mpc",
        help=f"{', '.join(STANCE_SOLVERS.names())} (mpc: horizon convex MPC, qp: single step)",
    )
    parser.add_argument(
        "--directions",
        type=float,
        nargs="+",
        default=None,
        help="world directions in degrees (default the 8 compass directions)",
    )
    parser.add_argument(
        "--speed", type=nonnegative_float, default=None, help="m/s (default: --speed-fraction of the ellipse)"
    )
    parser.add_argument(
        "--speed-fraction",
        type=bounded(float, 0.0, 1.0, low_open=True),
        default=THESIS_SPEED_FRACTION,
        help="walking speed as a fraction of the robot's speed ellipse in each direction",
    )
    parser.add_argument(
        "--noise-seeds", type=positive_int, default=3, help="trajectories per direction; seed 0 noise-free"
    )
    parser.add_argument(
        "--noise-std", type=nonnegative_float, default=0.02, help="torque noise std / torque limit"
    )
    parser.add_argument(
        "--samples",
        type=bounded(int, 2, MAX_SAMPLES),
        default=50_000,
        help="samples per trajectory at the record rate",
    )
    parser.add_argument(
        "--record-rate", type=positive_float, default=500.0, help="Hz at which samples are recorded"
    )
    parser.add_argument(
        "--env-rate",
        type=nonnegative_float,
        default=100.0,
        help="resample to this rate; 0 keeps the record rate",
    )
    parser.add_argument(
        "--yaw-augmentation", type=float, nargs="*", default=(), help="extra yaw copies (degrees)"
    )
    parser.add_argument(
        "--random-start-yaw", action="store_true", help="start each trajectory at a random heading"
    )
    parser.add_argument(
        "--physics-dt", type=positive_float, default=None, help="s (default: the robot's expert settings)"
    )
    parser.add_argument(
        "--seed", type=bounded(int, 0), default=0, help="seed of the noise (one seed, one dataset)"
    )
    parser.add_argument(
        "--workers",
        type=positive_int,
        default=1,
        help="processes for the trajectories (same dataset for any)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress output")
    args = parser.parse_args(argv)
    config = GenerationConfig(
        robot=args.robot,
        backend=args.backend,
        gait=args.gait,
        stance_solver=args.stance_solver,
        directions=EIGHT_DIRECTIONS if args.directions is None else tuple(np.deg2rad(args.directions)),
        speed=args.speed,
        speed_fraction=args.speed_fraction,
        n_noise_seeds=args.noise_seeds,
        noise_std=args.noise_std,
        samples_per_trajectory=args.samples,
        record_rate=args.record_rate,
        env_rate=args.env_rate or None,
        yaw_augmentation=tuple(np.deg2rad(args.yaw_augmentation)),
        random_start_yaw=args.random_start_yaw,
        physics_dt=args.physics_dt,
        seed=args.seed,
        n_workers=args.workers,
    )
    return args, config


def main(argv: list[str] | None = None, prog: str | None = None) -> int:
    try:
        args, config = parse_args(argv, prog)
        dataset, stats = generate(config, quiet=args.quiet)
    except (ValueError, UnknownNameError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    path = save_dataset(dataset, args.out)
    load_dataset(path)  # read back: what was written validates
    print(
        json.dumps(
            {
                "path": str(path),
                "samples": len(dataset),
                "trajectories": dataset.n_trajectories,
                "frequency": dataset.frequency,
                **stats,
            },
            indent=2,
        )
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())

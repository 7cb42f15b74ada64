"""The thesis's experiment grids (seed 002, chapter 5) over 5 seeds with experiment_launcher.

    python launchers/a1_irl/launcher.py --grid all --local            # joblib on this machine
    python launchers/a1_irl/launcher.py --grid all                    # write + sbatch SLURM scripts
    python launchers/a1_irl/launcher.py --grid all --test             # write scripts, submit nothing
    python launchers/a1_irl/launcher.py --grid control --quick --local

Grids: ``control`` torque vs position (GAILfO, VAILfO; straight), ``state_only`` GAIL/VAIL vs
GAILfO/VAILfO (torque; straight), ``tasks`` straight, 8 directions, 8 directions with random yaw
(GAILfO, VAILfO; torque; I_c 1 for straight, 0.1 otherwise). ``--quick`` shrinks the schedule
(5 epochs × 20 k steps) for a smoke run; the default is the thesis's 300 epochs × 100 k steps.
"""

from __future__ import annotations

import argparse
from itertools import product

from experiment_launcher import Launcher

from mushroom_loco.registry import Registry

EXPERIMENT_MODULE = "mushroom_loco.experiments.imitation"
FULL = dict(
    n_epochs=300, n_steps_per_epoch=100_000, n_steps_per_fit=1000, n_eval_episodes=25, expert_samples=50_000
)
QUICK = dict(
    n_epochs=5, n_steps_per_epoch=20_000, n_steps_per_fit=1000, n_eval_episodes=4, expert_samples=5_000
)


# grid name -> its experiment configurations; keys ending in ``__`` become result sub-folders
GRIDS: Registry[list[dict]] = Registry("grid")
GRIDS.register(
    "control",
    [
        dict(control__=c, algorithm__=a, env_name=f"UnitreeA1.straight.{c}")
        for c, a in product(("torque", "position"), ("GAILfO", "VAILfO"))
    ],
)
GRIDS.register(
    "state_only",
    [dict(algorithm__=a, env_name="UnitreeA1.straight.torque") for a in ("GAIL", "VAIL", "GAILfO", "VAILfO")],
)
GRIDS.register(
    "tasks",
    [
        dict(
            task__=t,
            algorithm__=a,
            env_name=f"UnitreeA1.{t}.torque",
            disc_info_constraint=1.0 if t == "straight" else 0.1,
        )
        for t, a in product(("straight", "8dir", "8dir_any_yaw"), ("GAILfO", "VAILfO"))
    ],
)


def grid(name: str) -> list[dict]:
    """Experiment configurations of one grid (a fresh copy of each, so callers may change them)."""
    return [dict(config) for config in GRIDS.get(name)]


def build_launcher(
    grid_name: str,
    quick: bool,
    base_dir: str = "./logs",
    n_seeds: int = 5,
    n_exps_in_parallel: int = 1,
    use_timestamp: bool = True,
) -> Launcher:
    launcher = Launcher(
        exp_name=f"a1_irl_{grid_name}",
        exp_file=EXPERIMENT_MODULE,
        n_seeds=n_seeds,
        n_cores=2,
        memory_per_core=3000,
        days=3,
        hours=0,
        base_dir=base_dir,
        n_exps_in_parallel=n_exps_in_parallel,
        use_timestamp=use_timestamp,
    )
    schedule = QUICK if quick else FULL
    for name in GRIDS.names() if grid_name == "all" else (grid_name,):
        for config in grid(name):
            launcher.add_experiment(grid__=name, **config, **schedule)
    return launcher


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--grid", default="all", help=f"{', '.join(GRIDS.names())} or all")
    parser.add_argument("--local", action="store_true", help="run with joblib here instead of SLURM")
    parser.add_argument("--test", action="store_true", help="build the grid and scripts, run/submit nothing")
    parser.add_argument("--quick", action="store_true", help="short schedule for a smoke run")
    parser.add_argument("--base-dir", default="./logs")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument(
        "--parallel", type=int, default=1, help="experiments at once (joblib / per SLURM job)"
    )
    args = parser.parse_args()
    launcher = build_launcher(args.grid, args.quick, args.base_dir, args.seeds, args.parallel)
    launcher.run(local=args.local, test=args.test)


if __name__ == "__main__":
    main()

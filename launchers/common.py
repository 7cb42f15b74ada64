"""What the study launchers share: a study is its grids and schedules; building the
experiment_launcher ``Launcher`` from them and the command line are the same for every study.

Every configuration gets ``grid__=<grid>``; experiment_launcher turns each ``key__`` into a result
sub-folder ``key___<value>`` and passes the value on as ``--key`` (an experiment argument, or a
label that is only recorded), so runs land in
``<base_dir>/<study>_<grid>[_<timestamp>]/grid___<grid>/<key>___<value>/.../<seed>/``.
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import shlex
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field

from experiment_launcher import Launcher

from mushroom_loco.registry import Registry


@dataclass(frozen=True)
class Study:
    """One study's grids and schedules, and the SLURM resources of one job.

    n_cores: cores per job, or per experiment when ``cores_per_experiment`` (a job then asks
    for ``n_cores`` × experiments in parallel). ``full_by_grid``: a grid's changes to the full
    schedule (the budget its published numbers were measured at); the quick schedule is the same
    for every grid. ``paper``: the paper's own sizes (thousands of worlds: a GPU's budget, with
    ``--backend warp``), None where the study has none.
    """

    name: str
    module: str
    grids: Registry[list[dict]]
    full: dict
    quick: dict
    n_cores: int = 1
    cores_per_experiment: bool = False
    memory_per_core: int = 3000
    days: int = 0
    hours: int = 24
    full_by_grid: dict = field(default_factory=dict)
    paper: dict | None = None

    def __post_init__(self) -> None:
        unknown = sorted(set(self.full_by_grid) - set(self.grids.names()))
        if unknown:
            raise ValueError(
                f"full_by_grid names grids {unknown} that {self.name} lacks: {self.grids.names()}"
            )

    def grid(self, name: str) -> list[dict]:
        """Configurations of one grid (fresh copies, so callers may change them)."""
        return [dict(config) for config in self.grids.get(name)]

    def grid_names(self, name: str) -> tuple[str, ...]:
        """``all`` or one grid; an unknown name raises, listing the grids."""
        if name == "all":
            return self.grids.names()
        self.grids.get(name)
        return (name,)


class StudyLauncher(Launcher):
    """experiment_launcher's ``Launcher`` whose SLURM scripts call ``python`` — the interpreter that
    built the grid (this venv's, with our packages) — instead of whatever ``python3`` a cluster node
    finds first on its PATH."""

    def __init__(self, *args, python: str = sys.executable, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.python = python

    def generate_slurm(self, command_line_args_list=None) -> str:
        script = super().generate_slurm(command_line_args_list)
        lines = script.splitlines(keepends=True)
        for i, line in enumerate(lines):
            words = line.split()
            if len(words) >= 2 and words[0] in ("python", "python3") and words[1] == self._exp_file_path:
                lines[i] = f"{shlex.quote(self.python)} {' '.join(words[1:])}\n"
        return "".join(lines)


def select(configs: list[dict], only: dict[str, str] | None) -> list[dict]:
    """The configurations whose keys (``method`` matches ``method__`` too) equal every value of
    ``only``; so one machine can run a slice of a grid without a grid of its own."""
    if not only:
        return configs
    names = {key.removesuffix("__") for config in configs for key in config}
    unknown = sorted(set(only) - names)
    if unknown:
        raise ValueError(f"--only {unknown}: no such key; configurations have {sorted(names)}")

    def value(config: dict, key: str) -> str | None:
        found = config.get(f"{key}__", config.get(key))
        return None if found is None else str(found)

    chosen = [c for c in configs if all(value(c, k) == v for k, v in only.items())]
    if not chosen:
        raise ValueError(f"--only {only} matches no configuration")
    return chosen


def physics_of(study: Study, backend: str, device: str) -> dict:
    """The experiment options of a physics backend ({} for the C MuJoCo default); a study whose
    experiment has no ``backend`` option refuses another one."""
    if backend == "mujoco" and not device:
        return {}
    experiment = importlib.import_module(study.module).experiment
    if "backend" not in inspect.signature(experiment).parameters:
        raise ValueError(f"the {study.name} experiment ({study.module}) runs on C MuJoCo only; no --backend")
    return {"backend": backend, "device": device}


def build_launcher(
    study: Study,
    grid_name: str,
    quick: bool,
    base_dir: str = "./logs",
    n_seeds: int = 5,
    n_exps_in_parallel: int = 1,
    use_timestamp: bool = True,
    only: dict[str, str] | None = None,
    python: str = sys.executable,
    paper: bool = False,
    backend: str = "mujoco",
    device: str = "",
) -> Launcher:
    """A Launcher with every configuration of ``grid_name`` (or ``all``) on the full or quick schedule.

    Without a timestamp the experiment folder is reused, so a second launch resumes (unfinished
    runs continue from their checkpoints, finished ones return at once). ``python``: the interpreter
    the SLURM scripts call (default: this one). ``backend``/``device``: the physics backend of every
    run (the study's experiment must take them); a warp run off the CPU asks SLURM for a GPU.
    """
    if paper and (quick or study.paper is None):
        raise ValueError(
            f"the {study.name} study has no paper schedule"
            if study.paper is None
            else "--paper or --quick, not both"
        )

    def schedule(name: str) -> dict:
        if quick:
            return study.quick
        return study.paper if paper else {**study.full, **study.full_by_grid.get(name, {})}

    # the schedule wins over a configuration's own keys (the paper's curriculum over the CPU one)
    experiments = [
        dict(grid__=name, **{**config, **schedule(name)})
        for name in study.grid_names(grid_name)
        for config in study.grid(name)
    ]
    experiments = select(experiments, only)
    physics = physics_of(study, backend, device)
    for experiment in experiments:
        experiment.update(physics)
    cores = study.n_cores * (n_exps_in_parallel if study.cores_per_experiment else 1)
    launcher = StudyLauncher(
        python=python,
        exp_name=f"{study.name}_{grid_name}",
        exp_file=study.module,
        n_seeds=n_seeds,
        n_cores=cores,
        memory_per_core=study.memory_per_core,
        days=study.days,
        hours=study.hours,
        gres="gpu:1" if physics.get("backend") == "warp" and device != "cpu" else None,
        base_dir=base_dir,
        n_exps_in_parallel=n_exps_in_parallel,
        use_timestamp=use_timestamp,
        # the flag also makes the constructor refuse an existing experiment folder; a relaunch
        # without a timestamp needs that folder, so the check (two configurations sharing one
        # results folder, at run time) is switched back on after construction
        check_results_directories=use_timestamp,
    )
    launcher._check_results_directories = True
    for experiment in experiments:
        launcher.add_experiment(**experiment)
    return launcher


def parse_only(pairs: Sequence[str] | None) -> dict[str, str]:
    only = {}
    for pair in pairs or ():
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise ValueError(f"--only expects key=value, got {pair!r}")
        only[key.removesuffix("__")] = value
    return only


def parser(study: Study, description: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        description=description, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--grid", default="all", help=f"{', '.join(study.grids.names())} or all")
    parser.add_argument("--local", action="store_true", help="run with joblib here instead of SLURM")
    parser.add_argument("--test", action="store_true", help="build the grid and scripts, run/submit nothing")
    parser.add_argument("--quick", action="store_true", help="short schedule for a smoke run")
    parser.add_argument(
        "--paper",
        action="store_true",
        help="the paper's sizes (thousands of worlds: with --backend warp on a GPU)",
    )
    parser.add_argument("--base-dir", default="./logs")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument(
        "--parallel", "--n_parallel", type=int, default=1, help="experiments at once (joblib / per SLURM job)"
    )
    parser.add_argument(
        "--no-timestamp",
        action="store_true",
        help="reuse <base-dir>/<study>_<grid> (a relaunch resumes unfinished runs, skips finished ones)",
    )
    parser.add_argument(
        "--python",
        default=sys.executable,
        help="interpreter the SLURM scripts call (default: the one running this launcher)",
    )
    parser.add_argument("--backend", default="mujoco", help="physics: mujoco or warp (MuJoCo Warp)")
    parser.add_argument("--device", default="", help="the warp backend's device (cuda, cpu; empty: CUDA)")
    parser.add_argument(
        "--only",
        action="append",
        metavar="KEY=VALUE",
        help="run only the configurations with this value, e.g. --only gait=trot --only method=apex",
    )
    return parser


def main(study: Study, description: str, argv: Sequence[str] | None = None) -> None:
    arguments = parser(study, description)
    args = arguments.parse_args(argv)
    try:
        only = parse_only(args.only)
    except ValueError as err:
        arguments.error(str(err))
    launcher = build_launcher(
        study,
        args.grid,
        args.quick,
        args.base_dir,
        args.seeds,
        args.parallel,
        use_timestamp=not args.no_timestamp,
        only=only,
        python=args.python,
        backend=args.backend,
        device=args.device,
        paper=args.paper,
    )
    launcher.run(local=args.local, test=args.test)

"""The skeleton every study's ``experiment`` shares: the run folder opened on the whole
configuration, resumed or given a new trainer (``run_study``), and the training and evaluation envs
built from one set of options (``train_eval_envs``), so a study declares only what is its own: its
options, their checks, and how its trainer is built."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.core.worlds import BACKENDS
from mushroom_loco.experiments.common.runner import RESUMABLE_KEYS, ExperimentRunner, Trainer

EVAL_SEED_OFFSET = 100_000
"""Evaluation worlds are seeded ``seed + EVAL_SEED_OFFSET``: never the training worlds' streams."""


def open_run(
    results_dir: str | Path,
    seed: int,
    config: dict,
    n_epochs: int,
    checkpoint_every: int,
    best_metric: str,
    best_metrics: dict[str, str],
    resumable_keys: tuple[str, ...] = RESUMABLE_KEYS,
) -> ExperimentRunner:
    """The run's ``ExperimentRunner`` in ``<results_dir>/<seed>``; ``best_metrics`` maps each column
    that may pick ``agent_best`` to "max" or "min" (an unknown ``best_metric`` is a ValueError)."""
    if best_metric not in best_metrics:
        raise ValueError(f"unknown best_metric {best_metric!r}; expected one of {list(best_metrics)}")
    return ExperimentRunner(
        Path(results_dir) / str(seed),
        config,
        n_epochs,
        checkpoint_every,
        best_metric,
        best_metrics[best_metric],
        resumable_keys,
    )


def train_eval_envs(
    env_name: str,
    n_worlds: int,
    n_eval_worlds: int,
    seed: int,
    n_threads: int = 1,
    train_options: dict | None = None,
    eval_options: dict | None = None,
    **options,
) -> tuple[BatchedLocoEnv, BatchedLocoEnv]:
    """The training env (``seed``) and the evaluation env (``seed + EVAL_SEED_OFFSET``) of one
    task with the shared ``options``, plus what only one of them takes (e.g. pushes)."""
    env = BatchedLocoEnv(
        env_name, n_worlds, seed=seed, n_threads=n_threads, **options, **(train_options or {})
    )
    eval_env = BatchedLocoEnv(
        env_name,
        n_eval_worlds,
        seed=seed + EVAL_SEED_OFFSET,
        n_threads=n_threads,
        **options,
        **(eval_options or {}),
    )
    return env, eval_env


def run_study(
    arguments: dict,
    record: dict,
    best_metrics: dict[str, str],
    build_trainer: Callable[[Path], Trainer],
    log: Callable[[dict], str] | None = None,
    resumable_keys: tuple[str, ...] = RESUMABLE_KEYS,
) -> dict:
    """The run of one study configuration: its folder opened on ``arguments`` (the experiment's
    own, which name ``results_dir``, ``seed``, ``n_epochs``, ``checkpoint_every``, ``best_metric``
    and ``torch_threads``) plus ``record`` (hyper-parameters, labels, effective configs); a done run
    returns its last metrics, a killed one resumes exactly, a new one gets
    ``build_trainer(run_dir)``. Returns the last epoch's metrics."""
    runner = open_run(
        arguments["results_dir"],
        arguments["seed"],
        {**arguments, **record},
        arguments["n_epochs"],
        arguments["checkpoint_every"],
        arguments["best_metric"],
        best_metrics,
        resumable_keys,
    )
    if runner.done:
        return runner.finished()
    trainer = runner.begin(arguments["seed"], arguments["torch_threads"])
    if trainer is None:
        try:
            trainer = build_trainer(runner.run_dir)
        except BaseException:
            runner.discard_fresh()  # a refused run leaves nothing its corrected command trips on
            raise
    return runner.run(trainer, log=log)


def physics_options(arguments: dict) -> dict:
    """The envs' physics backend options of an experiment's ``backend`` and ``device`` arguments
    ("" device: the backend's default), checked before any work. Left at the C MuJoCo default they
    are taken out of ``arguments``, so run folders written before the option existed still resume."""
    backend, device = arguments.get("backend", "mujoco"), arguments.get("device", "")
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; expected one of {BACKENDS}")
    if backend == "mujoco":
        if device:
            raise ValueError(f"device={device!r} is an option of the warp backend; pass backend='warp'")
        arguments.pop("backend", None)
        arguments.pop("device", None)
        return {}
    return {"backend": backend, "device": device or None}

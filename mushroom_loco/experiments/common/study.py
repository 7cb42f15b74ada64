"""The skeleton every study's ``experiment`` shares: the run folder opened on the whole
configuration (``open_run``) and the training and evaluation envs built from one set of options
(``train_eval_envs``), so a study declares only what is its own."""

from __future__ import annotations

from pathlib import Path

from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.experiments.common.runner import RESUMABLE_KEYS, ExperimentRunner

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

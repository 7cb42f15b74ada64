"""The thesis's experiment (seed 002, chapter 5) as one function for experiment_launcher:
adversarial imitation (GAIL, GAILfO, VAIL, VAILfO on TRPO or PPO) of MPC demonstrations on the
A1, evaluated every epoch with the thesis's metrics, checkpointed and resumable.

    python -m mushroom_loco.experiments.imitation --env_name UnitreeA1.straight.torque --seed 0

Writes ``results_dir/<seed>/``: ``config.json``, ``metrics.csv`` (one row per epoch),
TensorBoard events in ``tensorboard/``, ``agent_epoch_<E>.msh`` every ``checkpoint_every``
epochs, ``agent_best.msh`` (best R of the stochastic policy by default, as the thesis picks its agents;
see ``best.json``), ``state.json`` (where to resume)
and ``done``.
"""

import csv
import dataclasses
import inspect
import json
import time
import typing
from pathlib import Path

import numpy as np
import torch
from mushroom_rl.core import Core

from mushroom_loco.algorithms import (
    GAIL,
    VAIL,
    AdversarialImitation,
    Demonstrations,
    DiscriminatorConfig,
    GAILfO,
    VAILfO,
)
from mushroom_loco.algorithms.policy_optimizers import PolicyOptimizerConfig
from mushroom_loco.algorithms.vector_core import VectorCore
from mushroom_loco.datasets import load_dataset, save_dataset
from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.goals import EIGHT_DIRECTIONS
from mushroom_loco.environments.vector import BatchedLocoEnv
from mushroom_loco.evaluation.metrics import episode_metrics
from mushroom_loco.expert_generation.pipeline import GenerationConfig, generate
from mushroom_loco.registry import Registry
from mushroom_loco.utils.files import atomic_path

ALGORITHMS: Registry[type[AdversarialImitation]] = Registry("algorithm")
for _algo in (GAIL, GAILfO, VAIL, VAILfO):
    ALGORITHMS.register(_algo.__name__, _algo)
BEST_METRICS = ("R_stochastic", "R_deterministic")

# The experiment's hyper-parameters are the fields of these configs, as keyword arguments
# ``<prefix><field>`` (tuples as comma-separated strings, e.g. policy_actor_hidden="512,256");
# their defaults are these instances' values: the configs' own defaults, except the thesis's
# initial policy standard deviation of 0.5.
HYPER_PARAMETERS = {
    "policy_": PolicyOptimizerConfig(std_0=0.5),
    "disc_": DiscriminatorConfig(),
}


def experiment(
    env_name: str = "UnitreeA1.straight.torque",
    algorithm: str = "GAILfO",
    dataset_path: str = "",
    expert_backend: str = "mujoco",
    expert_samples: int = 10_000,
    expert_noise_seeds: int = 3,
    n_epochs: int = 300,
    n_steps_per_epoch: int = 100_000,
    n_steps_per_fit: int = 1000,
    n_eval_episodes: int = 25,
    n_envs: int = 1,
    checkpoint_every: int = 10,
    best_metric: str = "R_stochastic",
    torch_threads: int = 1,
    seed: int = 0,
    results_dir: str = "./logs",
    **options,
) -> dict:
    """One training run; returns the last epoch's metrics. Already ``done`` runs return at once.

    env_name: registered env; algorithm: GAIL | GAILfO | VAIL | VAILfO;
    dataset_path: demonstrations (.npz); empty: generate them with the MPC expert (expert_backend,
    expert_samples per trajectory at 500 Hz, expert_noise_seeds) for the task's directions;
    n_envs > 1 runs the vector core on a batched env; best_metric: the metrics.csv column that
    picks ``agent_best.msh`` (R_stochastic: the thesis's choice, seed 002 5.1 "we only evaluate
    the stochastic policies"; R_deterministic is the alternative). ``options``: the
    hyper-parameters ``policy_<field>`` of ``PolicyOptimizerConfig`` (policy_kind trpo | ppo,
    policy_actor_hidden, policy_critic_hidden, policy_std_0, ...) and ``disc_<field>`` of
    ``DiscriminatorConfig`` (disc_hidden, disc_lr, disc_info_constraint, ...), the thesis's values
    by default (``HYPER_PARAMETERS``; layer sizes as comma-separated strings); any other keyword
    (e.g. grid=..., task=... from a launcher's ``key__`` folders) is a label, only recorded in
    config.json.
    """
    arguments = {k: v for k, v in locals().items() if k != "options"}
    hyper, labels = _split_options(options)
    policy_config, disc_config = (
        _config_from_options(prefix, defaults, hyper) for prefix, defaults in HYPER_PARAMETERS.items()
    )
    algo = ALGORITHMS.get(algorithm)
    if best_metric not in BEST_METRICS:
        raise ValueError(f"unknown best_metric {best_metric!r}; expected one of {list(BEST_METRICS)}")
    _check_counts(
        n_epochs=n_epochs,
        n_steps_per_epoch=n_steps_per_epoch,
        n_steps_per_fit=n_steps_per_fit,
        n_eval_episodes=n_eval_episodes,
        n_envs=n_envs,
        checkpoint_every=checkpoint_every,
        expert_samples=expert_samples,
        expert_noise_seeds=expert_noise_seeds,
    )
    run_dir = Path(results_dir) / str(seed)
    config = {**arguments, **hyper, "labels": labels}
    _check_same_configuration(run_dir, config)
    if (run_dir / "done").exists():
        print(f"{run_dir} is done; delete its 'done' file to run it again")
        return read_last_metrics(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    _write_json(run_dir / "config.json", config)

    torch.set_num_threads(torch_threads)
    torch.manual_seed(seed)
    np.random.seed(seed)
    dataset = _demonstrations(
        env_name, dataset_path, expert_backend, expert_samples, expert_noise_seeds, seed, run_dir
    )
    env, core_env = _make_envs(env_name, dataset, n_envs, seed)
    if not algo.state_only and dataset.action_mode != env.control.name:
        raise ValueError(
            f"{algorithm} imitates actions, but the demonstrations hold {dataset.action_mode!r} actions and "
            f"{env_name} is controlled by {env.control.name!r}; use the fO variant or matching data"
        )
    demos = Demonstrations.from_trajectories(dataset, env.obs_from_state, with_actions=not algo.state_only)

    state = _read_json(run_dir / "state.json") or {"epoch": 0, "env_steps": 0, "wall_time": 0.0}
    if state["epoch"] > 0:
        agent = algo.load(run_dir / f"agent_epoch_{state['epoch']}.msh", demonstrations=demos)
        print(f"resuming {run_dir} after epoch {state['epoch']}")
    else:
        agent = algo(env.info, demos, policy_config, disc_config, seed=seed)
    rows = read_metrics(run_dir)[: state["epoch"]]
    core = VectorCore(agent, core_env) if n_envs > 1 else Core(agent, core_env)
    # the training-progress signal (curricula, decaying schedules) continues where it stopped
    progress = state.get("training_progress", {"global_step": state["env_steps"], "iteration": 0})
    env.core.progress.load_state_dict(progress)
    if n_envs > 1:
        core.global_step = progress["global_step"]
    writer = _tensorboard(run_dir)
    row: dict = rows[-1] if rows else {}
    for epoch in range(state["epoch"] + 1, n_epochs + 1):
        t0 = time.perf_counter()
        fits_before = len(agent.fit_log)
        core.learn(n_steps=n_steps_per_epoch, n_steps_per_fit=n_steps_per_fit, quiet=True)
        state["env_steps"] += n_steps_per_epoch
        env.core.progress.global_step = state["env_steps"]  # Core (one world) does not count steps itself
        env.core.progress.iteration += len(agent.fit_log) - fits_before
        row = {"epoch": epoch, "env_steps": state["env_steps"]}
        row.update(_episode_reward_sums(env.core))  # training episodes' per-term sums (env reward terms)
        for mode in ("stochastic", "deterministic"):
            agent.deterministic = mode == "deterministic"
            data, info = core.evaluate(n_episodes=n_eval_episodes, quiet=True, get_env_info=True)
            metrics = episode_metrics(data, info, env.info.gamma)
            row.update({f"{key}_{mode}": value for key, value in metrics.items()})
        agent.deterministic = False
        env.core.finished_episodes.clear()  # evaluation episodes are not training episodes
        row.update(_discriminator_stats(agent.fit_log[fits_before:]))
        state["wall_time"] += time.perf_counter() - t0
        row["wall_time"] = state["wall_time"]
        rows.append(row)
        _write_metrics(run_dir, rows)
        for key, value in row.items():
            writer.add_scalar(key, value, state["env_steps"])
        writer.flush()
        best = _read_json(run_dir / "best.json")
        if best is None or best.get("metric") != best_metric or row[best_metric] > best["value"]:
            agent.save(run_dir / "agent_best.msh")
            _write_json(
                run_dir / "best.json", {"epoch": epoch, "metric": best_metric, "value": row[best_metric]}
            )
        if epoch % checkpoint_every == 0 or epoch == n_epochs:
            agent.save(run_dir / f"agent_epoch_{epoch}.msh")
            state["epoch"] = epoch
            state["training_progress"] = env.core.progress.state_dict()
            _write_json(run_dir / "state.json", state)
        print(
            f"[{run_dir}] epoch {epoch}: R {row['R_deterministic']:.1f} (stoch {row['R_stochastic']:.1f}), "
            f"length {row['length_deterministic']:.0f}, {state['env_steps']} steps, "
            f"{state['wall_time']:.0f} s"
        )
    writer.close()
    (run_dir / "done").write_text(time.strftime("%Y-%m-%d %H:%M:%S"))
    return row


def _demonstrations(
    env_name: str, dataset_path: str, backend: str, samples: int, noise_seeds: int, seed: int, run_dir: Path
):
    robot_env = LocoEnv.make(env_name)
    if dataset_path:
        return load_dataset(dataset_path, robot=robot_env.robot)
    if (run_dir / "expert.npz").exists():  # generated before a restart
        return load_dataset(run_dir / "expert.npz", robot=robot_env.robot)
    task = env_name.split(".")[1]
    directions = (0.0,) if task == "straight" else EIGHT_DIRECTIONS
    dataset, _ = generate(
        GenerationConfig(
            robot=robot_env.robot.name,
            backend=backend,
            directions=directions,
            samples_per_trajectory=samples,
            n_noise_seeds=noise_seeds,
            seed=seed,
        ),
        quiet=True,
    )
    save_dataset(dataset, run_dir / "expert.npz")
    return dataset


def _make_envs(env_name: str, dataset, n_envs: int, seed: int):
    if n_envs > 1:
        batched = BatchedLocoEnv(env_name, n_envs, seed=seed, dataset=dataset)
        return batched.env, batched
    env = LocoEnv.make(env_name, dataset=dataset, seed=seed)
    return env, env


def _episode_reward_sums(core) -> dict[str, float]:
    """Mean weighted per-term sums of the episodes that ended since the last call (then forgotten)."""
    episodes = list(core.finished_episodes)
    core.finished_episodes.clear()
    names = core.reward.weights
    return {
        f"episode_reward_{name}": float(np.mean([e[name] for e in episodes])) if episodes else float("nan")
        for name in names
    }


def _discriminator_stats(fit_logs: list[dict]) -> dict[str, float]:
    keys = ("disc_loss", "disc_acc_expert", "disc_acc_policy", "disc_kl", "beta", "imitation_reward")
    stats = {}
    for key in keys:
        values = [log[key] for log in fit_logs if key in log]
        stats[key] = float(np.mean(values)) if values else float("nan")
    return stats


def _hyper_parameters() -> list[inspect.Parameter]:
    """``<prefix><field>`` keyword parameters with the defaults of ``HYPER_PARAMETERS``, typed
    str/int/float/bool as experiment_launcher's argparse needs (tuples: comma-separated str)."""
    params = []
    for prefix, defaults in HYPER_PARAMETERS.items():
        hints = typing.get_type_hints(type(defaults))
        for field in dataclasses.fields(defaults):
            kind, value = hints[field.name], getattr(defaults, field.name)
            if typing.get_origin(kind) is tuple:
                kind, value = str, ",".join(str(v) for v in value)
            elif kind not in (str, int, float, bool):
                raise TypeError(f"{type(defaults).__name__}.{field.name}: {kind} has no command-line form")
            params.append(
                inspect.Parameter(
                    prefix + field.name, inspect.Parameter.KEYWORD_ONLY, default=value, annotation=kind
                )
            )
    return params


def _split_options(options: dict) -> tuple[dict, dict]:
    """(every hyper-parameter, given or else its default; the labels) from ``experiment``'s options.

    A keyword with a hyper-parameter prefix, or named like a config field without its prefix
    (``actor_hidden`` for ``policy_actor_hidden``), is a typo, not a label.
    """
    defaults = {p.name: p.default for p in _HYPER_PARAMETERS}
    fields = {f.name for config in HYPER_PARAMETERS.values() for f in dataclasses.fields(config)}
    typos = [
        k for k in options if k not in defaults and (k.startswith(tuple(HYPER_PARAMETERS)) or k in fields)
    ]
    if typos:
        raise TypeError(f"unknown hyper-parameters {typos}; expected one of: {', '.join(defaults)}")
    hyper = {name: options.get(name, default) for name, default in defaults.items()}
    return hyper, {k: v for k, v in options.items() if k not in defaults}


def _config_from_options(prefix: str, defaults, hyper: dict):
    """The config ``type(defaults)`` from the ``prefix`` hyper-parameters (tuples parsed back)."""
    hints = typing.get_type_hints(type(defaults))
    values = {}
    for field in dataclasses.fields(defaults):
        value = hyper[prefix + field.name]
        if typing.get_origin(hints[field.name]) is tuple and isinstance(value, str):
            value = _parse_tuple(prefix + field.name, value, typing.get_args(hints[field.name])[0])
        values[field.name] = value
    return type(defaults)(**values)


def _parse_tuple(name: str, text: str, item: type) -> tuple:
    try:
        return tuple(item(part) for part in text.split(",") if part.strip())
    except ValueError:
        raise ValueError(f"{name} is comma-separated {item.__name__}s like '512,256', got {text!r}") from None


def _tensorboard(run_dir: Path):
    from tensorboardX import SummaryWriter

    return SummaryWriter(logdir=str(run_dir / "tensorboard"))


INTEGER_COLUMNS = ("epoch", "env_steps")

# Keys a rerun in the same folder may change: where and how fast it runs, and how far it goes.
RESUMABLE_KEYS = ("n_epochs", "checkpoint_every", "torch_threads", "results_dir")


def _check_counts(**counts: int) -> None:
    bad = {name: value for name, value in counts.items() if not (isinstance(value, int) and value >= 1)}
    if bad:
        raise ValueError(f"these options must be integers >= 1: {bad}")


def _check_same_configuration(run_dir: Path, config: dict) -> None:
    """A results folder belongs to one configuration: refuse a request that differs from the stored one."""
    stored = _read_json(run_dir / "config.json")
    if stored is None:
        return
    requested = json.loads(json.dumps(config, default=str))
    differing = sorted(
        key
        for key in set(stored) | set(requested)
        if key not in RESUMABLE_KEYS and stored.get(key) != requested.get(key)
    )
    if differing:
        details = ", ".join(
            f"{k}: stored {stored.get(k)!r}, requested {requested.get(k)!r}" for k in differing
        )
        raise ValueError(
            f"{run_dir} holds a run of another configuration ({details}); use another results_dir"
        )


def read_metrics(run_dir: Path) -> list[dict]:
    path = Path(run_dir) / "metrics.csv"
    if not path.exists():
        return []
    with path.open() as f:
        return [
            {k: int(float(v)) if k in INTEGER_COLUMNS else float(v) for k, v in row.items()}
            for row in csv.DictReader(f)
        ]


def read_last_metrics(run_dir: Path) -> dict:
    rows = read_metrics(run_dir)
    return rows[-1] if rows else {}


def _write_metrics(run_dir: Path, rows: list[dict]) -> None:
    with atomic_path(run_dir / "metrics.csv") as tmp, tmp.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def _write_json(path: Path, data: dict) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(data, indent=2, default=str))


def _read_json(path: Path) -> dict | None:
    return json.loads(path.read_text()) if path.exists() else None


_HYPER_PARAMETERS = _hyper_parameters()
# experiment_launcher builds its argparse from the signature: show the hyper-parameters as
# keyword parameters of their own (``experiment`` itself takes them through ``options``).
_SIGNATURE = inspect.signature(experiment)
experiment.__signature__ = _SIGNATURE.replace(
    parameters=[
        *list(_SIGNATURE.parameters.values())[:-1],
        *_HYPER_PARAMETERS,
        _SIGNATURE.parameters["options"],
    ]
)
experiment.__annotations__ = {
    **experiment.__annotations__,
    **{p.name: p.annotation for p in _HYPER_PARAMETERS},
}


if __name__ == "__main__":
    from experiment_launcher import run_experiment

    run_experiment(experiment)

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
import json
import time
from pathlib import Path

import numpy as np
import torch
from mushroom_rl.core import Core

from mushroom_loco.algorithms import GAIL, VAIL, Demonstrations, DiscriminatorConfig, GAILfO, VAILfO
from mushroom_loco.algorithms.policy_optimizers import PolicyOptimizerConfig
from mushroom_loco.algorithms.vector_core import VectorCore
from mushroom_loco.datasets import load_dataset, save_dataset
from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.goals import EIGHT_DIRECTIONS
from mushroom_loco.environments.vector import BatchedLocoEnv
from mushroom_loco.evaluation.metrics import episode_metrics
from mushroom_loco.expert_generation.pipeline import GenerationConfig, generate
from mushroom_loco.utils.files import atomic_path

ALGORITHMS = {"GAIL": GAIL, "GAILfO": GAILfO, "VAIL": VAIL, "VAILfO": VAILfO}
BEST_METRICS = ("R_stochastic", "R_deterministic")


def experiment(
    env_name: str = "UnitreeA1.straight.torque",
    algorithm: str = "GAILfO",
    policy_optimizer: str = "trpo",
    dataset_path: str = "",
    expert_backend: str = "mujoco",
    expert_samples: int = 10_000,
    expert_noise_seeds: int = 3,
    n_epochs: int = 300,
    n_steps_per_epoch: int = 100_000,
    n_steps_per_fit: int = 1000,
    n_eval_episodes: int = 25,
    n_envs: int = 1,
    actor_hidden: str = "512,256",
    policy_std: float = 0.5,
    critic_lr: float = 1e-4,
    max_kl: float = 5e-3,
    ppo_lr: float = 3e-4,
    disc_hidden: str = "512,256",
    disc_lr: float = 5e-5,
    disc_batch_size: int = 2048,
    disc_fit_every: int = 3,
    disc_entropy: float = 1e-3,
    info_constraint: float = 1.0,
    env_reward_fraction: float = 0.0,
    checkpoint_every: int = 10,
    best_metric: str = "R_stochastic",
    torch_threads: int = 1,
    seed: int = 0,
    results_dir: str = "./logs",
    **labels,
) -> dict:
    """One training run; returns the last epoch's metrics. Already ``done`` runs return at once.

    env_name: registered env; algorithm: GAIL | GAILfO | VAIL | VAILfO; policy_optimizer: trpo | ppo;
    dataset_path: demonstrations (.npz); empty: generate them with the MPC expert (expert_backend,
    expert_samples per trajectory at 500 Hz, expert_noise_seeds) for the task's directions;
    n_envs > 1 runs the vector core on a batched env; actor_hidden / disc_hidden: comma-separated
    layer sizes; best_metric: the metrics.csv column that picks ``agent_best.msh`` (R_stochastic:
    the thesis's choice, seed 002 5.1 "we only evaluate the stochastic policies"; R_deterministic is
    the alternative); the rest are the thesis's hyper-parameters (reference/algorithms.md). ``labels``
    (e.g. grid=..., task=... from a launcher's ``key__`` folders) are only recorded in config.json.
    """
    if algorithm not in ALGORITHMS:
        raise ValueError(f"unknown algorithm {algorithm!r}; expected one of {sorted(ALGORITHMS)}")
    if best_metric not in BEST_METRICS:
        raise ValueError(f"unknown best_metric {best_metric!r}; expected one of {list(BEST_METRICS)}")
    run_dir = Path(results_dir) / str(seed)
    if (run_dir / "done").exists():
        print(f"{run_dir} is done; delete its 'done' file to run it again")
        return read_last_metrics(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    config = {k: v for k, v in locals().items() if k not in ("run_dir",)}
    _write_json(run_dir / "config.json", config)

    torch.set_num_threads(torch_threads)
    torch.manual_seed(seed)
    np.random.seed(seed)
    dataset = _demonstrations(
        env_name, dataset_path, expert_backend, expert_samples, expert_noise_seeds, seed, run_dir
    )
    env, core_env = _make_envs(env_name, dataset, n_envs, seed)
    algo = ALGORITHMS[algorithm]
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
        agent = algo(
            env.info,
            demos,
            PolicyOptimizerConfig(
                kind=policy_optimizer,
                actor_hidden=_sizes(actor_hidden),
                critic_hidden=_sizes(actor_hidden),
                critic_lr=critic_lr,
                max_kl=max_kl,
                actor_lr=ppo_lr,
                std_0=policy_std,
            ),
            DiscriminatorConfig(
                hidden=_sizes(disc_hidden),
                lr=disc_lr,
                batch_size=disc_batch_size,
                fit_every=disc_fit_every,
                entropy_coef=disc_entropy,
                info_constraint=info_constraint,
                env_reward_fraction=env_reward_fraction,
            ),
            seed=seed,
        )
    rows = read_metrics(run_dir)[: state["epoch"]]
    core = VectorCore(agent, core_env) if n_envs > 1 else Core(agent, core_env)
    writer = _tensorboard(run_dir)
    row: dict = rows[-1] if rows else {}
    for epoch in range(state["epoch"] + 1, n_epochs + 1):
        t0 = time.perf_counter()
        fits_before = len(agent.fit_log)
        core.learn(n_steps=n_steps_per_epoch, n_steps_per_fit=n_steps_per_fit, quiet=True)
        state["env_steps"] += n_steps_per_epoch
        row = {"epoch": epoch, "env_steps": state["env_steps"]}
        for mode in ("stochastic", "deterministic"):
            agent.deterministic = mode == "deterministic"
            data, info = core.evaluate(n_episodes=n_eval_episodes, quiet=True, get_env_info=True)
            metrics = episode_metrics(data, info, env.info.gamma)
            row.update({f"{key}_{mode}": value for key, value in metrics.items()})
        agent.deterministic = False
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


def _discriminator_stats(fit_logs: list[dict]) -> dict[str, float]:
    keys = ("disc_loss", "disc_acc_expert", "disc_acc_policy", "disc_kl", "beta", "imitation_reward")
    stats = {}
    for key in keys:
        values = [log[key] for log in fit_logs if key in log]
        stats[key] = float(np.mean(values)) if values else float("nan")
    return stats


def _sizes(text: str) -> tuple[int, ...]:
    try:
        return tuple(int(part) for part in str(text).split(",") if part.strip())
    except ValueError:
        raise ValueError(f"layer sizes are comma-separated integers like '512,256', got {text!r}") from None


def _tensorboard(run_dir: Path):
    from tensorboardX import SummaryWriter

    return SummaryWriter(logdir=str(run_dir / "tensorboard"))


def read_metrics(run_dir: Path) -> list[dict]:
    path = Path(run_dir) / "metrics.csv"
    if not path.exists():
        return []
    with path.open() as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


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


if __name__ == "__main__":
    from experiment_launcher import run_experiment

    run_experiment(experiment)

"""Off-policy adversarial imitation on the A1 (issue 28): DAC's forms (``algorithms/dac.py``: SAC on
the reward of a discriminator of (s, a) or (s, s'), with or without VAIL's bottleneck, DAC's
absorbing state) on the thesis's task and control, no task reward, the thesis's metrics every
epoch — to see how many fewer samples than the on-policy GAIL/VAIL(fO)-TRPO they need to walk.

    python -m mushroom_loco.experiments.off_policy_imitation --env_name UnitreeA1.straight.torque --seed 0

The same run folder as ``experiments.imitation`` (``config.json``, ``metrics.csv``, checkpoints that
resume exactly, ``agent_best.pt`` by ``best_metric``); agent files are SAC's weights-only torch files
(``SAC.load``). ``n_envs`` > 1 collects from N batched worlds (``VectorCore``).
"""

import inspect
from functools import partial
from pathlib import Path

from mushroom_rl.core import Core

from mushroom_loco.algorithms.dac import DAC, DAC_DISCRIMINATOR, VDAC, DACfO, VDACfO
from mushroom_loco.algorithms.demonstrations import Demonstrations
from mushroom_loco.algorithms.sac import SACConfig
from mushroom_loco.algorithms.vector_core import VectorCore
from mushroom_loco.experiments.common.demonstrations import demonstrations_for
from mushroom_loco.experiments.common.options import HyperParameters
from mushroom_loco.experiments.common.study import physics_options, run_study
from mushroom_loco.experiments.common.trainers import (
    ImitationTrainer,
    check_imitation_counts,
    expert_cadence,
    imitation_log_line,
)
from mushroom_loco.experiments.imitation import BEST_METRICS, check_action_mode, imitation_env
from mushroom_loco.registry import Registry

__all__ = ["ALGORITHMS", "HYPER_PARAMETERS", "OffPolicyTrainer", "experiment"]

# the off-policy counterparts of the thesis's GAIL, VAIL, GAILfO and VAILfO (section 5.2)
ALGORITHMS: Registry[type] = Registry("off-policy imitation algorithm")
for _algorithm in (DAC, VDAC, DACfO, VDACfO):
    ALGORITHMS.register(_algorithm.__name__, _algorithm)

# 1 M transitions of the A1's 37-D observation pairs are ~350 MB: a run keeps 500 k
HYPER_PARAMETERS = HyperParameters({"sac_": SACConfig(replay_size=500_000), "disc_": DAC_DISCRIMINATOR})


class OffPolicyTrainer(ImitationTrainer):
    """``ImitationTrainer`` around a SAC-family agent: its agent files are torch files."""

    agent_suffix = ".pt"


def experiment(
    env_name: str = "UnitreeA1.straight.torque",
    algorithm: str = "DACfO",
    dataset_path: str = "",
    expert_backend: str = "mujoco",
    expert_samples: int = 10_000,
    expert_noise_seeds: int = 3,
    n_epochs: int = 100,
    n_steps_per_epoch: int = 10_000,
    n_steps_per_fit: int = 50,
    n_eval_episodes: int = 10,
    n_envs: int = 1,
    backend: str = "mujoco",
    device: str = "",
    checkpoint_every: int = 10,
    best_metric: str = "R_deterministic",
    init_agent: str = "",
    heading_frame: bool = False,
    torch_threads: int = 1,
    seed: int = 0,
    results_dir: str = "./logs",
    **options,
) -> dict:
    """One off-policy imitation run; returns the last epoch's metrics. Already ``done`` runs return
    at once.

    Args:
        env_name: a UnitreeA1 task (thesis: UnitreeA1.straight.torque);
        algorithm: DAC | VDAC (the discriminator on (s, a): GAIL's, VAIL's; the demonstrations'
            actions must be of the env's control mode) | DACfO | VDACfO (on (s, s'));
        dataset_path: expert dataset (.npz); empty: generate one with the MPC (expert_backend,
            expert_samples per trajectory, expert_noise_seeds), cached in the run folder;
        expert_backend: mujoco | pybullet, the MPC expert's simulator;
        expert_samples: samples per expert trajectory when generating;
        expert_noise_seeds: noise seeds per direction when generating;
        n_epochs: epochs of n_steps_per_epoch environment steps;
        n_steps_per_epoch: environment steps per epoch, a multiple of n_steps_per_fit;
        n_steps_per_fit: environment steps between fits (each fit takes sac_updates_per_step
            gradient steps per step; with n_envs worlds, a multiple of n_envs);
        n_eval_episodes: evaluation episodes per policy (stochastic and deterministic) and epoch;
        n_envs: 1: one env and mushroom-rl's Core; N: N batched worlds and VectorCore;
        backend: mujoco | warp, the physics of the envs;
        device: the warp device ("" its default);
        checkpoint_every: epochs between agent files and resume checkpoints;
        best_metric: the metrics.csv column that picks agent_best.pt (R_deterministic,
            R_stochastic or their gait-weighted R_gait_*);
        init_agent: a SAC-family agent file of an earlier run (``agent_best.pt``, ``agent_epoch_<n>.pt``)
            whose actor, critics and temperature start this run (``SAC.warm_start``: a task
            curriculum, e.g. the straight walker on ``8dir``); "" starts from scratch (not recorded);
        heading_frame: the policy (and so the discriminator) observes the A1's heading-frame
            observation (``unitree_a1.HEADING_FRAME_PARTS``: no yaw, the goal's direction relative to
            the heading) instead of the thesis's world frame; False is not recorded;
        torch_threads: torch CPU threads;
        seed: seeds the env, the expert data, SAC and the discriminator;
        results_dir: run folder parent (the run is results_dir/<seed>);
        **options: hyper-parameters ``sac_<field>`` (``SACConfig``) and ``disc_<field>``
            (``DiscriminatorConfig``, DAC's by default); other keywords are labels.
    """
    arguments = {k: v for k, v in locals().items() if k != "options"}
    physics = physics_options(arguments)
    arguments["init_agent"] = init_agent = _init_agent_path(init_agent)
    if not init_agent:  # not recorded: the runs of before the option
        arguments.pop("init_agent")
    if not heading_frame:  # not recorded: the runs of before the option
        arguments.pop("heading_frame")
    env_options = {**physics, **({"heading_frame": True} if heading_frame else {})}
    hyper, labels = HYPER_PARAMETERS.split(options, known=inspect.signature(experiment).parameters)
    sac_config, disc_config = (HYPER_PARAMETERS.config(prefix, hyper) for prefix in ("sac_", "disc_"))
    algo = ALGORITHMS.get(algorithm)
    check_imitation_counts(
        n_epochs,
        n_steps_per_epoch,
        n_steps_per_fit,
        n_eval_episodes,
        n_envs,
        checkpoint_every,
        expert_samples,
        expert_noise_seeds,
    )
    record = {**hyper, "labels": labels}
    build = partial(
        _build_trainer,
        env_name=env_name,
        algo=algo,
        sac_config=sac_config,
        disc_config=disc_config,
        demonstrations=(dataset_path, expert_backend, expert_samples, expert_noise_seeds),
        steps=(n_steps_per_epoch, n_steps_per_fit, n_eval_episodes),
        n_envs=n_envs,
        seed=seed,
        env_options=env_options,
        init_agent=init_agent,
    )
    return run_study(arguments, record, BEST_METRICS, build, log=imitation_log_line)


def _build_trainer(
    run_dir: Path,
    env_name: str,
    algo: type,
    sac_config: SACConfig,
    disc_config,
    demonstrations: tuple,
    steps: tuple[int, int, int],
    n_envs: int,
    seed: int,
    env_options: dict | None = None,
    init_agent: str = "",
) -> OffPolicyTrainer:
    dataset = demonstrations_for(env_name, *demonstrations, seed, run_dir)
    env = imitation_env(env_name, dataset, n_envs, n_envs > 1, seed, env_options or {})
    check_action_mode(algo, dataset, env, env_name)
    demos = Demonstrations.from_trajectories(
        dataset,
        lambda qpos, qvel, goal: env.obs_from_state(qpos, qvel, goal, group="policy"),
        with_actions=not algo.state_only,
    )
    agent = algo(env.info, demos, sac_config, disc_config, seed=seed)
    if init_agent:
        agent.warm_start(init_agent)
    core = VectorCore(agent, env) if n_envs > 1 else Core(agent, env)
    return OffPolicyTrainer(agent, env, core, *steps, expert_touchdowns=expert_cadence(dataset))


def _init_agent_path(init_agent: str) -> str:
    """The warm start's agent file as an absolute path, checked before any work."""
    if not init_agent:
        return ""
    path = Path(init_agent).expanduser().resolve()
    if not path.is_file():
        raise FileNotFoundError(f"init_agent {init_agent!r}: no such agent file (a run's agent_*.pt)")
    return str(path)


HYPER_PARAMETERS.expose(experiment)

if __name__ == "__main__":
    from mushroom_loco.experiments.common.command_line import run_experiment

    run_experiment(experiment)

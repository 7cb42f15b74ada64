"""The thesis's experiment (chapter 5) as one function for experiment_launcher:
adversarial imitation (GAIL, GAILfO, VAIL, VAILfO on TRPO or PPO) of MPC demonstrations on the
A1, evaluated every epoch with the thesis's metrics, checkpointed and resumable.

    python -m mushroom_loco.experiments.imitation --env_name UnitreeA1.straight.torque --seed 0

Writes ``results_dir/<seed>/``: ``config.json``, ``metrics.csv`` (one row per epoch),
TensorBoard events in ``tensorboard/``, ``agent_epoch_<E>.msh`` every ``checkpoint_every``
epochs, ``agent_best.msh`` (best R of the stochastic policy by default, as the thesis picks its agents;
see ``best.json``), ``state.json`` and ``resume.pkl`` (where and how to resume exactly) and ``done``
(``ExperimentRunner``).
"""

import inspect
from functools import partial
from pathlib import Path

from mushroom_rl.core import Core

from mushroom_loco.algorithms import (
    AMP,
    AMP_BCE,
    GAIL,
    VAIL,
    AdversarialImitation,
    Demonstrations,
    DiscriminatorConfig,
    GAILfO,
    VAILfO,
)
from mushroom_loco.algorithms.adversarial import preset_with_changes
from mushroom_loco.algorithms.policy_optimizers import PolicyOptimizerConfig
from mushroom_loco.algorithms.vector_core import VectorCore
from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.experiments.common.demonstrations import demonstrations_for
from mushroom_loco.experiments.common.options import HyperParameters
from mushroom_loco.experiments.common.runner import read_last_metrics, read_metrics
from mushroom_loco.experiments.common.study import physics_options, run_study
from mushroom_loco.experiments.common.trainers import (
    ImitationTrainer,
    check_imitation_counts,
    expert_cadence,
    imitation_log_line,
)
from mushroom_loco.registry import Registry
from mushroom_loco.utils.memory import check_fits

__all__ = [
    "ALGORITHMS",
    "THESIS_CODE_VAILFO",
    "HYPER_PARAMETERS",
    "ImitationTrainer",
    "experiment",
    "imitation_env",
    "read_last_metrics",
    "read_metrics",
]

ALGORITHMS: Registry[type[AdversarialImitation]] = Registry("algorithm")
for _algo in (GAIL, GAILfO, VAIL, VAILfO, AMP, AMP_BCE):
    ALGORITHMS.register(_algo.__name__, _algo)
# R_gait_*: R discounted for an aperiodic or bouncing gait (evaluation/gait.py)
BEST_METRICS = {
    "R_stochastic": "max",
    "R_deterministic": "max",
    "R_gait_stochastic": "max",
    "R_gait_deterministic": "max",
    "R_cadence_stochastic": "max",  # R_gait discounted for a cadence off the expert's
    "R_cadence_deterministic": "max",
}

# The experiment's hyper-parameters are the fields of these configs, as keyword arguments
# ``<prefix><field>`` (tuples as comma-separated strings, e.g. policy_actor_hidden="512,256");
# their defaults are these instances' values: the configs' own defaults, except the thesis's
# initial policy standard deviation of 0.5.
HYPER_PARAMETERS = HyperParameters(
    {
        "policy_": PolicyOptimizerConfig(std_0=0.5),
        "disc_": DiscriminatorConfig(),
    }
)

# The configuration of the thesis's public code (tja72/IRL_unitreeA1 on imitation_lib, read for
# issue 16; docs/thesis_mdp.md): what its text does not state. Experiment keyword arguments; the
# launcher's ``faithful`` grid runs them. Left as ours: one expert batch of 1000 drawn per update
# (theirs: without replacement, the same here in expectation), the standardizer updated once per
# fit (theirs: on every forward pass), its foot-force window reset per episode, NormcInitializer.
THESIS_CODE_VAILFO = dict(
    algorithm="VAILfO",
    foot_forces=True,  # 49-D policy input: 37 + 12 foot contact forces; the discriminator sees 37
    policy_std_0=1.0,
    policy_activation="relu",
    policy_critic_lr=1e-4,
    policy_critic_batch_size=256,
    policy_critic_epochs=5,  # mushroom-rl TRPO's default critic_fit_params
    policy_lam=0.97,
    policy_max_kl=5e-3,
    policy_n_epochs_cg=25,
    policy_cg_damping=0.1,
    policy_ent_coeff=1e-3,
    policy_standardize=True,  # one running standardizer for policy and critic inputs
    disc_hidden="256",  # VAIL encoder [256] → z 128
    disc_activation="relu",
    disc_entropy_coef=0.0,
    disc_lr=5e-5,
    disc_batch_size=2000,  # 1000 policy + 1000 expert pairs: one Adam step
    disc_fit_every=3,
    disc_info_constraint=1.0,  # the thesis text's I_c (its launchers also tried 0.1, 0.5, 0.01)
)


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
    batched: bool = False,
    foot_forces: bool = False,
    backend: str = "mujoco",
    device: str = "",
    checkpoint_every: int = 10,
    best_metric: str = "R_stochastic",
    torch_threads: int = 1,
    seed: int = 0,
    results_dir: str = "./logs",
    **options,
) -> dict:
    """One training run; returns the last epoch's metrics. Already ``done`` runs return at once.

    Args:
        env_name: a registered env (``mushroom-loco envs``), e.g. UnitreeA1.8dir.torque;
        algorithm: GAIL | GAILfO | VAIL | VAILfO | AMP | AMP_BCE (``ALGORITHMS``; the AMP pair on
            (s, s') with their presets, ``adversarial.presets``);
        dataset_path: demonstrations (.npz); empty: generate them with the MPC expert for the
            task's directions (written to the run folder as expert.npz);
        expert_backend: simulator of the MPC expert when generating: mujoco | pybullet;
        expert_samples: samples per generated trajectory, at 500 Hz;
        expert_noise_seeds: generated trajectories per direction (seed 0 without noise);
        n_epochs: epochs of the run (each: learning, evaluation, a metrics.csv row);
        n_steps_per_epoch: environment steps per epoch, a multiple of n_steps_per_fit;
        n_steps_per_fit: steps per agent fit (one TRPO/PPO update), a multiple of n_envs;
        n_eval_episodes: episodes per evaluation, of the stochastic and of the deterministic policy;
        n_envs: worlds; > 1 runs the vector core on a batched env;
        batched: the batched env and the vector core also for n_envs=1 (they give the one-world
            run's curve bit for bit: the batched path's record test);
        foot_forces: the thesis code's 49-D policy observation (37 + 12 foot contact forces, A1 only);
            the discriminator keeps seeing the 37-D part, as there;
        backend: mujoco | warp, the physics of the envs (warp: MuJoCo Warp);
        device: the warp backend's device (cuda, cpu; empty: CUDA if there is one);
        checkpoint_every: epochs between checkpoints (agent_epoch_<E>.msh and the resume point);
        best_metric: the metrics.csv column that picks agent_best.msh (R_stochastic: the thesis's
            choice, 5.1 "we only evaluate the stochastic policies"; R_deterministic is the
            alternative);
        torch_threads: torch's intra-op threads;
        seed: seed of torch, numpy and the worlds' generators; the run writes <results_dir>/<seed>/;
        results_dir: folder of the runs, one subfolder per seed;
        options: the hyper-parameters ``policy_<field>`` of ``PolicyOptimizerConfig`` and
            ``disc_<field>`` of ``DiscriminatorConfig``, the thesis's values by default; a ``disc_``
            option left at its default takes the algorithm's preset value (the AMP pair's differ;
            config.json records the effective ``discriminator``; ``HYPER_PARAMETERS``; layer sizes
            as comma-separated strings); any other keyword (e.g. grid=..., task=... from a
            launcher's ``key__`` folders) is a label, only recorded in config.json.
    """
    arguments = {k: v for k, v in locals().items() if k != "options"}
    if not batched:  # not recorded: run folders of before the option hold this configuration
        arguments.pop("batched")
    physics = physics_options(arguments)
    hyper, labels = HYPER_PARAMETERS.split(options, known=inspect.signature(experiment).parameters)
    policy_config, disc_config = (HYPER_PARAMETERS.config(prefix, hyper) for prefix in ("policy_", "disc_"))
    algo = ALGORITHMS.get(algorithm)
    disc_config = preset_with_changes(algo.preset, disc_config)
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
    record = {**hyper, "labels": labels, "discriminator": disc_config.to_dict()}
    build = partial(
        build_trainer,
        env_name=env_name,
        algo=algo,
        policy_config=policy_config,
        disc_config=disc_config,
        demonstrations=(dataset_path, expert_backend, expert_samples, expert_noise_seeds),
        steps=(n_steps_per_epoch, n_steps_per_fit, n_eval_episodes),
        n_envs=n_envs,
        batched=batched or n_envs > 1,
        foot_forces=foot_forces,
        seed=seed,
        physics=physics,
    )
    return run_study(arguments, record, BEST_METRICS, build, log=imitation_log_line)


def check_action_mode(algo: type, dataset, env, env_name: str) -> None:
    """A state-action imitator (``algo.state_only`` False) needs demonstrations whose actions are of
    the env's control mode (the MPC's torques fit only the torque tasks)."""
    if not algo.state_only and dataset.action_mode != env.control.name:
        raise ValueError(
            f"{algo.__name__} imitates actions, but the demonstrations hold {dataset.action_mode!r} "
            f"actions and {env_name} is controlled by {env.control.name!r}; "
            "use the fO variant or matching data"
        )


def build_trainer(
    run_dir: Path,
    env_name: str,
    algo: type[AdversarialImitation],
    policy_config: PolicyOptimizerConfig,
    disc_config: DiscriminatorConfig,
    demonstrations: tuple[str, str, int, int],
    steps: tuple[int, int, int],
    n_envs: int,
    batched: bool,
    foot_forces: bool,
    seed: int,
    physics: dict | None = None,
) -> ImitationTrainer:
    """A new run's trainer: its demonstrations (``demonstrations_for``: path, expert backend,
    samples, noise seeds), the env (one world for mushroom-rl's ``Core``, N batched for
    ``VectorCore``; ``physics``: its backend options), the agent on the demonstrations'
    observations, and the epoch's step counts ``steps`` (per epoch, per fit, evaluation episodes)."""
    dataset = demonstrations_for(env_name, *demonstrations, seed, run_dir)
    env_options = {"foot_forces": True} if foot_forces else {}
    env = imitation_env(env_name, dataset, n_envs, batched, seed, {**env_options, **(physics or {})})
    # a fit holds its n_steps_per_fit transitions (s, a, r, s', flags) as float64 arrays, ~2x for copies
    obs_dim, act_dim = env.info.observation_space.shape[0], env.info.action_space.shape[0]
    check_fits("transitions of a fit", steps[1], 16 * (2 * obs_dim + act_dim + 4), name="n_steps_per_fit")
    check_action_mode(algo, dataset, env, env_name)
    # with foot forces the demonstrations are the 37-D "disc" rows, the mask their part of the 49
    group = "disc" if foot_forces else "policy"
    demos = Demonstrations.from_trajectories(
        dataset,
        lambda qpos, qvel, goal: env.obs_from_state(qpos, qvel, goal, group=group),
        with_actions=not algo.state_only,
    )
    obs_mask = env.observation.mask(env.observations["disc"].parts) if foot_forces else None
    agent = algo(env.info, demos, policy_config, disc_config, obs_mask=obs_mask, seed=seed)
    core = VectorCore(agent, env) if batched else Core(agent, env)
    return ImitationTrainer(agent, env, core, *steps, expert_touchdowns=expert_cadence(dataset))


def imitation_env(env_name: str, dataset, n_envs: int, batched: bool, seed: int, options: dict):
    """One ``LocoEnv`` for mushroom-rl's ``Core``, or N batched worlds for ``VectorCore`` (the
    thesis's envs for the on- and the off-policy imitation experiments)."""
    if batched:
        return BatchedLocoEnv(env_name, n_envs, seed=seed, dataset=dataset, **options)
    return LocoEnv.make(env_name, dataset=dataset, seed=seed, **options)


HYPER_PARAMETERS.expose(experiment)

if __name__ == "__main__":
    # experiment_launcher's run_experiment, with a help line per option in --help
    from mushroom_loco.experiments.common.command_line import run_experiment

    run_experiment(experiment)

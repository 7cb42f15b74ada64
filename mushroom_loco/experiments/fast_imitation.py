"""The GAIL family from observation on many worlds: our fast configuration of the thesis study
 — ``BatchedPPO`` on N batched A1 worlds with the adversarial component as its only
reward, instead of TRPO on one world.

    python -m mushroom_loco.experiments.fast_imitation --env_name UnitreeA1.straight.torque --seed 0

The discriminator sees K frames (``disc_frames``; 2: (s, s')) of the env's observation group
``disc`` (the thesis's 37-D terms by default); its positives are the same windows of the
demonstrations, by the env's own terms.
Every epoch trains ``n_iterations_per_epoch`` PPO iterations of ``n_envs`` × ``n_steps_per_env``
samples, then ``WalkingEvaluator`` runs the deterministic policy for the thesis's 1000 steps from
dataset starts: R, episode length, forward speed, touchdowns per foot, trunk height. Files as
every ``ExperimentRunner`` run (``agent_*.pt`` load with ``BatchedPPO.load``, weights_only).
"""

import inspect
from dataclasses import replace
from pathlib import Path

import numpy as np

from mushroom_loco.algorithms.adversarial import (
    AdversarialComponent,
    DiscriminatorConfig,
    ExpertSamples,
    preset_with_changes,
)
from mushroom_loco.algorithms.adversarial.absorbing import AbsorbingStyleReward, with_indicator
from mushroom_loco.algorithms.adversarial.batched import StyleReward
from mushroom_loco.algorithms.behavior_cloning import clone_behaviour
from mushroom_loco.algorithms.on_policy_runner import OnPolicyRunner
from mushroom_loco.algorithms.ppo import BatchedPPO, PPOConfig
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.mdp.observation import DEFAULT_PARTS
from mushroom_loco.evaluation.walking import WalkingEvaluator, gait_statistics
from mushroom_loco.experiments.common.demonstrations import demonstrations_for
from mushroom_loco.experiments.common.options import HyperParameters
from mushroom_loco.experiments.common.runner import check_counts, write_json
from mushroom_loco.experiments.common.study import physics_options, run_study, train_eval_envs
from mushroom_loco.experiments.common.trainers import OnPolicyTrainer, expert_cadence

# the state-only members of the GAIL family and AMP: their presets (adversarial.PRESETS)
ALGORITHMS = {"GAILfO": False, "VAILfO": True, "AMP": False, "AMP_BCE": False}  # name -> variational
AIR_TIME_THRESHOLD = 0.25  # s: the MPC expert's swings last 0.2 s (trot period 0.5 s, duty 0.6)
TRACKING = "tracking"  # no discriminator: the env tracks the expert's gait cycles (a1_reference)
# R_gait, R_cadence: evaluation/gait.py
BEST_METRICS = {"R": "max", "episode_length": "max", "R_gait": "max", "R_cadence": "max"}
RESUMABLE_KEYS = ("n_epochs", "checkpoint_every", "torch_threads", "results_dir", "physics_threads")

# Our fast configuration (docs/results/time_to_walk: the one-change-at-a-time table behind it):
# AMP's discriminator as the style reward beside a velocity task reward, each with its own
# critic, under PD position control; the experiment's defaults are the pure-imitation start.
FAST = dict(env_name="UnitreeA1.straight.pd_actuator", algorithm="AMP", task_reward=1.0)

# The PPO defaults of every run of this experiment.
HYPER_PARAMETERS = HyperParameters(
    {
        "ppo_": PPOConfig(
            lr=3e-4,
            schedule="fixed",
            entropy_coef=0.0,
            n_epochs=5,
            n_minibatches=4,
            actor_hidden=(512, 256),
            critic_hidden=(512, 256),
            init_std=0.5,
        ),
        "disc_": DiscriminatorConfig(),
    }
)


def experiment(
    env_name: str = "UnitreeA1.straight.torque",
    algorithm: str = "GAILfO",
    dataset_path: str = "",
    expert_backend: str = "mujoco",
    expert_samples: int = 10_000,
    expert_noise_seeds: int = 3,
    disc_parts: str = "",
    disc_frames: int = 2,
    style_scale: float = 1.0,
    task_reward: float = 0.0,
    air_time_reward: float = 0.0,
    absorbing: bool = False,
    bc_epochs: int = 0,
    n_epochs: int = 20,
    n_iterations_per_epoch: int = 10,
    n_envs: int = 64,
    n_steps_per_env: int = 32,
    n_eval_envs: int = 8,
    n_eval_steps: int = 1000,
    physics_threads: int = 1,
    backend: str = "mujoco",
    device: str = "",
    checkpoint_every: int = 1,
    best_metric: str = "R",
    torch_threads: int = 1,
    seed: int = 0,
    results_dir: str = "./logs",
    **options,
) -> dict:
    """One run; returns the last epoch's metrics. Already ``done`` runs return at once.

    Args:
        env_name: a registered A1 env, e.g. UnitreeA1.straight.torque or UnitreeA1.8dir.torque;
        algorithm: GAILfO | VAILfO | AMP | AMP_BCE (the discriminator's preset; ``ALGORITHMS``), or
            tracking: no discriminator, APEX's motion imitation of the demonstrations' gait cycles
            (``environments.a1_reference``: reward groups "imitation" and "task", one critic each);
        dataset_path: demonstrations (.npz); empty: generate them with the MPC expert (expert.npz);
        expert_backend: simulator of the MPC expert when generating: mujoco | pybullet;
        expert_samples: samples per generated trajectory, at 500 Hz;
        expert_noise_seeds: generated trajectories per direction (seed 0 without noise);
        disc_parts: comma-separated observation terms the discriminator sees (empty: the thesis's
            37-D observation ``DEFAULT_PARTS``, without foot forces, as the thesis's code);
        disc_frames: K consecutive frames per discriminator sample (2: (s, s'); more let it see the
            gait's rhythm: 10 frames span 0.1 s, half the expert's swing);
        style_scale: factor on the discriminator's reward;
        task_reward: 0 (default): pure imitation, the discriminator's reward is the only one; > 0: a
            velocity-tracking reward exp(−‖v* − v‖²/0.25) as a second reward group "task" with its own
            critic, weighted ``task_reward`` against the style group's 1 (AMP's setting, not the
            thesis's: it rewards the very quantity R measures);
        air_time_reward: with task_reward > 0, the weight of legged_gym's feet air time term in the task
            group (Σ_feet (t_air − 0.25 s) at each touchdown), meant for the expert's longer swings
            (measured: faster to R ≥ 980, but a faster cadence; docs/results/time_to_walk);
        absorbing: the absorbing-state treatment of falls (Kostrikov et al. 2019,
            ``adversarial.absorbing``): the discriminator scores the state after a fall, whose
            value the falling step receives; pair it with a reward that can be negative (disc_reward=logit);
        bc_epochs: > 0: warm-start the actor by behaviour cloning on the demonstrations' actions for
            this many passes (``behavior_cloning``; then the run also uses the expert's actions);
        n_epochs: epochs of the run (each: PPO iterations, an evaluation, a metrics.csv row);
        n_iterations_per_epoch: PPO iterations per epoch;
        n_envs: training worlds;
        n_steps_per_env: rollout steps per world and iteration (samples: n_envs × n_steps_per_env);
        n_eval_envs: worlds of the evaluation (deterministic policy, dataset starts);
        n_eval_steps: steps of each evaluation (the thesis's 1000);
        physics_threads: threads stepping the batched physics;
        backend: mujoco | warp, the physics of the training and evaluation envs (warp: MuJoCo Warp);
        device: the warp backend's device (cuda, cpu; empty: CUDA if there is one);
        checkpoint_every: epochs between checkpoints (agent_epoch_<E>.pt and the resume point);
        best_metric: R | episode_length picks ``agent_best.pt``;
        torch_threads: torch's intra-op threads;
        seed: seed of torch, numpy and the worlds' generators; the run writes <results_dir>/<seed>/;
        results_dir: folder of the runs, one subfolder per seed;
        options: ``ppo_<field>`` of ``PPOConfig`` (our fast defaults, ``HYPER_PARAMETERS``), ``disc_<field>``
            of ``DiscriminatorConfig`` (left at their defaults: the algorithm's preset) and labels.
    """
    arguments = {k: v for k, v in locals().items() if k != "options"}
    physics = physics_options(arguments)
    hyper, labels = HYPER_PARAMETERS.split(options, known=inspect.signature(experiment).parameters)
    _check_options(algorithm, style_scale, disc_frames, bc_epochs, air_time_reward, task_reward)
    check_counts(
        n_epochs=n_epochs,
        n_iterations_per_epoch=n_iterations_per_epoch,
        n_envs=n_envs,
        n_steps_per_env=n_steps_per_env,
        n_eval_envs=n_eval_envs,
        physics_threads=physics_threads,
    )
    if n_eval_steps < 2:
        raise ValueError(f"n_eval_steps must be >= 2, got {n_eval_steps}")
    ppo_config = HYPER_PARAMETERS.config("ppo_", hyper)
    tracking = algorithm == TRACKING
    if tracking:
        groups = ("imitation", "task")
        if len(ppo_config.reward_group_weights) == 1:  # left at its default: APEX's two critics
            ppo_config = replace(ppo_config, reward_group_weights=(0.5, 0.5))
    else:
        groups = ("style", "task") if task_reward > 0 else ("style",)
        if task_reward > 0:
            ppo_config = replace(ppo_config, reward_group_weights=(1.0, float(task_reward)))
    disc_config = (
        None if tracking else preset_with_changes(algorithm, HYPER_PARAMETERS.config("disc_", hyper))
    )
    demonstrations = (dataset_path, expert_backend, expert_samples, expert_noise_seeds)

    def build(run_dir: Path) -> OnPolicyTrainer:
        dataset = demonstrations_for(env_name, *demonstrations, seed, run_dir)
        if dataset.contacts is not None:  # the expert's cadence, to read the policy's against
            write_json(run_dir / "expert_gait.json", gait_statistics(dataset))
        env_options = _env_options(tracking, dataset, disc_parts, task_reward, air_time_reward)
        env, eval_env = train_eval_envs(
            env_name, n_envs, n_eval_envs, seed, physics_threads, **env_options, **physics
        )
        agent = BatchedPPO(env.info, ppo_config, seed=seed)
        if bc_epochs > 0:
            warm_start(agent, env, dataset, bc_epochs, seed, run_dir)
        style = None
        if not tracking:
            pairs = expert_windows(env, dataset, "disc", disc_frames)
            style = _style_reward(
                pairs, algorithm, disc_config, disc_frames, absorbing, ppo_config.gamma, style_scale, seed
            )
        runner = OnPolicyRunner(env, agent, n_steps_per_env, reward_groups=groups, style=style)
        evaluator = WalkingEvaluator(eval_env, n_eval_steps, expert_touchdowns=expert_cadence(dataset))
        return OnPolicyTrainer(runner, evaluator, n_iterations_per_epoch)

    disc_record = {"discriminator": disc_config.to_dict()} if disc_config else {}
    record = {**hyper, "labels": labels, **disc_record}
    return run_study(arguments, record, BEST_METRICS, build, log=_log, resumable_keys=RESUMABLE_KEYS)


def _check_options(
    algorithm: str,
    style_scale: float,
    disc_frames: int,
    bc_epochs: int,
    air_time_reward: float,
    task_reward: float,
) -> None:
    """A ValueError naming the option for each value this experiment cannot run with."""
    if algorithm not in ALGORITHMS and algorithm != TRACKING:
        raise ValueError(f"unknown algorithm {algorithm!r}; expected one of {[*ALGORITHMS, TRACKING]}")
    if not np.isfinite(style_scale) or style_scale <= 0:
        raise ValueError(f"style_scale must be a finite number > 0, got {style_scale}")
    if not isinstance(disc_frames, int) or disc_frames < 2:
        raise ValueError(f"disc_frames must be an integer >= 2 (a transition), got {disc_frames!r}")
    if not isinstance(bc_epochs, int) or bc_epochs < 0:
        raise ValueError(f"bc_epochs must be an integer >= 0, got {bc_epochs!r}")
    if not np.isfinite(air_time_reward) or air_time_reward < 0 or (air_time_reward > 0 and task_reward == 0):
        raise ValueError(f"air_time_reward must be >= 0 and needs task_reward > 0, got {air_time_reward}")
    if not np.isfinite(task_reward) or task_reward < 0:
        raise ValueError(f"task_reward must be a finite number >= 0, got {task_reward}")


def _env_options(
    tracking: bool, dataset, disc_parts: str, task_reward: float, air_time_reward: float
) -> dict:
    """The A1's options: tracking the expert's gait cycles, or the demonstrations' start states with
    the discriminator's group "disc" (in ``info["obs_disc"]``) and the optional task rewards."""
    if tracking:
        return {"reference": dataset}
    parts = tuple(p.strip() for p in disc_parts.split(",")) if disc_parts else DEFAULT_PARTS
    options = {"dataset": dataset, "observation_groups": {"disc": parts}}
    if task_reward > 0:
        options["reward"] = {"velocity_tracking_sharp": 1.0}
        if air_time_reward > 0:
            options["reward"]["feet_air_time"] = (float(air_time_reward), {"threshold": AIR_TIME_THRESHOLD})
    return options


def _style_reward(
    pairs: np.ndarray,
    algorithm: str,
    disc_config: DiscriminatorConfig,
    n_frames: int,
    absorbing: bool,
    gamma: float,
    scale: float,
    seed: int,
) -> StyleReward:
    """The discriminator on K-frame windows of the group "disc", the expert's ``pairs`` its
    positives; with ``absorbing`` DAC's absorbing-state indicator joins every window."""
    if absorbing:
        pairs = with_indicator(pairs, n_frames)
    component = AdversarialComponent(pairs.shape[1], disc_config, ExpertSamples(pairs), ALGORITHMS[algorithm])
    if absorbing:
        return AbsorbingStyleReward(component, "disc", n_frames, gamma, "style", scale, seed=seed)
    return StyleReward(component, "disc", n_frames, "style", scale, seed=seed)


def expert_windows(env: BatchedLocoEnv, dataset, group: str, n_frames: int = 2) -> np.ndarray:
    """Windows of ``n_frames`` consecutive rows of ``group`` within each trajectory, oldest first
    ((s, s') for 2): the discriminator's positives (the dataset is at the env's control rate, or
    an error says so)."""
    if abs(dataset.dt - env.dt) > 1e-9:
        raise ValueError(
            f"the demonstrations are at dt = {dataset.dt} s, the env steps {env.dt} s; resample them"
        )
    rows = env.obs_from_state(
        dataset.qpos,
        dataset.qvel,
        dataset.goals,
        group=group,
        **({"contacts": dataset.contacts} if dataset.contacts is not None else {}),
    )
    windows = []
    for part in dataset.trajectory_slices():
        n = part.stop - part.start - n_frames + 1
        if n < 1:
            raise ValueError(
                f"a trajectory of {part.stop - part.start} rows is shorter than {n_frames} frames"
            )
        windows.append(
            np.concatenate([rows[part.start + k : part.start + k + n] for k in range(n_frames)], axis=1)
        )
    return np.concatenate(windows)


def warm_start(
    agent: BatchedPPO, env: BatchedLocoEnv, dataset, epochs: int, seed: int, run_dir: Path
) -> None:
    """Behaviour cloning of the demonstrations' (observation, action) rows; its errors in bc.json."""
    if dataset.actions is None:
        raise ValueError("bc_epochs needs demonstrations with actions; these have none")
    if dataset.action_mode != env.control.name:
        raise ValueError(
            f"the demonstrations hold {dataset.action_mode!r} actions, the env is controlled by "
            f"{env.control.name!r}; behaviour cloning needs the same"
        )
    observations = env.obs_from_state(dataset.qpos, dataset.qvel, dataset.goals)
    write_json(run_dir / "bc.json", clone_behaviour(agent, observations, dataset.actions, epochs, seed=seed))


def _log(row: dict) -> str:
    return (
        f"R {row['R']:.1f} (min {row['R_min']:.1f}), length {row['episode_length']:.0f}, "
        f"speed {row['forward_speed']:.2f} m/s, {row['touchdowns_per_s']:.1f} touchdowns/s, "
        f"{row['env_steps']} steps, {row['wall_time']:.0f} s"
    )


HYPER_PARAMETERS.expose(experiment)

if __name__ == "__main__":
    from mushroom_loco.experiments.common.command_line import run_experiment

    run_experiment(experiment)

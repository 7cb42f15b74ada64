"""The APEX study (seed 000): multi-critic PPO with a decaying action prior on the Go2, against
motion imitation (same rewards and critics, no prior), the single-critic ablation (appendix
A.6), and the adversarial baselines on the same clips, DR and task/regularization rewards: AMP
(least squares; MimicKit's BCE form) and ADD (MimicKit's tracking form: reference − agent
differences, the next reference frames observed, pose-error termination), plus a DeepMimic-style
tracking baseline (exp-of-error rewards); one experiment function for experiment_launcher.

    python -m mushroom_loco.experiments.apex --env_name UnitreeGo2.trot --method apex --seed 0

Every epoch trains ``n_iterations_per_epoch`` PPO iterations of ``n_envs`` × ``n_steps_per_env``
samples, then evaluates the deterministic policy with the prior off (``TrackingEvaluator``: Table
2's velocity and height RMS errors, episode length, imitation terms). Files as every
``ExperimentRunner`` run (``agent_*.pt`` load with ``BatchedPPO.load``, weights_only).
"""

import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import torch

from mushroom_loco.algorithms.action_prior import ActionPriorSchedule
from mushroom_loco.algorithms.adversarial import (
    AdversarialComponent,
    DiscriminatorConfig,
    MotionLibrarySamples,
    ZeroSamples,
    preset_with_changes,
)
from mushroom_loco.algorithms.adversarial.batched import StateFeatures, StyleReward
from mushroom_loco.algorithms.on_policy_runner import OnPolicyRunner
from mushroom_loco.algorithms.ppo import BatchedPPO, PPOConfig
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.mdp.randomization import APEX_RANDOMIZATION
from mushroom_loco.evaluation.tracking import TrackingEvaluator
from mushroom_loco.experiments.common.options import HyperParameters
from mushroom_loco.experiments.common.runner import ExperimentRunner, check_counts
from mushroom_loco.registry import Registry


@dataclass(frozen=True)
class Method:
    """What distinguishes APEX from its baselines: the action prior, the number of critics, and
    where the imitation reward comes from (the env's terms, or a discriminator ``adversarial`` on
    the observation group ``features``, K = ``n_frames`` frames per sample); ``tracking`` turns on
    the env's reference tracking (future frames observed, pose-error termination)."""

    prior: bool
    multi_critic: bool
    adversarial: str | None = None  # a preset of adversarial.PRESETS
    features: str = "disc"
    n_frames: int = 2
    tracking: bool = False
    reward_weights: str | None = None  # overrides the experiment's reward_weights


METHODS: Registry[Method] = Registry("APEX method")
METHODS.register("apex", Method(prior=True, multi_critic=True))
METHODS.register("motion_imitation", Method(prior=False, multi_critic=True))
METHODS.register("single_critic", Method(prior=True, multi_critic=False))
METHODS.register("amp", Method(prior=False, multi_critic=True, adversarial="AMP"))
METHODS.register("amp_bce", Method(prior=False, multi_critic=True, adversarial="AMP_BCE"))
METHODS.register(
    "add",
    Method(
        prior=False, multi_critic=True, adversarial="ADD", features="disc_diff", n_frames=1, tracking=True
    ),
)
METHODS.register(
    "deepmimic", Method(prior=False, multi_critic=True, tracking=True, reward_weights="deepmimic")
)
REWARD_GROUPS = ("task", "imitation")
STYLE_GROUPS = ("task", "style")  # the style reward in the imitation group's place
BEST_METRICS = {"vel_rms": "min", "height_rms": "min", "episode_length": "max"}
# n_epochs is not among them: the prior schedule is defined on the fraction of the whole run
RESUMABLE_KEYS = ("checkpoint_every", "torch_threads", "results_dir")

HYPER_PARAMETERS = HyperParameters(
    {"ppo_": PPOConfig(reward_group_weights=(0.5, 0.5)), "disc_": DiscriminatorConfig()}
)


def method_env_options(method: Method) -> dict:
    """The Go2 options a method needs beyond the study's: reference tracking (ADD, DeepMimic) and
    AMP's discriminator features (policies of these methods only run in such an env)."""
    options = {}
    if method.tracking:
        options["tracking"] = True
    if method.adversarial is not None and method.features == "disc":
        options["discriminator_features"] = True
    return options


def discriminator_config(method: Method, hyper: dict) -> DiscriminatorConfig | None:
    """The method's preset with the ``disc_`` options that differ from their defaults applied."""
    if method.adversarial is None:
        return None
    return preset_with_changes(method.adversarial, HYPER_PARAMETERS.config("disc_", hyper))


def reference_library(core):
    """A ``MotionLibrary`` of the env's reference clip(s), clamped at their ends (the clips are
    not cyclic; see ``datasets.MotionLibrary``)."""
    from mushroom_loco.datasets import MotionLibrary

    hooks = [h for h in core.hooks if hasattr(h, "clips") or hasattr(h, "clip")]
    if not hooks:
        raise ValueError("an adversarial method needs an env with a reference clip (a Go2 reference task)")
    clips = getattr(hooks[0], "clips", None) or (hooks[0].clip,)
    return MotionLibrary(list(clips), loop=False)


def style_reward(method: Method, config: DiscriminatorConfig, env, seed: int) -> StyleReward:
    """The discriminator of an adversarial method on a batched env: AMP's positives are K-frame
    windows of the reference clips' features by the env's own terms, ADD's the zero difference."""
    size = env.observations[method.features].dim * method.n_frames
    if method.features == "disc_diff":
        positives = ZeroSamples(size)
    else:
        positives = MotionLibrarySamples(
            reference_library(env.core), StateFeatures(env.core, method.features), method.n_frames
        )
    component = AdversarialComponent(size, config, positives)
    # per second like every Go2 reward (APEX's weights are × dt)
    return StyleReward(component, method.features, method.n_frames, "style", env.core.dt, seed=seed)


class OnPolicyTrainer:
    """An ``ExperimentRunner`` trainer around ``OnPolicyRunner``: epochs of PPO iterations, each
    summarized as the mean of its iterations' logs, and an evaluation callable."""

    agent_suffix = ".pt"

    def __init__(self, runner: OnPolicyRunner, evaluator, n_iterations: int) -> None:
        self.runner, self.evaluator, self.n_iterations = runner, evaluator, n_iterations

    def train_epoch(self) -> dict:
        start = time.perf_counter()
        logs = self.runner.learn(self.n_iterations)
        elapsed = time.perf_counter() - start
        n_samples = self.n_iterations * self.runner.n_steps * self.runner.n_worlds
        skip = ("iteration", "global_step", "n_episodes", "steps_per_s")
        keys = [k for k in dict.fromkeys(k for log in logs for k in log) if k not in skip]
        row = {"env_steps": n_samples, "iteration": logs[-1]["iteration"]}
        # a discriminator trained every k-th iteration logs its keys only then
        row.update({key: float(np.mean([log[key] for log in logs if key in log])) for key in keys})
        row["action_prior_weight"] = logs[-1]["action_prior_weight"]
        n_episodes = sum(log["n_episodes"] for log in logs)
        row["train_episode_length"] = n_samples / max(n_episodes, 1)  # mean length of the episodes that ended
        row["train_steps_per_s"] = n_samples / elapsed
        row.update(_episode_reward_sums(self.runner.env.core))
        return row

    def evaluate(self) -> dict:
        return self.evaluator(self.runner.agent)

    def checkpoint_summary(self) -> dict:
        return {"training_progress": self.runner.env.core.progress.state_dict()}

    def save_agent(self, path: Path) -> None:
        """The policy (``BatchedPPO.load``), and beside it the discriminator of an adversarial
        method (``<name>_discriminator.pt``, a state dict without the replay buffer, which only
        ``resume.pkl`` keeps: AMP's 1 M samples would make every checkpoint ~350 MB)."""
        self.runner.agent.save(path)
        if self.runner.style is not None:
            from mushroom_loco.utils.files import atomic_path

            with atomic_path(path.with_name(f"{path.stem}_discriminator.pt")) as tmp:
                torch.save(self.runner.style.component.state_dict(with_replay=False), tmp)


def _episode_reward_sums(core) -> dict[str, float]:
    """Mean weighted per-term sums of the training episodes that ended since the last call."""
    episodes = list(core.finished_episodes)
    core.finished_episodes.clear()
    return {
        f"episode_reward_{name}": float(np.mean([e[name] for e in episodes])) if episodes else float("nan")
        for name in core.reward.weights
    }


def experiment(
    env_name: str = "UnitreeGo2.trot",
    method: str = "apex",
    prior_kind: str = "exponential",
    n_epochs: int = 50,
    n_iterations_per_epoch: int = 10,
    n_envs: int = 32,
    n_steps_per_env: int = 64,
    n_eval_envs: int = 16,
    n_eval_steps: int = 500,
    reward_weights: str = "paper",
    randomization: bool = True,
    pushes: bool = True,
    eval_pushes: bool = False,
    pd_law: str = "python",
    physics_threads: int = 1,
    checkpoint_every: int = 5,
    best_metric: str = "vel_rms",
    torch_threads: int = 1,
    seed: int = 0,
    results_dir: str = "./logs",
    **options,
) -> dict:
    """One APEX-study run; returns the last epoch's metrics. Already ``done`` runs return at once.

    Args:
        env_name: a Go2 task with a reference (UnitreeGo2.trot | pace | pronk | canter | multi | gaits);
        method: apex | motion_imitation | single_critic | amp | amp_bce | add | deepmimic (``METHODS``);
        prior_kind: exponential | cosine | discrete (``ActionPriorSchedule``, on the fraction of this
            run's iterations);
        n_epochs: epochs of the run (each: PPO iterations, an evaluation, a metrics.csv row);
        n_iterations_per_epoch: PPO iterations per epoch;
        n_envs: training worlds;
        n_steps_per_env: rollout steps per world and iteration (samples: n_envs × n_steps_per_env);
        n_eval_envs: worlds of the evaluation (the prior off);
        n_eval_steps: control steps of each evaluation;
        reward_weights: paper | code;
        randomization: APEX's domain randomization in training (and evaluation);
        pushes: APEX's pushes in training;
        eval_pushes: pushes while evaluating (off: Table 2 measures tracking, not recovery);
        pd_law: python | actuator, where the PD + prior law runs (``UnitreeGo2``);
        physics_threads: threads stepping each batched env's physics;
        checkpoint_every: epochs between checkpoints (agent_epoch_<E>.pt and the resume point);
        best_metric: vel_rms | height_rms | episode_length picks ``agent_best.pt``;
        torch_threads: torch's intra-op threads;
        seed: seed of torch, numpy and the worlds' generators; the run writes <results_dir>/<seed>/;
        results_dir: folder of the runs, one subfolder per seed;
        options: PPO hyper-parameters ``ppo_<field>`` of ``PPOConfig`` (APEX Table 3 by default; the
            critics' weights 0.5, 0.5, or 1 for single_critic), the adversarial methods'
            ``disc_<field>`` of ``DiscriminatorConfig`` (left at their defaults: the method's preset)
            and labels (recorded only).
    """
    arguments = {k: v for k, v in locals().items() if k != "options"}
    hyper, labels = HYPER_PARAMETERS.split(options)
    chosen = METHODS.get(method)
    if best_metric not in BEST_METRICS:
        raise ValueError(f"unknown best_metric {best_metric!r}; expected one of {list(BEST_METRICS)}")
    check_counts(
        n_iterations_per_epoch=n_iterations_per_epoch,
        n_envs=n_envs,
        n_steps_per_env=n_steps_per_env,
        n_eval_envs=n_eval_envs,
        n_eval_steps=n_eval_steps,
        physics_threads=physics_threads,
    )
    config = HYPER_PARAMETERS.config("ppo_", hyper)
    if not chosen.multi_critic and "ppo_reward_group_weights" not in options:
        config = replace(config, reward_group_weights=(1.0,))
    disc_config = discriminator_config(chosen, hyper)
    schedule = ActionPriorSchedule(prior_kind, total_iterations=max(n_epochs, 1) * n_iterations_per_epoch)
    runner_files = ExperimentRunner(
        Path(results_dir) / str(seed),
        {
            **arguments,
            **hyper,
            "labels": labels,
            **({"discriminator": disc_config.to_dict()} if disc_config else {}),
        },
        n_epochs,
        checkpoint_every,
        best_metric,
        BEST_METRICS[best_metric],
        RESUMABLE_KEYS,
    )
    if runner_files.done:
        return runner_files.finished()
    trainer = runner_files.begin(seed, torch_threads)
    if trainer is None:
        env_kwargs = dict(
            reward_weights=chosen.reward_weights or reward_weights,
            randomization=APEX_RANDOMIZATION if randomization else None,
            pd_law=pd_law,
        )
        env_kwargs.update(method_env_options(chosen))
        env = BatchedLocoEnv(
            env_name, n_envs, seed=seed, n_threads=physics_threads, pushes=pushes, **env_kwargs
        )
        eval_env = BatchedLocoEnv(
            env_name,
            n_eval_envs,
            seed=seed + 100_000,
            n_threads=physics_threads,
            pushes=eval_pushes,
            **env_kwargs,
        )
        critic_dim = env.observations["critic"].dim
        agent = BatchedPPO(env.info, config, critic_obs_dim=critic_dim, seed=seed)
        style = style_reward(chosen, disc_config, env, seed) if disc_config else None
        groups = (STYLE_GROUPS if style else REWARD_GROUPS) if chosen.multi_critic else None
        runner = OnPolicyRunner(
            env,
            agent,
            n_steps_per_env,
            reward_groups=groups,
            prior_schedule=schedule if chosen.prior else None,
            style=style,
        )
        trainer = OnPolicyTrainer(runner, TrackingEvaluator(eval_env, n_eval_steps), n_iterations_per_epoch)
    return runner_files.run(trainer, log=_log)


def _log(row: dict) -> str:
    return (
        f"vel RMS {row['vel_rms']:.3f}, height RMS {row['height_rms']:.3f}, "
        f"length {row['episode_length']:.0f}, "
        f"w {row['action_prior_weight']:.2f}, {row['env_steps']} steps, {row['wall_time']:.0f} s"
    )


HYPER_PARAMETERS.expose(experiment)

if __name__ == "__main__":
    # experiment_launcher's run_experiment, with a help line per option in --help
    from mushroom_loco.experiments.common.command_line import run_experiment

    run_experiment(experiment)

"""The MAP study: AMP and ADD on the G1 walking in the box-carrying pose under wrist
forces with a curriculum, and ADD on a steering task; one experiment function for
experiment_launcher.

    python -m mushroom_loco.experiments.map_g1 --env_name UnitreeG1.walk --method add --forces multi

Every epoch trains ``n_iterations_per_epoch`` PPO iterations of ``n_envs`` × ``n_steps_per_env``
samples (the style reward, or for steering r_task + w_style·r_style), then evaluates the
deterministic policy without forces (``MapEvaluator``: episode length, body-position, pose, root
and end-effector errors). When the run is done it is evaluated once more under the test forces of
``TEST_FORCES`` (constant and random, none of them a training configuration) into
``test_forces.json``. Files as every ``ExperimentRunner`` run.
"""

import inspect
import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from mushroom_loco.algorithms.adversarial import DiscriminatorConfig
from mushroom_loco.algorithms.on_policy_runner import OnPolicyRunner
from mushroom_loco.algorithms.ppo import BatchedPPO, PPOConfig
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.evaluation.map_metrics import MapEvaluator
from mushroom_loco.experiments.common.options import HyperParameters
from mushroom_loco.experiments.common.runner import check_counts
from mushroom_loco.experiments.common.study import physics_options, run_study, train_eval_envs
from mushroom_loco.experiments.common.style import Method, discriminator_config, style_reward
from mushroom_loco.experiments.common.trainers import OnPolicyTrainer
from mushroom_loco.registry import Registry
from mushroom_loco.utils.files import atomic_path

METHODS: Registry[Method] = Registry("MAP method")
METHODS.register("amp", Method(prior=False, multi_critic=False, adversarial="MAP_AMP"))
METHODS.register(
    "add",
    Method(
        prior=False, multi_critic=False, adversarial="ADD", features="disc_diff", n_frames=1, tracking=True
    ),
)
# DeepMimic's tracking policy: the env's imitation reward, no discriminator; it tests whether a clip can
# be walked at all before the adversarial runs are spent on it (issue 29)
METHODS.register(
    "deepmimic", Method(prior=False, multi_critic=False, tracking=True, reward_weights="deepmimic")
)
BEST_METRICS = {"episode_length": "max", "body_pos_error": "min", "pose_error": "min"}
# nothing in a MAP run depends on its total length (the force curriculum counts iterations): a run
# may be extended by rerunning it with more epochs (delete its "done" file first)
RESUMABLE_KEYS = ("n_epochs", "checkpoint_every", "torch_threads", "results_dir")
# MAP section 4: [1024, 512] ReLU networks, lr 1e-4, γ 0.99, λ 0.95, clip 0.2, 5 epochs. The lr schedule
# is ours (docs/results/map_g1, "Which learning rate"): rsl_rl's KL-adaptive rule from 1e-4 with its
# desired KL 0.01 sinks to the 1e-5 floor in the first epoch (29-D actions: KL ≈ 0.015 even there);
# a desired KL of 0.05 with a 1e-4 floor, from 3e-4, holds the lr at 1.1-2.2e-4 and learns as a fixed 3e-4
MAP_PPO = PPOConfig(
    lr=3e-4,
    desired_kl=0.05,
    min_lr=1e-4,
    actor_hidden=(1024, 512),
    critic_hidden=(1024, 512),
    activation="relu",
    init_std=0.5,
    reward_group_weights=(1.0,),
)
HYPER_PARAMETERS = HyperParameters({"ppo_": MAP_PPO, "disc_": DiscriminatorConfig()})
# Test forces of the final evaluation (N, world frame, on each wrist): none of MAP's training ones
TEST_FORCES = {
    "0N": None,
    "down20": ("constant", (0.0, 0.0, -20.0)),
    "down50": ("constant", (0.0, 0.0, -50.0)),
    "push15_15_40": ("constant", (15.0, 15.0, -40.0)),
    "random20": ("random", (20.0, 20.0, 20.0)),
}


class MapTrainer(OnPolicyTrainer):
    """``OnPolicyTrainer`` whose rows also record the wrist-force scale the curriculum has reached."""

    def train_epoch(self) -> dict:
        row = super().train_epoch()
        forces = getattr(self.runner.env, "wrist_forces", None)
        if forces is not None:
            scale = np.abs(forces.current_scale(self.runner.env.core)).max(axis=0)
            row.update({f"force_scale_{axis}": float(v) for axis, v in zip("xyz", scale)})
        return row


def env_options(method: Method, forces: str, force_mode: str, curriculum) -> dict:
    """What a method's G1 env needs: ADD's tracking, and the training wrist forces."""
    options = {"tracking": True} if method.tracking else {}
    if method.reward_weights is not None:
        options["reward_weights"] = method.reward_weights
    if forces != "none":
        options.update(forces=forces, force_mode=force_mode, force_curriculum=curriculum)
    return options


def evaluation_env_options(config: dict) -> dict:
    """A MAP-study run's env from its config.json: its method's tracking, its reference clip, and its
    training wrist forces at full strength (the curriculum's end: what the policy was trained for)."""
    method = METHODS.get(config.get("method", "add"))
    options = env_options(method, config.get("forces", "none"), config.get("force_mode", "constant"), None)
    if config.get("clip"):
        options["clip"] = config["clip"]
    return options


def force_hook_of(condition):
    """The wrist-force hook of a test condition (None: no force); full force from the start."""
    if condition is None:
        return None
    from mushroom_loco.environments.tasks.wrist_forces import WristForces

    mode, vector = condition
    return WristForces(vector, mode=mode, curriculum=None)


def evaluate_conditions(
    agent, env_name: str, env_kwargs: dict, n_envs: int, n_steps: int, seed: int, physics_threads: int = 1
) -> dict:
    """``MapEvaluator`` metrics of ``agent`` under every ``TEST_FORCES`` condition, same seed each."""
    results = {}
    for name, condition in TEST_FORCES.items():
        kwargs = {k: v for k, v in env_kwargs.items() if not k.startswith("force")}
        hook = force_hook_of(condition)
        if hook is not None:
            kwargs["forces"] = hook
        env = BatchedLocoEnv(env_name, n_envs, seed=seed, n_threads=physics_threads, **kwargs)
        results[name] = MapEvaluator(env, n_steps)(agent)
        env.close()
    return results


def experiment(
    env_name: str = "UnitreeG1.walk",
    method: str = "add",
    clip: str = "",
    forces: str = "none",
    force_mode: str = "constant",
    force_start: int = 3000,
    force_ramp: int = 6000,
    style_weight: float = 1.0,
    n_epochs: int = 20,
    n_iterations_per_epoch: int = 10,
    n_envs: int = 64,
    n_steps_per_env: int = 32,
    n_eval_envs: int = 16,
    n_eval_steps: int = 300,
    physics_threads: int = 1,
    backend: str = "mujoco",
    device: str = "",
    checkpoint_every: int = 5,
    best_metric: str = "episode_length",
    torch_threads: int = 1,
    seed: int = 0,
    results_dir: str = "./logs",
    **options,
) -> dict:
    """One MAP-study run; returns the last epoch's metrics. Already ``done`` runs return at once.

    Args:
        env_name: UnitreeG1.walk | walk_swing | steering;
        method: amp | add | deepmimic (``METHODS``; deepmimic: a tracking policy on DeepMimic's reward);
        clip: the reference instead of the task's: a clip name of ``robots.g1.reference`` or a G1
            dataset ``.npz`` (e.g. an imported LAFAN1 walk); "" keeps the task's;
        forces: none | down30 | down100 | multi (``wrist_forces.CONFIGURATIONS``: 30 N down, 100 N
            down, [10, 10, 30] N) in training;
        force_mode: constant (per episode, MAP section 4) | random (eq. 4-5);
        force_start: iteration where the curriculum's ramp starts (MAP: 3000);
        force_ramp: iterations of the ramp to full force (MAP: 6000);
        style_weight: w_style of the steering task's r = r_task + w_style·r_style (its critic weight);
        n_epochs: epochs of the run (each: PPO iterations, an evaluation, a metrics.csv row);
        n_iterations_per_epoch: PPO iterations per epoch;
        n_envs: training worlds;
        n_steps_per_env: rollout steps per world and iteration (MAP: 32);
        n_eval_envs: worlds of each evaluation;
        n_eval_steps: control steps of each evaluation (300: 10 s);
        physics_threads: threads stepping each batched env's physics;
        backend: mujoco | warp, the physics of the training and evaluation envs (warp: MuJoCo Warp);
        device: the warp backend's device (cuda, cpu; empty: CUDA if there is one);
        checkpoint_every: epochs between checkpoints;
        best_metric: episode_length | body_pos_error | pose_error picks ``agent_best.pt``;
        torch_threads: torch's intra-op threads;
        seed: seed of torch, numpy and the worlds' generators; the run writes <results_dir>/<seed>/;
        results_dir: folder of the runs, one subfolder per seed;
        options: ``ppo_<field>`` of ``PPOConfig`` (MAP's by default), ``disc_<field>`` of
            ``DiscriminatorConfig`` (left at their defaults: the method's preset) and labels.
    """
    arguments = {k: v for k, v in locals().items() if k != "options"}
    physics = physics_options(arguments)
    hyper, labels = HYPER_PARAMETERS.split(options, known=inspect.signature(experiment).parameters)
    chosen = METHODS.get(method)
    check_counts(
        n_iterations_per_epoch=n_iterations_per_epoch,
        n_envs=n_envs,
        n_steps_per_env=n_steps_per_env,
        n_eval_envs=n_eval_envs,
        n_eval_steps=n_eval_steps,
        physics_threads=physics_threads,
    )
    steering = env_name.endswith(".steering")
    config = HYPER_PARAMETERS.config("ppo_", hyper)
    if steering and config.reward_group_weights == MAP_PPO.reward_group_weights:  # left at its default
        config = replace(config, reward_group_weights=(1.0, float(style_weight)))
    disc_config = discriminator_config(chosen, HYPER_PARAMETERS.config("disc_", hyper))
    env_kwargs = env_options(chosen, forces, force_mode, (force_start, force_ramp))
    if clip:
        env_kwargs["clip"] = clip
    shared = {k: v for k, v in env_kwargs.items() if not k.startswith("force")}
    training_forces = {k: v for k, v in env_kwargs.items() if k.startswith("force")}

    def build(run_dir: Path) -> MapTrainer:
        env, eval_env = train_eval_envs(
            env_name,
            n_envs,
            n_eval_envs,
            seed,
            physics_threads,
            train_options=training_forces,
            **shared,
            **physics,
        )
        agent = BatchedPPO(env.info, config, critic_obs_dim=env.observations["critic"].dim, seed=seed)
        # per control step: MAP's rewards are not per second
        if disc_config is None:  # DeepMimic: the env's imitation group is the whole reward
            style, groups = None, ("imitation",)
        else:
            style = style_reward(chosen, disc_config, env, seed, weight=1.0)
            groups = ("task", "style") if steering else ("style",)
        runner = OnPolicyRunner(env, agent, n_steps_per_env, reward_groups=groups, style=style)
        return MapTrainer(runner, MapEvaluator(eval_env, n_eval_steps), n_iterations_per_epoch)

    record = {**hyper, "labels": labels, "discriminator": disc_config and disc_config.to_dict()}
    result = run_study(arguments, record, BEST_METRICS, build, log=_log, resumable_keys=RESUMABLE_KEYS)
    run_dir = Path(results_dir) / str(seed)
    _test_forces(run_dir, env_name, env_kwargs, n_eval_envs, n_eval_steps, seed, physics_threads)
    return result


def _test_forces(run_dir: Path, env_name, env_kwargs, n_envs, n_steps, seed, physics_threads) -> None:
    """The best agent under ``TEST_FORCES`` into test_forces.json (once per best agent)."""
    out = run_dir / "test_forces.json"
    best = run_dir / "agent_best.pt"
    if not best.exists() or (out.exists() and out.stat().st_mtime >= best.stat().st_mtime):
        return  # none yet, or done for this best agent (an extended run may have found a new one)
    agent = BatchedPPO.load(best)
    seed = seed + 200_000  # fresh worlds, not the training or per-epoch evaluation ones
    results = evaluate_conditions(agent, env_name, env_kwargs, n_envs, n_steps, seed, physics_threads)
    with atomic_path(out) as tmp:
        Path(tmp).write_text(json.dumps(results, indent=1))


def _reward_of(row: dict) -> str:
    if "style_reward" in row:
        return f"style {row['style_reward']:.3f}"
    return f"imitation {row.get('mean_reward_imitation', float('nan')):.3f}"


def _log(row: dict) -> str:
    return (
        f"length {row['episode_length']:.2f} s, body err {row['body_pos_error']:.3f} m, "
        f"pose err {row['pose_error']:.3f} rad, {_reward_of(row)}, "
        f"{row['env_steps']} steps, {row['wall_time']:.0f} s"
    )


HYPER_PARAMETERS.expose(experiment)

if __name__ == "__main__":
    from mushroom_loco.experiments.common.command_line import run_experiment

    run_experiment(experiment)

"""The APEX study: multi-critic PPO with a decaying action prior on the Go2, against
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

import inspect
from dataclasses import replace
from pathlib import Path

from mushroom_loco.algorithms.action_prior import ActionPriorSchedule
from mushroom_loco.algorithms.adversarial import DiscriminatorConfig
from mushroom_loco.algorithms.on_policy_runner import OnPolicyRunner
from mushroom_loco.algorithms.ppo import BatchedPPO, PPOConfig
from mushroom_loco.environments.mdp.perturbations import APEX_CODE_PUSH, VelocityPush
from mushroom_loco.environments.mdp.randomization import APEX_CODE_RANDOMIZATION, APEX_RANDOMIZATION
from mushroom_loco.environments.tasks.unitree_go2 import TERRAIN_READINGS
from mushroom_loco.evaluation.tracking import TrackingEvaluator
from mushroom_loco.experiments.common.options import HyperParameters
from mushroom_loco.experiments.common.runner import check_counts
from mushroom_loco.experiments.common.study import physics_options, run_study, train_eval_envs
from mushroom_loco.experiments.common.style import Method, reference_library, style_reward
from mushroom_loco.experiments.common.style import discriminator_config as method_discriminator
from mushroom_loco.experiments.common.trainers import OnPolicyTrainer
from mushroom_loco.registry import Registry

__all__ = [
    "MDP_READINGS",
    "METHODS",
    "HYPER_PARAMETERS",
    "Method",
    "OnPolicyTrainer",
    "discriminator_config",
    "evaluation_env_options",
    "experiment",
    "method_env_options",
    "reference_library",
    "style_reward",
]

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
# How the Go2's MDP reads the APEX authors' code (docs/apex_mdp.md). "authors": episodes start at
# frame 0 from the default pose, the single-gait actor does not observe the phase, the prior is
# undamped, imitation rewards compare with the prior's frame, and the evaluation adds Table 2's
# forward-only error after 100 start-up steps. "v1": our first reading (RSI with the clip's
# state, phase observed, damped prior, next-frame rewards), what docs/results/apex_go2 ran.
MDP_READINGS: Registry[dict] = Registry("APEX MDP reading")
MDP_READINGS.register(
    "authors",
    {"reference_state_init": False, "policy_phase": False, "prior_damping": False, "reward_frame": "prior"},
)
# "authors_phase": the authors' reading except that the single-gait actor observes the clip's phase
# (a deliberate deviation, as "v1" had it): at CPU budgets the prior fades within ~3 M samples, and
# an actor blind to the phase has to keep the clip's time in its own gait to be paid by imitation
MDP_READINGS.register("authors_phase", {**MDP_READINGS.get("authors"), "policy_phase": True})
MDP_READINGS.register("v1", {})
AUTHORS_SKIPPED_EVAL_STEPS = 100
DR_READINGS = ("paper", "code")  # domain randomization and pushes: Table 5, or the authors' go2_config.py
REWARD_GROUPS = ("task", "imitation")
STYLE_GROUPS = ("task", "style")  # the style reward in the imitation group's place
BEST_METRICS = {"vel_rms": "min", "vel_x_rms": "min", "height_rms": "min", "episode_length": "max"}
# n_epochs is not among them: the prior schedule is defined on the fraction of the whole run
RESUMABLE_KEYS = ("checkpoint_every", "torch_threads", "results_dir")

MULTI_CRITIC_WEIGHTS = (0.5, 0.5)  # APEX's two critics (task, imitation) weighted equally
HYPER_PARAMETERS = HyperParameters(
    {"ppo_": PPOConfig(reward_group_weights=MULTI_CRITIC_WEIGHTS), "disc_": DiscriminatorConfig()}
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
    return method_discriminator(method, HYPER_PARAMETERS.config("disc_", hyper))


def evaluation_env_options(config: dict) -> dict:
    """The env options of an APEX run's evaluation env, from its config.json: the same PD law and
    domain randomization as in training, pushes only if it evaluated with them, and the method's
    tracking / discriminator-feature options (what play, the zoo and export rebuild)."""
    options = dict(MDP_READINGS.get(config.get("mdp", "v1")))  # runs of before the option: v1
    if "pd_law" in config:
        options["pd_law"] = config["pd_law"]
    if config.get("randomization") is False:
        options["randomization"] = None
    elif config.get("dr_reading") == "code":
        options["randomization"] = APEX_CODE_RANDOMIZATION
    if "eval_pushes" in config:
        options["pushes"] = bool(config["eval_pushes"])
    options.update(terrain_evaluation(config.get("terrain", "")))
    if config.get("terrain") and config.get("terrain_reading") == "authors":
        options["terrain_reading"] = "authors"
    if config.get("sampled_commands"):
        options["sampled_commands"] = True
    if "method" in config:
        method = METHODS.get(config["method"])
        options.update(method_env_options(method))
        if method.reward_weights:
            options["reward_weights"] = method.reward_weights
    return options


def terrain_evaluation(terrain: str) -> dict:
    """The evaluation env's terrain options of a run's ``terrain``: the same grid, tiles fixed."""
    return {"terrain": terrain, "terrain_curriculum": False} if terrain else {}


def experiment(
    env_name: str = "UnitreeGo2.trot",
    method: str = "apex",
    mdp: str = "authors",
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
    dr_reading: str = "paper",
    eval_pushes: bool = False,
    pd_law: str = "python",
    terrain: str = "",
    terrain_reading: str = "authors",
    sampled_commands: bool = False,
    init_policy: str = "",
    physics_threads: int = 1,
    backend: str = "mujoco",
    device: str = "",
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
        mdp: authors | authors_phase | v1, how the env reads the authors' code (``MDP_READINGS``;
            authors_phase: the single-gait actor also observes the phase; v1: the first
            reading, which docs/results/apex_go2 ran; runs of before the option resume with v1);
        prior_kind: exponential | cosine | discrete (``ActionPriorSchedule``, on the fraction of this
            run's iterations);
        n_epochs: epochs of the run (each: PPO iterations, an evaluation, a metrics.csv row);
        n_iterations_per_epoch: PPO iterations per epoch;
        n_envs: training worlds;
        n_steps_per_env: rollout steps per world and iteration (samples: n_envs × n_steps_per_env);
        n_eval_envs: worlds of the evaluation (the prior off);
        n_eval_steps: control steps of each evaluation;
        reward_weights: paper | paper_contacts (Table 4 and the clip's footfalls paid) | code;
        randomization: APEX's domain randomization in training (and evaluation);
        pushes: APEX's pushes in training;
        dr_reading: paper | code, which domain randomization and pushes (``DR_READINGS``): paper,
            Table 5 (CoM offsets of ±20 cm in full, motor strength, ±2 m/s pushes added every 5 s);
            code, the authors' go2_config.py (``APEX_CODE_RANDOMIZATION``: the CoM range as the
            position of the added base mass, link masses, Kp/Kd factors; ``APEX_CODE_PUSH``: the
            velocity set to ±0.6 m/s every 4 s); recorded only for code (older runs resume as paper);
        eval_pushes: pushes while evaluating (off: Table 2 measures tracking, not recovery);
        pd_law: python | actuator, where the PD + prior law runs (``UnitreeGo2``);
        terrain: empty (flat ground) or a terrain preset (rough | slopes | stairs | mixed,
            ``TERRAIN_PRESETS``): training with the curriculum, evaluation on the same grid with the
            tiles fixed (every world from level 0);
        terrain_reading: authors | flat, the rewards and pushes on terrain (``TERRAIN_READINGS``):
            authors, the rough_terrain branch of their go2_config.py (no body-height penalty,
            stumble −0.2, ang_vel_xy −0.02 where the weights have it, legged_gym's curriculum,
            no pushes in training; ``UnitreeGo2``'s ``terrain_reading``);
            flat, the flat-ground rewards and pushes (the terrain runs of before the option, which
            resume with it);
        sampled_commands: commands drawn from the velocity ranges (vx 0.2-2 m/s, yaw ±1.5 rad/s,
            every 5 s) instead of the clip's, in training and evaluation (the multi-gait policy of
            Figure 14, swept by ``evaluation.multi_gait.velocity_sweep``);
        init_policy: empty, or an agent file (e.g. a flat-ground run's agent_best.pt) whose policy
            the run starts from (critics fresh; the policy observation must be the same size);
        physics_threads: threads stepping each batched env's physics;
        backend: mujoco | warp, the physics of the training and evaluation envs (warp: MuJoCo Warp);
        device: the warp backend's device (cuda, cpu; empty: CUDA if there is one);
        checkpoint_every: epochs between checkpoints (agent_epoch_<E>.pt and the resume point);
        best_metric: vel_rms | vel_x_rms (mdp authors) | height_rms | episode_length picks ``agent_best.pt``;
        torch_threads: torch's intra-op threads;
        seed: seed of torch, numpy and the worlds' generators; the run writes <results_dir>/<seed>/;
        results_dir: folder of the runs, one subfolder per seed;
        options: PPO hyper-parameters ``ppo_<field>`` of ``PPOConfig`` (APEX Table 3 by default; the
            critics' weights 0.5, 0.5, or 1 for single_critic), the adversarial methods'
            ``disc_<field>`` of ``DiscriminatorConfig`` (left at their defaults: the method's preset)
            and labels (recorded only).
    """
    arguments = {k: v for k, v in locals().items() if k != "options"}
    physics = physics_options(arguments)
    reading = MDP_READINGS.get(mdp)
    if mdp == "v1":  # not recorded: run folders of before the option hold this configuration
        arguments.pop("mdp")
    if terrain_reading not in TERRAIN_READINGS:
        raise ValueError(f"unknown terrain_reading {terrain_reading!r}; expected one of {TERRAIN_READINGS}")
    if dr_reading not in DR_READINGS:
        raise ValueError(f"unknown dr_reading {dr_reading!r}; expected one of {DR_READINGS}")
    if dr_reading == "paper":  # not recorded: the runs of before the option
        arguments.pop("dr_reading")
    rough_terrain = bool(terrain) and terrain_reading == "authors"
    if not terrain:  # flat ground: not recorded either
        arguments.pop("terrain")
    if not rough_terrain:  # flat ground, or terrain runs of before the option
        arguments.pop("terrain_reading")
    pushes = arguments["pushes"] = pushes and not rough_terrain  # the authors push on flat ground only
    if not sampled_commands:  # the clip's commands: not recorded either
        arguments.pop("sampled_commands")
    if not init_policy:
        arguments.pop("init_policy")
    elif not Path(init_policy).is_file():
        raise FileNotFoundError(f"init_policy {init_policy!r} is no agent file")
    authors_evaluation = mdp.startswith("authors")  # Table 2's forward-only error after the start-up
    if best_metric == "vel_x_rms" and not authors_evaluation:
        raise ValueError("best_metric='vel_x_rms' is measured by the authors' evaluation: pass mdp='authors'")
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
    config = HYPER_PARAMETERS.config("ppo_", hyper)
    if not chosen.multi_critic and config.reward_group_weights == MULTI_CRITIC_WEIGHTS:
        # the command line passes every hyper-parameter, so the default is recognised by value
        config = replace(config, reward_group_weights=(1.0,))
    disc_config = discriminator_config(chosen, hyper)
    schedule = ActionPriorSchedule(prior_kind, total_iterations=max(n_epochs, 1) * n_iterations_per_epoch)
    disc_record = {"discriminator": disc_config.to_dict()} if disc_config else {}
    env_options = dict(
        reward_weights=chosen.reward_weights or reward_weights,
        randomization=(APEX_CODE_RANDOMIZATION if dr_reading == "code" else APEX_RANDOMIZATION)
        if randomization
        else None,
        pd_law=pd_law,
        **reading,
        **method_env_options(chosen),
        **({"sampled_commands": True} if sampled_commands else {}),
        **({"terrain_reading": "authors"} if rough_terrain else {}),
    )
    skipped = min(AUTHORS_SKIPPED_EVAL_STEPS, n_eval_steps // 2) if authors_evaluation else 0

    def build(run_dir: Path) -> OnPolicyTrainer:
        env, eval_env = train_eval_envs(
            env_name,
            n_envs,
            n_eval_envs,
            seed,
            physics_threads,
            train_options={
                "pushes": VelocityPush(**APEX_CODE_PUSH) if pushes and dr_reading == "code" else pushes,
                **({"terrain": terrain} if terrain else {}),
            },
            eval_options={"pushes": eval_pushes, **terrain_evaluation(terrain)},
            **env_options,
            **physics,
        )
        agent = BatchedPPO(env.info, config, critic_obs_dim=env.observations["critic"].dim, seed=seed)
        if init_policy:
            agent.start_policy_from(init_policy)
        style = style_reward(chosen, disc_config, env, seed) if disc_config else None
        groups = (STYLE_GROUPS if style else REWARD_GROUPS) if chosen.multi_critic else None
        prior = schedule if chosen.prior else None
        runner = OnPolicyRunner(
            env, agent, n_steps_per_env, reward_groups=groups, prior_schedule=prior, style=style
        )
        evaluator = TrackingEvaluator(
            eval_env, n_eval_steps, forward_metric=authors_evaluation, skip_steps=skipped
        )
        return OnPolicyTrainer(runner, evaluator, n_iterations_per_epoch)

    record = {**hyper, "labels": labels, **disc_record}
    return run_study(arguments, record, BEST_METRICS, build, log=_log, resumable_keys=RESUMABLE_KEYS)


def _log(row: dict) -> str:
    forward = f", forward {row['vel_x_rms']:.3f}" if "vel_x_rms" in row else ""
    return (
        f"vel RMS {row['vel_rms']:.3f}{forward}, height RMS {row['height_rms']:.3f}, "
        f"length {row['episode_length']:.0f}, "
        f"w {row['action_prior_weight']:.2f}, {row['env_steps']} steps, {row['wall_time']:.0f} s"
    )


HYPER_PARAMETERS.expose(experiment)

if __name__ == "__main__":
    # experiment_launcher's run_experiment, with a help line per option in --help
    from mushroom_loco.experiments.common.command_line import run_experiment

    run_experiment(experiment)

"""The ``ExperimentRunner`` trainers the studies share: ``ImitationTrainer`` (mushroom-rl's ``Core``
or our ``VectorCore`` around an adversarial-imitation agent: the thesis study) and
``OnPolicyTrainer`` (``OnPolicyRunner`` epochs of PPO iterations: APEX, MAP and the fast thesis
configuration), with the per-episode reward sums every trainer logs."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import torch
from mushroom_rl.core import Core

from mushroom_loco.algorithms.on_policy_runner import OnPolicyRunner
from mushroom_loco.evaluation.metrics import episode_metrics
from mushroom_loco.utils.files import atomic_path

DISCRIMINATOR_KEYS = (
    "disc_loss",
    "disc_acc_expert",
    "disc_acc_policy",
    "disc_kl",
    "beta",
    "imitation_reward",
)


def episode_reward_sums(core) -> dict[str, float]:
    """Mean weighted per-term sums of the training episodes that ended since the last call (then
    forgotten); NaN for a term when no episode ended."""
    episodes = list(core.finished_episodes)
    core.finished_episodes.clear()
    return {
        f"episode_reward_{name}": float(np.mean([e[name] for e in episodes])) if episodes else float("nan")
        for name in core.reward.weights
    }


def expert_cadence(dataset) -> float | None:
    """Touchdowns per second per foot of the demonstrations (mean over feet), None without contacts."""
    if getattr(dataset, "contacts", None) is None:
        return None
    from mushroom_loco.evaluation.walking import gait_statistics

    return float(np.mean(gait_statistics(dataset)["touchdowns_per_s"]))


def discriminator_stats(fit_logs: list[dict]) -> dict[str, float]:
    """Means of the discriminator's fit statistics over ``fit_logs`` (NaN where none logged one)."""
    stats = {}
    for key in DISCRIMINATOR_KEYS:
        values = [log[key] for log in fit_logs if key in log]
        stats[key] = float(np.mean(values)) if values else float("nan")
    return stats


def check_imitation_counts(
    n_epochs: int,
    n_steps_per_epoch: int,
    n_steps_per_fit: int,
    n_eval_episodes: int,
    n_envs: int,
    checkpoint_every: int,
    expert_samples: int,
    expert_noise_seeds: int,
) -> None:
    """The counts of an ``ImitationTrainer`` experiment, before any work: all >= 1 and in range, and
    every epoch's steps in whole fits of whole batch steps (mushroom-rl's Core would drop a remainder)."""
    from mushroom_loco.algorithms.vector_core import check_step_counts
    from mushroom_loco.experiments.common.runner import check_counts

    check_counts(
        n_epochs=n_epochs,
        n_steps_per_epoch=n_steps_per_epoch,
        n_steps_per_fit=n_steps_per_fit,
        n_eval_episodes=n_eval_episodes,
        n_envs=n_envs,
        checkpoint_every=checkpoint_every,
        expert_samples=expert_samples,
        expert_noise_seeds=expert_noise_seeds,
    )
    check_step_counts(n_steps_per_epoch, n_steps_per_fit, n_envs, steps_name="n_steps_per_epoch")


def imitation_log_line(row: dict) -> str:
    """The console line of an ``ImitationTrainer`` epoch."""
    return (
        f"R {row['R_deterministic']:.1f} (stoch {row['R_stochastic']:.1f}), "
        f"length {row['length_deterministic']:.0f}, {row['env_steps']} steps, {row['wall_time']:.0f} s"
    )


class ImitationTrainer:
    """mushroom-rl's ``Core`` (one world) or our ``VectorCore`` learns for an epoch, then both
    policies (stochastic and deterministic) are evaluated with the thesis's metrics; the
    discriminator's statistics of the epoch's fits follow."""

    agent_suffix = ".msh"

    def __init__(
        self,
        agent,
        env,
        core,
        n_steps_per_epoch: int,
        n_steps_per_fit: int,
        n_eval_episodes: int,
        expert_touchdowns: float | None = None,
    ) -> None:
        self.agent, self.env, self.core = agent, env, core
        self.n_steps_per_epoch, self.n_steps_per_fit = n_steps_per_epoch, n_steps_per_fit
        self.n_eval_episodes = n_eval_episodes
        self.expert_touchdowns = expert_touchdowns  # the demonstrations' cadence: R_cadence
        self.env_steps = 0
        self._fits_before = 0

    def __getstate__(self) -> dict:
        """Everything but mushroom-rl's ``Core`` (it holds lambdas and no state across ``learn``
        calls: each starts new episodes), rebuilt on load around the same agent and env."""
        state = self.__dict__.copy()
        if isinstance(self.core, Core):
            state["core"] = ("Core", self.core.mdp)
        return state

    def __setstate__(self, state: dict) -> None:
        if isinstance(state["core"], tuple):
            state["core"] = Core(state["agent"], state["core"][1])
        self.__dict__.update(state)

    def train_epoch(self) -> dict:
        progress = self.env.core.progress
        self._fits_before = len(self.agent.fit_log)
        self.core.learn(n_steps=self.n_steps_per_epoch, n_steps_per_fit=self.n_steps_per_fit, quiet=True)
        self.env_steps += self.n_steps_per_epoch
        progress.global_step = self.env_steps  # Core (one world) does not count steps itself
        progress.iteration += len(self.agent.fit_log) - self._fits_before
        return {"env_steps": self.n_steps_per_epoch, **episode_reward_sums(self.env.core)}

    def evaluate(self) -> dict:
        row = {}
        self.env.core.record_feet = True  # the gait's numbers from the evaluation episodes
        try:
            for mode in ("stochastic", "deterministic"):
                self.agent.deterministic = mode == "deterministic"
                data, info = self.core.evaluate(
                    n_episodes=self.n_eval_episodes, quiet=True, get_env_info=True
                )
                metrics = episode_metrics(
                    data,
                    info,
                    self.env.info.gamma,
                    dt=self.env.core.dt,
                    expert_touchdowns=getattr(self, "expert_touchdowns", None),  # resumed older runs: none
                )
                row.update({f"{key}_{mode}": value for key, value in metrics.items()})
        finally:
            self.env.core.record_feet = False
        self.agent.deterministic = False
        self.env.core.finished_episodes.clear()  # evaluation episodes are not training episodes
        row.update(discriminator_stats(self.agent.fit_log[self._fits_before :]))
        return row

    def checkpoint_summary(self) -> dict:
        return {"training_progress": self.env.core.progress.state_dict()}

    def save_agent(self, path: Path) -> None:
        self.agent.save(path)


class OnPolicyTrainer:
    """Epochs of ``OnPolicyRunner`` PPO iterations, each row the mean of its iterations' logs, and
    an evaluation callable of the agent."""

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
        row.update(episode_reward_sums(self.runner.env.core))
        levels = self.runner.env.core.hook_state.get("terrain_levels")  # a terrain curriculum's rows
        if levels is not None:
            row["terrain_level_mean"] = float(np.mean(levels))
            row["terrain_level_max"] = int(np.max(levels))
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
            with atomic_path(path.with_name(f"{path.stem}_discriminator.pt")) as tmp:
                torch.save(self.runner.style.component.state_dict(with_replay=False), tmp)

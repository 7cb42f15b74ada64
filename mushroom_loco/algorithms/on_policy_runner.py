"""``OnPolicyRunner``: the rollout → update loop of ``BatchedPPO`` on a batched env (rsl_rl's
runner role; run folders, checkpoints and exact resume are ``experiments.common.runner``'s).

A rollout step is three lines: ``agent.act`` → ``env.step`` → ``agent.process_step``. Worlds
whose episode ended (absorbing or time-out) are reset with ``env.reset(mask)`` after the agent
has seen the step; a timed-out world bootstraps from the critic observation the step returned,
the true final state of its episode.
"""

from __future__ import annotations

import time

import numpy as np

from mushroom_loco.algorithms.action_prior import ActionPriorSchedule
from mushroom_loco.algorithms.ppo import BatchedPPO
from mushroom_loco.environments.core.batched import BatchedLocoEnv


class OnPolicyRunner:
    """Trains ``agent`` on ``env`` in rollouts of ``n_steps_per_env`` steps of all worlds.

    Args:
        env (BatchedLocoEnv): N worlds (or any object with its ``reset(mask) -> (obs, info)`` /
            ``step(actions)`` / ``set_training_progress`` API, ``n_worlds`` and ``info["timeout"]``;
            the critic observes ``info["obs_critic"]`` of both where there is one);
        agent (BatchedPPO): the learner; its storage is (re)built here for N worlds × T steps;
        n_steps_per_env (int): T, steps per world and rollout;
        reward_groups (tuple[str, ...], None): the env's reward groups, one per critic, read from
            ``info["reward_group_<g>"]``; None: the env's scalar reward as the one group;
        prior_schedule (ActionPriorSchedule, None): APEX's decaying action-prior weight, handed to the
            env's control law each iteration (``TrainingProgress.action_prior_weight``); None: no prior.
        style (StyleReward, None): a discriminator whose reward fills the group ``style.reward_group``
            (AMP, ADD); it is updated after every rollout, before the policy.
    """

    def __init__(
        self,
        env: BatchedLocoEnv,
        agent: BatchedPPO,
        n_steps_per_env: int,
        reward_groups: tuple[str, ...] | None = None,
        prior_schedule: ActionPriorSchedule | None = None,
        style=None,
    ) -> None:
        self.prior_schedule = prior_schedule
        self.style = style
        if style is not None and (reward_groups is None or style.reward_group not in reward_groups):
            raise ValueError(
                f"the style reward fills group {style.reward_group!r}, which is not among the reward "
                f"groups {reward_groups}"
            )
        self.reward_groups = None if reward_groups is None else tuple(reward_groups)
        n_groups = 1 if self.reward_groups is None else len(self.reward_groups)
        if n_groups != agent.n_groups:
            raise ValueError(
                f"PPOConfig.reward_group_weights has {agent.n_groups} weights for {n_groups} reward groups "
                f"{self.reward_groups or '(the scalar reward)'}"
            )
        self.env, self.agent, self.n_steps = env, agent, int(n_steps_per_env)
        self.n_worlds = env.n_worlds
        agent.init_storage(self.n_worlds, self.n_steps)
        self.global_step = 0
        self.iteration = 0
        self.obs, reset_info = env.reset()
        # the env's "critic" observation group if it has one, else the policy's
        self.critic_obs = reset_info.get("obs_critic", self.obs)
        if style is not None:
            style.start(env)
        if self.critic_obs.shape[1] != agent.critic_obs_dim:
            raise ValueError(
                f"the env's critic observation has {self.critic_obs.shape[1]} features, "
                f"the agent's critic_obs_dim is {agent.critic_obs_dim}"
            )

    def learn(self, n_iterations: int) -> list[dict]:
        """``n_iterations`` rollouts and updates; one log dict per iteration (callable again to go on)."""
        logs = []
        for _ in range(n_iterations):
            prior = 0.0
            if self.prior_schedule is None:
                self.env.set_training_progress(global_step=self.global_step, iteration=self.iteration)
            else:
                prior = self.prior_schedule.weight(self.iteration)
                self.env.set_training_progress(
                    global_step=self.global_step, iteration=self.iteration, action_prior_weight=prior
                )
            start = time.perf_counter()
            reward_sums = np.zeros(self.agent.n_groups)
            n_episodes = 0
            obs, critic_obs = self.obs, self.critic_obs
            for _ in range(self.n_steps):
                actions = self.agent.act(obs, critic_obs)
                obs, reward, absorbing, info = self.env.step(actions)
                if self.style is not None:
                    info["absorbing"] = absorbing  # falls: the absorbing-state treatment reads them
                    info[f"reward_group_{self.style.reward_group}"] = self.style.step(info)
                rewards, critic_obs = self._group_rewards(reward, info), info.get("obs_critic", obs)
                self.agent.process_step(rewards, absorbing, info["timeout"], critic_obs)
                reward_sums += rewards.sum(0)
                done = absorbing | info["timeout"]
                if done.any():
                    n_episodes += int(done.sum())
                    obs, reset_info = self.env.reset(done)
                    critic_obs = np.where(done[:, None], reset_info.get("obs_critic", obs), critic_obs)
                    if self.style is not None:
                        self.style.start(self.env, done)
            collect_time = time.perf_counter() - start
            self.obs, self.critic_obs = obs, critic_obs
            self.agent.compute_returns(critic_obs)
            style_log = self.style.update() if self.style is not None else {}
            log = self.agent.update()
            log.update(style_log)
            elapsed = time.perf_counter() - start
            n_samples = self.n_steps * self.n_worlds
            self.global_step += n_samples
            self.iteration += 1
            names = self.reward_groups or ("reward",)
            log.update({f"mean_reward_{g}": s / n_samples for g, s in zip(names, reward_sums)})
            log.update(
                iteration=self.iteration,
                global_step=self.global_step,
                n_episodes=n_episodes,
                collect_time=collect_time,
                learn_time=elapsed - collect_time,
                steps_per_s=n_samples / elapsed,
                action_prior_weight=prior,
            )
            logs.append(log)
        return logs

    def _group_rewards(self, reward: np.ndarray, info: dict) -> np.ndarray:
        """(N, G) rewards of the groups, or the scalar reward as (N, 1)."""
        if self.reward_groups is None:
            return np.asarray(reward, dtype=float)[:, None]
        missing = [g for g in self.reward_groups if f"reward_group_{g}" not in info]
        if missing:
            have = sorted(k.removeprefix("reward_group_") for k in info if k.startswith("reward_group_"))
            raise ValueError(f"the env reports no reward groups {missing}; it has {have}")
        return np.stack([info[f"reward_group_{g}"] for g in self.reward_groups], axis=-1)

    def __setstate__(self, state: dict) -> None:
        if "n_envs" in state:  # runs checkpointed before 0.2 named N n_envs
            state["n_worlds"] = state.pop("n_envs")
        state.pop("_critic_group", None)
        self.__dict__.update(state)

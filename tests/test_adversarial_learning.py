"""Learning checks of the adversarial presets on seconds-fast tasks (default suite, ≤ 1 min each):

- AMP (least squares, expert positives, replay) recovers the point-mass expert from (s, s') alone,
  score (J − J_random) / (J_expert − J_random) ≥ 0.8 after 32 k steps (measured: 0.92 at 12 k,
  1.0 from 24 k, seed 0);
- ADD (zero positive, mean-|x| normalizer) on BatchedPPO tracks circles of the batched point-mass
  task from the reference − agent difference alone: mean position error ≤ half the zero-action
  policy's after 60 iterations of 32 worlds × 32 steps (measured 0.34 → 0.11; the PD tracker 0.08).
"""

import numpy as np
import pytest
import torch
from point_mass_imitation import POLICY, point_mass_task
from point_mass_tracking import PointMassTracking, tracking_error

from mushroom_loco.algorithms import AMP, GAIL, DiscriminatorConfig, preset
from mushroom_loco.algorithms.adversarial import AdversarialComponent, ZeroSamples
from mushroom_loco.algorithms.adversarial.batched import StyleReward
from mushroom_loco.algorithms.on_policy_runner import OnPolicyRunner
from mushroom_loco.algorithms.ppo import BatchedPPO, PPOConfig


@pytest.mark.learning
def test_amp_recovers_the_point_mass_expert_from_state_transitions():
    task = point_mass_task(0)
    agent = AMP(
        task.env.info,
        task.demonstrations,
        POLICY,
        # AMP's loss, penalty, reward and replay at the point mass's size; imitation only (no task reward)
        preset("AMP", hidden=(64, 64), lr=1e-3, batch_size=256, env_reward_fraction=0.0, replay_size=20_000),
        seed=0,
    )
    scores = task.learn_and_score(agent, 8)
    print(f"AMP point mass: scores {np.round(scores, 2).tolist()}")
    assert scores[-1] >= 0.8, scores
    assert agent.fit_log[-1]["disc_grad_penalty"] > 0  # the penalty is on
    assert len(agent.reward_model.replay) == 20_000  # the replay filled


@pytest.mark.learning
def test_add_tracks_references_from_the_difference_alone():
    torch.manual_seed(0)
    env = PointMassTracking(32, seed=0)
    agent = BatchedPPO(
        env.info,
        PPOConfig(actor_hidden=(64, 64), critic_hidden=(64, 64), lr=1e-3, init_std=0.5, entropy_coef=0.0),
        seed=0,
    )
    component = AdversarialComponent(
        4, preset("ADD", hidden=(64, 64), batch_size=512, max_steps=4), ZeroSamples(4)
    )
    runner = OnPolicyRunner(
        env, agent, 32, reward_groups=("style",), style=StyleReward(component, "disc_diff", 1, seed=0)
    )
    evaluation = PointMassTracking(64, seed=100)
    zero_error = tracking_error(evaluation, lambda obs: np.zeros((len(obs), 2)))
    logs = runner.learn(60)
    agent.deterministic = True
    error = tracking_error(evaluation, agent.draw_action)
    print(f"ADD point-mass tracking: error {error:.3f}, zero action {zero_error:.3f}")
    assert error <= 0.5 * zero_error
    assert all(np.isfinite(log["disc_loss"]) for log in logs)
    # the positive stays zero through the normalizer, whatever it learned
    assert torch.equal(component.normalizer(torch.zeros(1, 4)), torch.zeros(1, 4))


@pytest.mark.learning
def test_gail_defaults_do_not_collapse_over_three_times_the_point_mass_budget():
    """Issue 14's collapse signs (return falling back, discriminator ~99 % right on both sides)
    must not appear with the default discriminator (the thesis's, with the fixes) over 144 k steps,
    3× ``test_imitation_learning``'s budget, at that test's settings. Measured (seed 0): ≥ 0.95
    from 48 k steps on, last 1.03, accuracies 0.46 / 0.72 at the end."""
    task = point_mass_task(0)
    agent = GAIL(
        task.env.info,
        task.demonstrations,
        POLICY,
        DiscriminatorConfig(hidden=(64, 64), lr=1e-3, batch_size=256, fit_every=1),
        seed=0,
    )
    scores = task.learn_and_score(agent, 36)
    print(f"GAIL point mass, 144 k steps: scores {np.round(scores[::3], 2).tolist()}")
    assert min(scores[18:]) >= 0.8, scores
    last = agent.fit_log[-1]
    assert (last["disc_acc_expert"] + last["disc_acc_policy"]) / 2 < 0.9  # not pinned near 1

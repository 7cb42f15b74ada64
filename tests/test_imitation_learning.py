"""Learning check: GAIL-PPO and GAILfO-PPO recover the expert on the point-mass task from
demonstrations alone (no environment reward reaches the agents).

Score = (J − J_random) / (J_expert − J_random) with undiscounted returns over 100-step episodes
(the returns are negative costs, so a plain ratio would be meaningless). Budget: 48 k env steps in
24 fits of 2000 steps, scored every 2 fits, ~30 s per algorithm on 2 cores. Expert: the PD law with
N(0, 0.1²) action noise, 50 episodes of demonstrations; the agent is evaluated with its mean action.
"""

import numpy as np
import pytest
import torch
from mushroom_rl.core import Agent, Core
from mushroom_rl.utils.dataset import compute_J

from mushroom_loco.algorithms import GAIL, Demonstrations, DiscriminatorConfig, GAILfO, PolicyOptimizerConfig
from mushroom_loco.environments.point_mass import PointMass


class ScriptedAgent(Agent):
    def __init__(self, info, act):
        super().__init__(info, None)
        self._act = act

    def draw_action(self, state):
        return self._act(state)

    def episode_start(self):
        pass


def mean_return(agent, env, n_episodes=20):
    return float(np.mean(compute_J(Core(agent, env).evaluate(n_episodes=n_episodes, quiet=True), 1.0)))


@pytest.mark.learning
@pytest.mark.parametrize("algo", [GAIL, GAILfO])
def test_gail_ppo_recovers_80_percent_of_the_expert(algo):
    torch.manual_seed(0)
    np.random.seed(0)
    env = PointMass(seed=0)
    rng = np.random.default_rng(0)
    expert = ScriptedAgent(
        env.info, lambda s: np.clip(PointMass.expert_action(s) + 0.1 * rng.normal(size=2), -1, 1)
    )
    demo_data = Core(expert, env).evaluate(n_episodes=50, quiet=True)
    j_expert = float(np.mean(compute_J(demo_data, 1.0)))
    j_random = mean_return(ScriptedAgent(env.info, lambda s: rng.uniform(-1, 1, 2)), env, 50)

    agent = algo(
        env.info,
        Demonstrations.from_mushroom_dataset(demo_data),
        PolicyOptimizerConfig(
            kind="ppo",
            actor_hidden=(64, 64),
            critic_hidden=(64, 64),
            std_0=0.5,
            critic_lr=3e-4,
            actor_lr=3e-4,
            ent_coeff=0.0,
            ppo_epochs=10,
            ppo_batch_size=64,
        ),
        DiscriminatorConfig(hidden=(64, 64), lr=1e-3, batch_size=256, fit_every=1),
        seed=0,
    )
    core = Core(agent, env)
    scores = []
    for _ in range(12):
        core.learn(n_steps=4000, n_steps_per_fit=2000, quiet=True)  # whole fits: Core drops a remainder
        agent.deterministic = True
        scores.append((mean_return(agent, env) - j_random) / (j_expert - j_random))
        agent.deterministic = False
    print(
        f"{algo.__name__}: expert {j_expert:.1f}, random {j_random:.1f}, "
        f"scores {np.round(scores, 2).tolist()}"
    )
    assert scores[-1] >= 0.8, scores
    assert all(log["env_reward"] <= 0 for log in agent.fit_log)  # the env reward is there but unused

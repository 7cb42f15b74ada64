"""The point-mass imitation task the learning checks share: a noisy PD expert's demonstrations,
the returns that score an agent (J − J_random) / (J_expert − J_random), the PPO settings, and the
learn-then-score loop (4000 steps in two 2000-step fits per round)."""

from dataclasses import dataclass

import numpy as np
import torch
from mushroom_rl.core import Agent, Core
from mushroom_rl.utils.dataset import compute_J
from point_mass import PointMass

from mushroom_loco.algorithms import Demonstrations, PolicyOptimizerConfig

POLICY = PolicyOptimizerConfig(
    kind="ppo",
    actor_hidden=(64, 64),
    critic_hidden=(64, 64),
    std_0=0.5,
    critic_lr=3e-4,
    actor_lr=3e-4,
    ent_coeff=0.0,
    ppo_epochs=10,
    ppo_batch_size=64,
)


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


@dataclass
class PointMassTask:
    env: PointMass
    demonstrations: Demonstrations
    j_expert: float
    j_random: float

    def learn_and_score(self, agent, n_rounds: int) -> list[float]:
        """Scores of the deterministic policy after each round of 4000 steps."""
        core = Core(agent, self.env)
        scores = []
        for _ in range(n_rounds):
            core.learn(n_steps=4000, n_steps_per_fit=2000, quiet=True)  # whole fits: Core drops a remainder
            agent.deterministic = True
            scores.append((mean_return(agent, self.env) - self.j_random) / (self.j_expert - self.j_random))
            agent.deterministic = False
        return scores


def point_mass_task(seed: int = 0) -> PointMassTask:
    """Seeds torch and numpy, then 50 expert episodes with N(0, 0.1²) action noise."""
    torch.manual_seed(seed)
    np.random.seed(seed)
    env = PointMass(seed=seed)
    rng = np.random.default_rng(seed)
    expert = ScriptedAgent(
        env.info, lambda s: np.clip(PointMass.expert_action(s) + 0.1 * rng.normal(size=2), -1, 1)
    )
    demo_data = Core(expert, env).evaluate(n_episodes=50, quiet=True)
    j_expert = float(np.mean(compute_J(demo_data, 1.0)))
    j_random = mean_return(ScriptedAgent(env.info, lambda s: rng.uniform(-1, 1, 2)), env, 50)
    return PointMassTask(env, Demonstrations.from_mushroom_dataset(demo_data), j_expert, j_random)

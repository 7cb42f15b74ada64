"""Learning check: GAIL-PPO and GAILfO-PPO recover the expert on the point-mass task from
demonstrations alone (no environment reward reaches the agents).

Score = (J − J_random) / (J_expert − J_random) with undiscounted returns over 100-step episodes
(the returns are negative costs, so a plain ratio would be meaningless). Budget: 48 k env steps in
24 fits of 2000 steps, scored every 2 fits, ~30 s per algorithm on 2 cores. Expert: the PD law with
N(0, 0.1²) action noise, 50 episodes of demonstrations; the agent is evaluated with its mean action.
"""

import numpy as np
import pytest
from point_mass_imitation import POLICY, point_mass_task

from mushroom_loco.algorithms import GAIL, DiscriminatorConfig, GAILfO


@pytest.mark.learning
@pytest.mark.parametrize("algo", [GAIL, GAILfO])
def test_gail_ppo_recovers_80_percent_of_the_expert(algo):
    task = point_mass_task(0)
    agent = algo(
        task.env.info,
        task.demonstrations,
        POLICY,
        DiscriminatorConfig(hidden=(64, 64), lr=1e-3, batch_size=256, fit_every=1),
        seed=0,
    )
    scores = task.learn_and_score(agent, 12)
    print(
        f"{algo.__name__}: expert {task.j_expert:.1f}, random {task.j_random:.1f}, "
        f"scores {np.round(scores, 2).tolist()}"
    )
    assert scores[-1] >= 0.8, scores
    assert all(log["env_reward"] <= 0 for log in agent.fit_log)  # the env reward is there but unused

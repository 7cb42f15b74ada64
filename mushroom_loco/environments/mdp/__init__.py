"""MDP terms: what a task composes its worlds from — observation, reward, termination, control,
goal and command, initial-state, randomization and perturbation terms, and the hook protocol
through which the terms that act over time plug into the worlds."""

"""Gymnasium adapters, both ways: our environments as ``gymnasium.Env`` / ``gymnasium.vector.VectorEnv``
(registered as ``mushroom_loco/<Class>-<task>-<control>-v0`` on import), and any Gymnasium task as a
mushroom-rl ``Environment`` for our agents. Only this subpackage imports Gymnasium (the ``gymnasium``
extra), so the core package runs without it.
"""

try:
    import gymnasium
except ImportError as error:  # the extra is not installed
    raise ImportError(
        "mushroom_loco.adapters needs Gymnasium >= 1.0: pip install 'mushroom_loco[gymnasium]'"
    ) from error

if int(gymnasium.__version__.split(".")[0]) < 1:
    raise ImportError(
        f"mushroom_loco.adapters needs Gymnasium >= 1.0 (its vector API and autoreset modes), found "
        f"{gymnasium.__version__}: pip install 'mushroom_loco[gymnasium]'"
    )

from mushroom_loco.adapters.from_gymnasium import GymnasiumEnvironment, Transitions, rollout  # noqa: E402
from mushroom_loco.adapters.gymnasium_env import (  # noqa: E402
    NAMESPACE,
    LocoGymEnv,
    LocoVectorEnv,
    env_id,
    env_name,
    register_envs,
    registered_env_names,
)

register_envs()

__all__ = [
    "NAMESPACE",
    "GymnasiumEnvironment",
    "LocoGymEnv",
    "LocoVectorEnv",
    "Transitions",
    "env_id",
    "env_name",
    "register_envs",
    "registered_env_names",
    "rollout",
]

"""Foot-contact statistics of the adversarial runs' best agents (deterministic, no pushes, 500
steps) beside their reference clip's: which feet move together, duty factors, touchdowns per second.

    python docs/results/adversarial/gaits.py outputs/adv/pace_add/0 [...] > gaits.json
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from mushroom_loco.algorithms.ppo import BatchedPPO
from mushroom_loco.environments import LocoEnv
from mushroom_loco.plotting.gait_pattern import reference_contacts

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "apex_go2"))
from report import deployment_contacts, gait_summary  # noqa: E402


def contacts_of(run: Path, n_steps: int = 500) -> tuple[str, np.ndarray]:
    """The run's env name and its best agent's foot contacts in the env of its method (seed 7)."""
    from mushroom_loco.experiments.apex import METHODS, method_env_options

    config = json.loads((run / "config.json").read_text())
    options = method_env_options(METHODS.get(config["method"]))
    agent = BatchedPPO.load(run / "agent_best.pt")
    contacts = deployment_contacts(agent, config["env_name"], n_steps, seed=7, **options)
    return config["env_name"], contacts


def main() -> None:
    out = {}
    for folder in sys.argv[1:]:
        name, contacts = contacts_of(Path(folder))
        env = LocoEnv.make(name)
        feet, dt = env.robot.feet, env.core.dt
        reference = reference_contacts(env.reference.clip)
        out[folder] = {
            "policy": gait_summary(contacts, feet, dt),
            "reference": gait_summary(reference, feet, dt),
        }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()

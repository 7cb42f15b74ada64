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
from mushroom_loco.environments.vector import BatchedLocoEnv
from mushroom_loco.plotting.gait_pattern import reference_contacts

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "apex_go2"))
from report import gait_summary  # noqa: E402


def env_options(config: dict) -> dict:
    from mushroom_loco.experiments.apex import METHODS, method_env_options

    return {"pushes": False, **method_env_options(METHODS.get(config["method"]))}


def contacts_of(run: Path, n_steps: int = 500) -> tuple[str, np.ndarray, float]:
    config = json.loads((run / "config.json").read_text())
    env = BatchedLocoEnv(config["env_name"], 1, seed=7, n_threads=1, **env_options(config))
    agent = BatchedPPO.load(run / "agent_best.pt")
    agent.deterministic = True
    obs = env.reset()
    contacts = []
    for _ in range(n_steps):
        obs, _, absorbing, info = env.step(np.asarray(agent.draw_action(obs)).reshape(1, -1))
        contacts.append(env.core.view().foot_contacts[0].copy())
        if absorbing[0] or info["timeout"][0]:
            break
    return config["env_name"], np.array(contacts), env.core.dt


def main() -> None:
    out = {}
    for folder in sys.argv[1:]:
        name, contacts, dt = contacts_of(Path(folder))
        env = LocoEnv.make(name)
        feet = env.robot.feet
        reference = reference_contacts(env.reference.clip)
        out[folder] = {
            "policy": gait_summary(contacts, feet, dt),
            "reference": gait_summary(reference, feet, dt),
        }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()

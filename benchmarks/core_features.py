"""What the environment core's features cost, each against its plain version in the same run:

- per-world models (``ModelRandomizer``: one ``MjModel`` copy per world) vs one shared model,
  32 worlds on 2 threads;
- a per-substep control law in Python (``UnitreeA1.*.pd``: PD computed before every substep)
  vs MuJoCo's position actuators (``.position``), one env and 32 worlds; the same PD law folded
  into MuJoCo affine actuators (``law="actuator"``); the Go2 trot task with the Python law against
  its actuator form;
- forward-kinematics observation terms (``feet_pos_heading``) and contact forces
  (``foot_forces``) added to the policy observation, one env.

Every loop stands the A1 with small action noise; rounds are interleaved and medians printed.

    python benchmarks/core_features.py [--steps 3000] [--rounds 3] [--json out.json] [--smoke]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.mdp.randomization import ModelRandomizer, RandomizationRanges

RANGES = RandomizationRanges(body_mass=(0.8, 1.2), friction=(0.6, 1.4), kp=(0.9, 1.1))


def _actions(env: LocoEnv, shape: tuple[int, ...]) -> np.ndarray:
    rng = np.random.default_rng(0)
    if env.control.name == "position":
        return env.control.action_for_pose(env.robot.default_pose) + rng.uniform(-0.05, 0.05, shape)
    return rng.uniform(-0.05, 0.05, shape)  # pd: targets about the default pose


def single_steps_per_s(env_name: str, n_steps: int, **kwargs) -> float:
    env = LocoEnv.make(env_name, seed=0, **kwargs)
    actions = _actions(env, (n_steps, env.robot.n_joints))
    env.reset()
    t0 = time.perf_counter()
    for action in actions:
        env.step(action)
    return n_steps / (time.perf_counter() - t0)


def batched_steps_per_s(env_name: str, n_envs: int, n_steps: int, **kwargs) -> float:
    env = BatchedLocoEnv(env_name, n_envs, seed=0, **kwargs)
    n_batches = max(10, n_steps // n_envs)
    actions = _actions(env.env, (n_batches, n_envs, env.robot.n_joints))
    env.reset()
    t0 = time.perf_counter()
    for action in actions:
        env.step(action)
    elapsed = time.perf_counter() - t0
    env.close()
    return n_envs * n_batches / elapsed


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--steps", type=int, default=3000, help="control steps per measurement")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--json", type=str, default=None)
    parser.add_argument("--smoke", action="store_true", help="tiny run for CI")
    args = parser.parse_args()
    steps, rounds = (64, 1) if args.smoke else (args.steps, args.rounds)
    big = steps * 4
    fk = (
        "base_height",
        "base_rpy",
        "joint_pos",
        "base_lin_vel",
        "base_ang_vel",
        "joint_vel",
        "goal",
        "feet_pos_heading",
    )
    pairs = {  # name: (feature, baseline)
        "per_world_models_N32": (
            lambda: batched_steps_per_s(
                "UnitreeA1.straight.position", 32, big, hooks=(ModelRandomizer(RANGES),)
            ),
            lambda: batched_steps_per_s("UnitreeA1.straight.position", 32, big),
        ),
        "substep_pd_law_1_env": (
            lambda: single_steps_per_s("UnitreeA1.straight.pd", steps),
            lambda: single_steps_per_s("UnitreeA1.straight.position", steps),
        ),
        "substep_pd_law_N32": (
            lambda: batched_steps_per_s("UnitreeA1.straight.pd", 32, big),
            lambda: batched_steps_per_s("UnitreeA1.straight.position", 32, big),
        ),
        "pd_law_as_actuators_N32": (
            lambda: batched_steps_per_s("UnitreeA1.straight.pd_actuator", 32, big),
            lambda: batched_steps_per_s("UnitreeA1.straight.position", 32, big),
        ),
        "go2_trot_python_law_N32": (
            lambda: batched_steps_per_s("UnitreeGo2.trot", 32, big, randomization=None, pushes=False),
            lambda: batched_steps_per_s(
                "UnitreeGo2.trot", 32, big, randomization=None, pushes=False, pd_law="actuator"
            ),
        ),
        "fk_feet_term_1_env": (
            lambda: single_steps_per_s("UnitreeA1.straight.position", steps, observation_parts=fk),
            lambda: single_steps_per_s("UnitreeA1.straight.position", steps),
        ),
        "foot_forces_term_1_env": (
            lambda: single_steps_per_s(
                "UnitreeA1.straight.position", steps, observation_parts=fk[:-1] + ("foot_forces",)
            ),
            lambda: single_steps_per_s("UnitreeA1.straight.position", steps),
        ),
    }
    samples = {name: {"feature": [], "baseline": []} for name in pairs}
    for _ in range(rounds):
        for name, (feature, baseline) in pairs.items():
            samples[name]["feature"].append(feature())
            samples[name]["baseline"].append(baseline())
    print(f"{'feature':<26}{'steps/s':>10}{'baseline':>10}{'cost':>8}")
    rows = {}
    for name, values in samples.items():
        feature, baseline = float(np.median(values["feature"])), float(np.median(values["baseline"]))
        rows[name] = {
            "feature_steps_per_s": feature,
            "baseline_steps_per_s": baseline,
            "slowdown": baseline / feature - 1.0,
        }
        print(f"{name:<26}{feature:>10.0f}{baseline:>10.0f}{baseline / feature - 1.0:>8.0%}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"machine": platform.platform(), "rows": rows, "samples": samples}, f, indent=2)


if __name__ == "__main__":
    main()

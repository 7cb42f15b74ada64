"""Rollout speed in one run: (a) mushroom-rl ``Core`` with one ``UnitreeA1``, (b) ``VectorCore``
with N = 1, 8, 32, 64 worlds, (c) the physics floor: the same model and substeps stepped by
``mujoco.rollout`` alone (no Python per step) on 1 and 2 threads. Every loop runs a PPO policy
of the training size ([512, 256], mushroom-rl's GaussianTorchPolicy) except the floor, and no fit.

    python benchmarks/rollout.py [--steps 12800] [--rounds 3] [--json out.json] [--smoke] [--go2]

``--go2`` measures ``UnitreeGo2.trot`` instead (Core and VectorCore, randomization and pushes on and
off; no floor: its PD law runs in Python per substep).
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import mujoco
import numpy as np
import torch
from mujoco import rollout
from mushroom_rl.core import Core

from mushroom_loco.algorithms.policy_optimizers import PolicyOptimizerConfig, build_policy_optimizer
from mushroom_loco.algorithms.vector_core import VectorCore
from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv

ENV = "UnitreeA1.straight.position"


def stand_action(env: LocoEnv) -> np.ndarray:
    """The action that holds the default pose: PD position targets, or zero for q0-centred PD laws."""
    if hasattr(env.control, "action_for_pose"):
        return env.control.action_for_pose(env.robot.default_pose)
    return np.zeros(env.robot.n_joints)


def policy_agent(env: LocoEnv):
    """A training-size PPO policy whose mean is the stand pose (std 0.05), so every loop simulates
    a robot standing with small noise, like the floor's controls: physics cost depends on contacts."""
    agent = build_policy_optimizer(env.info, PolicyOptimizerConfig(kind="ppo", std_0=0.05))
    stand = stand_action(env)
    with torch.no_grad():
        agent.policy._mu.model.network.net[-1].bias.copy_(torch.as_tensor(stand))
    agent.fit = lambda dataset, **kwargs: None  # collection speed only
    return agent


def core_steps_per_s(n_steps: int, env_name: str = ENV, **env_kwargs) -> float:
    env = LocoEnv.make(env_name, seed=0, **env_kwargs)
    core = Core(policy_agent(env), env)
    t0 = time.perf_counter()
    core.learn(n_steps=n_steps, n_steps_per_fit=n_steps, quiet=True)
    return n_steps / (time.perf_counter() - t0)


def vector_steps_per_s(
    n_envs: int, n_steps: int, n_threads: int = 2, env_name: str = ENV, **env_kwargs
) -> float:
    env = BatchedLocoEnv(env_name, n_envs, seed=0, n_threads=n_threads, **env_kwargs)
    core = VectorCore(policy_agent(env), env)
    n_steps = max(n_steps, 50 * n_envs)
    t0 = time.perf_counter()
    core.learn(n_steps=n_steps, n_steps_per_fit=n_steps, quiet=True)
    elapsed = time.perf_counter() - t0
    env.close()
    return n_steps / elapsed


def floor_steps_per_s(n_envs: int, n_control_steps: int, n_threads: int) -> float:
    """``mujoco.rollout`` of n_envs standing A1 worlds under PD targets with small noise."""
    env = LocoEnv.make(ENV, seed=0)
    model, data = env.model, env.data
    env.reset()
    n_substeps = int(round(env.info.dt / model.opt.timestep))
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.zeros(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    rng = np.random.default_rng(0)
    stand = env.control.action_for_pose(env.robot.default_pose)
    actions = stand + rng.uniform(-0.05, 0.05, (n_envs, n_control_steps, env.robot.n_joints))
    control = np.repeat(env.control.ctrl(actions), n_substeps, axis=1)
    runner = rollout.Rollout(nthread=n_threads)
    datas = [mujoco.MjData(model) for _ in range(n_threads)]
    t0 = time.perf_counter()
    runner.rollout(model, datas, np.tile(state, (n_envs, 1)), control)
    return n_envs * n_control_steps / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--steps", type=int, default=12800, help="transitions per measurement")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved repeats; medians are printed")
    parser.add_argument("--json", type=str, default=None)
    parser.add_argument("--smoke", action="store_true", help="tiny run for CI")
    parser.add_argument("--go2", action="store_true", help="UnitreeGo2.trot with DR and pushes on and off")
    args = parser.parse_args()
    torch.set_num_threads(1)  # the physics threads get the cores
    steps = 640 if args.smoke else args.steps
    rounds = 1 if args.smoke else args.rounds
    if args.go2:
        return go2_main(steps, rounds, args.json)
    measurements = {
        "core_1_env": lambda: core_steps_per_s(steps // 4),
        **{f"vector_core_N{n}": (lambda n=n: vector_steps_per_s(n, steps)) for n in (1, 8, 32, 64)},
        "floor_1_thread": lambda: floor_steps_per_s(32, max(10, steps // 32), 1),
        "floor_2_threads": lambda: floor_steps_per_s(32, max(10, steps // 32), 2),
    }
    samples: dict[str, list[float]] = {name: [] for name in measurements}
    for _ in range(rounds):  # interleaved rounds, so machine noise hits every loop alike
        for name, measure in measurements.items():
            samples[name].append(measure())
    rows = {name: float(np.median(values)) for name, values in samples.items()}
    floor, core = rows["floor_2_threads"], rows["core_1_env"]
    print(f"{'loop':<20}{'steps/s':>10}{'/ 2-thread floor':>18}{'/ Core':>9}")
    for name, value in rows.items():
        print(f"{name:<20}{value:>10.0f}{value / floor:>18.2f}{value / core:>9.1f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(
                {"machine": platform.platform(), "env": ENV, "steps_per_s": rows, "samples": samples},
                f,
                indent=2,
            )


def go2_main(steps: int, rounds: int, json_path: str | None) -> None:
    go2, quiet = "UnitreeGo2.trot", {"randomization": None, "pushes": False}
    measurements = {
        "core_1_env (DR+push)": lambda: core_steps_per_s(steps // 4, go2),
        "core_1_env (plain)": lambda: core_steps_per_s(steps // 4, go2, **quiet),
        **{
            f"vector_core_N{n} (DR+push)": (lambda n=n: vector_steps_per_s(n, steps, env_name=go2))
            for n in (8, 32)
        },
        **{
            f"vector_core_N{n} (plain)": (lambda n=n: vector_steps_per_s(n, steps, env_name=go2, **quiet))
            for n in (8, 32)
        },
    }
    samples: dict[str, list[float]] = {name: [] for name in measurements}
    for _ in range(rounds):
        for name, measure in measurements.items():
            samples[name].append(measure())
    rows = {name: float(np.median(values)) for name, values in samples.items()}
    print(f"{'loop':<28}{'steps/s':>10}")
    for name, value in rows.items():
        print(f"{name:<28}{value:>10.0f}")
    if json_path:
        with open(json_path, "w") as f:
            json.dump(
                {"machine": platform.platform(), "env": go2, "steps_per_s": rows, "samples": samples},
                f,
                indent=2,
            )


if __name__ == "__main__":
    main()

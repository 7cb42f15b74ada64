"""Control steps per second of one ``UnitreeA1`` env against the physics floor.

The floor replays the same control sequence from the same start with ``mj_step(nstep=10)``
only, so both loops integrate identical physics (MuJoCo is deterministic); the difference is
the Python of ``env.step`` (action checks, scaling, observation, fall check, info).

    python benchmarks/env_step.py [--steps 3000] [--repeats 5] [--json out.json] [--smoke]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import mujoco
import numpy as np

from mushroom_loco.environments import LocoEnv


def time_env(env: LocoEnv, start, actions: np.ndarray) -> tuple[float, np.ndarray]:
    env.reset(start)
    ctrls = np.empty((len(actions), env.model.nu))
    t0 = time.perf_counter()
    for i, action in enumerate(actions):
        env.step(action)
        ctrls[i] = env.data.ctrl  # one copy per step; the floor needs the sequence
    return time.perf_counter() - t0, ctrls


def time_floor(env: LocoEnv, start, ctrls: np.ndarray, n_substeps: int) -> float:
    env.reset(start)
    model, data = env.model, env.data
    t0 = time.perf_counter()
    for ctrl in ctrls:
        data.ctrl[:] = ctrl
        mujoco.mj_step(model, data, nstep=n_substeps)
    return time.perf_counter() - t0


def bench(env_name: str, n_steps: int, repeats: int, seed: int = 0, label: str = "", **env_kwargs) -> dict:
    env = LocoEnv.make(env_name, seed=seed, **env_kwargs)
    env.core.progress.action_prior_weight = 1.0  # reference tasks follow their clip (no-op elsewhere)
    rng = np.random.default_rng(seed)
    if env.control.name == "position":
        base = env.control.action_for_pose(env.robot.default_pose)
        actions = base + rng.uniform(-0.05, 0.05, (n_steps, env.robot.n_joints))
    else:
        actions = rng.uniform(-0.1, 0.1, (n_steps, env.robot.n_joints))
    start = env.initial_state.sample(np.random.default_rng(seed), env.layout)
    n_substeps = int(round(env.info.dt / env.model.opt.timestep))
    env_times, floor_times = [], []
    for _ in range(repeats):  # interleaved so machine noise hits both alike
        t_env, ctrls = time_env(env, start, actions)
        env_times.append(t_env)
        floor_times.append(time_floor(env, start, ctrls, n_substeps))
    t_env, t_floor = float(np.median(env_times)), float(np.median(floor_times))
    return {
        "env": env_name + label,
        "control_steps": n_steps,
        "env_steps_per_s": n_steps / t_env,
        "floor_steps_per_s": n_steps / t_floor,
        "env_us_per_step": 1e6 * t_env / n_steps,
        "floor_us_per_step": 1e6 * t_floor / n_steps,
        "mj_step_us": 1e6 * t_floor / n_steps / n_substeps,
        "python_overhead_fraction": (t_env - t_floor) / t_floor,
    }


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", type=str, default=None, help="also write the results here")
    parser.add_argument("--smoke", action="store_true", help="tiny run (CI): checks the script works")
    parser.add_argument(
        "--go2", action="store_true", help="also the APEX Go2 tasks, DR and pushes on and off"
    )
    args = parser.parse_args()
    steps, repeats = (200, 1) if args.smoke else (args.steps, args.repeats)

    rows = [
        bench(name, steps, repeats) for name in ("UnitreeA1.straight.torque", "UnitreeA1.straight.position")
    ]
    if args.go2:  # per-substep PD law in Python; the floor steps the same model with one ctrl per step
        rows += [
            bench("UnitreeGo2.trot", steps, repeats, label=" (DR+push)"),
            bench("UnitreeGo2.trot", steps, repeats, label=" (plain)", randomization=None, pushes=False),
            bench("UnitreeGo2.velocity", steps, repeats, label=" (DR+push)"),
        ]
    print(
        f"{'env':<34}{'env steps/s':>13}{'floor steps/s':>15}{'env µs':>9}{'floor µs':>10}"
        f"{'mj_step µs':>12}{'overhead':>10}"
    )
    for r in rows:
        print(
            f"{r['env']:<34}{r['env_steps_per_s']:>13.0f}{r['floor_steps_per_s']:>15.0f}"
            f"{r['env_us_per_step']:>9.1f}{r['floor_us_per_step']:>10.1f}{r['mj_step_us']:>12.2f}"
            f"{100 * r['python_overhead_fraction']:>9.1f}%"
        )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(
                {"machine": platform.platform(), "mujoco": mujoco.__version__, "results": rows}, f, indent=2
            )


if __name__ == "__main__":
    main()

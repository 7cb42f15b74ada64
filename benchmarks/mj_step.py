"""mj_step cost of every registered robot, in one run, standing under PD at its default pose
(spec gains plus the static stance feed-forward), and the settled standing base height.

    python benchmarks/mj_step.py [--seconds 4] [--repeats 5] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import mujoco
import numpy as np

from mushroom_loco.environments.control import PositionControl
from mushroom_loco.environments.model import build_model
from mushroom_loco.robots import available_robots, get_robot
from mushroom_loco.robots.spec import RobotSpec
from mushroom_loco.robots.statics import stance_torques


def standing_model(robot: RobotSpec) -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = build_model(robot, PositionControl(robot))
    data = mujoco.MjData(model)
    data.qpos[:] = robot.default_qpos
    dofs = [int(model.joint(name).dofadr[0]) for name in robot.joint_names]
    data.qfrc_applied[dofs] = stance_torques(model, data, robot)
    data.ctrl[:] = robot.default_pose
    return model, data


def bench(robot_name: str, seconds: float, repeats: int) -> dict:
    robot = get_robot(robot_name)
    model, data = standing_model(robot)
    n = int(seconds / model.opt.timestep)
    mujoco.mj_step(model, data, nstep=n)  # settle (and warm up)
    height = float(data.qpos[2])
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        mujoco.mj_step(model, data, nstep=n)
        times.append((time.perf_counter() - t0) / n)
    return {
        "robot": robot_name,
        "timestep": model.opt.timestep,
        "nv": model.nv,
        "mj_step_us": 1e6 * float(np.median(times)),
        "standing_height": height,
        "realtime_factor": model.opt.timestep / float(np.median(times)),
    }


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--seconds", type=float, default=4.0, help="simulated seconds per repeat")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", type=str, default=None)
    args = parser.parse_args()
    rows = [bench(name, args.seconds, args.repeats) for name in available_robots()]
    print(f"{'robot':<8}{'dt (s)':>9}{'nv':>5}{'mj_step µs':>12}{'× realtime':>12}{'stand z (m)':>13}")
    for r in rows:
        print(
            f"{r['robot']:<8}{r['timestep']:>9.4f}{r['nv']:>5}{r['mj_step_us']:>12.2f}"
            f"{r['realtime_factor']:>12.0f}{r['standing_height']:>13.4f}"
        )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(
                {"machine": platform.platform(), "mujoco": mujoco.__version__, "results": rows}, f, indent=2
            )


if __name__ == "__main__":
    main()

"""mj_step cost of every registered robot, in one run, standing under PD at its default pose
(spec gains, static stance feed-forward, LQR balance on the targets), and the settled base height.

    python benchmarks/mj_step.py [--seconds 4] [--repeats 5] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import mujoco
import numpy as np

from mushroom_loco.environments.core.model import build_model
from mushroom_loco.environments.mdp.control import PositionControl
from mushroom_loco.robots import available_robots, get_robot
from mushroom_loco.robots.statics import StandingController


def bench(robot_name: str, seconds: float, repeats: int) -> dict:
    """Stand with the standing controller (updated every 10 ms) and time mj_step alone. Bipeds get
    the LQR balance feedback (PD alone tips them over); quadrupeds stand on PD + feed-forward."""
    robot = get_robot(robot_name)
    model = build_model(robot, PositionControl(robot))
    data = mujoco.MjData(model)
    substeps = max(1, round(0.01 / model.opt.timestep))
    controller = StandingController(model, data, robot, balance=len(robot.feet) < 3, substeps=substeps)
    n_control = int(seconds / (substeps * model.opt.timestep))
    times = []
    for _ in range(repeats + 1):  # the first round settles and warms up
        elapsed = 0.0
        for _ in range(n_control):
            controller(model, data)
            t0 = time.perf_counter()
            mujoco.mj_step(model, data, nstep=substeps)
            elapsed += time.perf_counter() - t0
        times.append(elapsed / (n_control * substeps))
    times = times[1:]
    height = float(data.qpos[2])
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
    parser.add_argument("--seconds", type=float, default=1.0, help="simulated seconds per repeat")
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

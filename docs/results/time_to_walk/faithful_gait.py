"""The gait of faithful (thesis-code) agents: ``WalkingEvaluator``'s metrics beside R (forward
speed, trunk height, touchdowns per foot per second against the expert's ~2.0) and a foot-height
plot of one world's first 3 s, for the deterministic and the stochastic policy (the thesis's
pick), in the training env (torque, 49-D input, dataset starts). One JSON of all agents and
``<out>/<seed>_epoch_<k>_<mode>_foot_heights.png`` per agent and mode.

python docs/results/time_to_walk/faithful_gait.py outputs/time_to_walk/faithful/0/agent_epoch_50.msh ... \
    --dataset outputs/a1_amp/GAILfO/0/expert.npz --out docs/results/time_to_walk/faithful_gait
"""

import argparse
import json
from pathlib import Path

from mushroom_loco.algorithms.gail import AdversarialImitation
from mushroom_loco.datasets import load_dataset
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.evaluation.walking import WalkingEvaluator
from mushroom_loco.plotting.gait import plot_foot_heights
from mushroom_loco.robots import get_robot

ENV_NAME = "UnitreeA1.straight.torque"
PLOTTED_STEPS = 300  # 3 s, as the expert's and the zoo's plots


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("agents", type=Path, nargs="+")
    parser.add_argument("--dataset", type=Path, required=True)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--n_envs", type=int, default=8)
    parser.add_argument("--n_steps", type=int, default=1000)
    args = parser.parse_args()
    robot = get_robot("a1")
    dataset = load_dataset(args.dataset, robot=robot)
    args.out.mkdir(parents=True, exist_ok=True)
    report = {}
    for path in args.agents:
        agent = AdversarialImitation.load(path)
        for mode in ("deterministic", "stochastic"):
            env = BatchedLocoEnv(ENV_NAME, args.n_envs, seed=0, dataset=dataset, foot_forces=True)
            deterministic = mode == "deterministic"
            evaluator = WalkingEvaluator(env, args.n_steps, record_world=0, deterministic=deterministic)
            metrics = evaluator(agent)
            name = f"{path.parent.name}_{path.stem.removeprefix('agent_')}_{mode}"
            plot = plot_foot_heights(
                evaluator.recording["feet_z"][:PLOTTED_STEPS],
                robot.feet,
                float(evaluator.recording["dt"]),
                args.out / f"{name}_foot_heights.png",
                robot.legs.foot_radius,
            )
            report[f"{path} {mode}"] = {**metrics, "foot_heights": plot.name}
            print(name, {key: round(value, 3) for key, value in metrics.items() if isinstance(value, float)})
    target = args.out / "gait.json"
    tmp = target.with_suffix(".tmp")
    tmp.write_text(json.dumps(report, indent=1))
    tmp.replace(target)


if __name__ == "__main__":
    main()

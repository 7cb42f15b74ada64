"""Put a finished run's best agent into the model zoo: its deployment weights, its start states,
and a JSON card with the env, the training run's facts and the metrics measured here.

    python -m mushroom_loco.zoo.export RUN_DIR --name a1_straight [--description TEXT] [--epoch N]

RUN_DIR is ``<results_dir>/<seed>`` of a ``fast_imitation`` or ``off_policy_imitation`` run (A1) or
an ``apex`` run (Go2). ``--epoch N`` ships that epoch's agent (``agent_epoch_N.pt``) instead of the
run's best by its ``best_metric`` (e.g. the epoch whose gait scored best, ``R_gait``).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from mushroom_loco.utils.files import atomic_path
from mushroom_loco.zoo import POLICY_DIR, ZooEntry, ZooPolicy

START_FRACTION = 0.45  # the A1 env's init_fraction: start states come from this part of each trajectory
START_STRIDE = 10


def start_states(dataset, fraction: float = START_FRACTION, stride: int = START_STRIDE):
    """What a dataset-start env draws from — the first ``fraction`` of each trajectory — thinned so
    the package stays small: from every ``stride``-th row on, the pair (row, row + 1) as its own
    two-row trajectory (a start every 100 ms of the expert's walk at 100 Hz; pairs keep the rows'
    velocities checkable against their positions). Use with ``init_fraction=1``."""
    from mushroom_loco.datasets import TrajectoryDataset

    starts = np.concatenate(
        [
            np.arange(s.start, s.start + max(2, int(fraction * (s.stop - s.start))) - 1, stride)
            for s in dataset.trajectory_slices()
        ]
    )
    rows = np.stack([starts, starts + 1], axis=1).ravel()
    arrays = {
        name: getattr(dataset, name)[rows]
        for name in ("qpos", "qvel", "actions", "goals", "feet_pos", "contacts")
        if getattr(dataset, name, None) is not None
    }
    return TrajectoryDataset(
        split_points=np.arange(0, len(rows) + 1, 2),
        action_mode=dataset.action_mode,
        metadata={**dataset.metadata, "zoo_start_states": {"fraction": fraction, "stride": stride}},
        **arrays,
    )


def export(
    run_dir: Path, name: str, description: str = "", n_eval_envs: int = 16, epoch: int | None = None
) -> dict:
    from mushroom_loco.algorithms import load_agent_file
    from mushroom_loco.datasets import save_dataset
    from mushroom_loco.experiments.evaluation_envs import evaluation_env_options

    config = json.loads((run_dir / "config.json").read_text())
    best = json.loads((run_dir / "best.json").read_text())
    env_name = config["env_name"]
    from mushroom_loco.experiments.common.checkpoints import verify_agent_file

    agent_file = run_dir / ("agent_best.pt" if epoch is None else f"agent_epoch_{epoch}.pt")
    agent = load_agent_file(verify_agent_file(agent_file))
    chosen_epoch = best["epoch"] if epoch is None else epoch
    POLICY_DIR.mkdir(parents=True, exist_ok=True)
    agent.save(POLICY_DIR / f"{name}.pt", policy_only=True)
    card = {
        "name": name,
        "env_name": env_name,
        "env_options": evaluation_env_options(config),
        "evaluator": "tracking" if env_name.startswith("UnitreeGo2") else "walking",
        "description": description,
    }
    if env_name.startswith("UnitreeA1"):
        from mushroom_loco.datasets import load_dataset
        from mushroom_loco.evaluation.walking import gait_statistics

        dataset_path = config.get("dataset_path") or str(run_dir / "expert.npz")
        dataset = load_dataset(dataset_path)
        card["start_states"] = f"{name}_starts.npz"
        save_dataset(start_states(dataset), POLICY_DIR / card["start_states"])
        card["expert_gait"] = gait_statistics(dataset)
    else:  # a reference-clip task (the Go2's): the clip's own gait
        from mushroom_loco.environments import LocoEnv
        from mushroom_loco.evaluation.walking import gait_statistics

        hooks = LocoEnv.make(env_name, **card["env_options"]).core.hooks
        from mushroom_loco.plotting.gait_pattern import reference_contacts

        clip = next(h.clip for h in hooks if getattr(h, "clip", None) is not None)
        card["expert_gait"] = gait_statistics(clip, reference_contacts(clip))
    from mushroom_loco.experiments.common.runner import read_metrics

    best_row = read_metrics(run_dir)[chosen_epoch - 1]
    card["training"] = {
        "experiment": config.get("algorithm") or config.get("method"),
        "run": str(run_dir),
        "best_epoch": chosen_epoch,
        "chosen_by": best["metric"] if epoch is None else "epoch given to zoo.export",
        "env_steps_to_best": int(best_row["env_steps"]),
        "wall_time_to_best_s": float(best_row.get("wall_time", float("nan"))),
        "config": {k: v for k, v in config.items() if k not in ("results_dir",)},
    }
    with atomic_path(POLICY_DIR / f"{name}.json") as tmp:  # a card without metrics, to evaluate from
        tmp.write_text(json.dumps(card, indent=1))
    start = time.perf_counter()
    metrics = ZooPolicy(
        ZooEntry(**{k: v for k, v in card.items() if k in ZooEntry.__dataclass_fields__})
    ).evaluate(n_worlds=n_eval_envs, n_steps=1000)
    card["metrics"] = {k: round(float(v), 4) for k, v in metrics.items()}
    card["metrics_command"] = (
        f"mushroom_loco.zoo.load_policy({name!r}).evaluate(n_worlds={n_eval_envs}) "
        f"({time.perf_counter() - start:.0f} s here)"
    )
    with atomic_path(POLICY_DIR / f"{name}.json") as tmp:
        tmp.write_text(json.dumps(card, indent=1))
    return card


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--name", required=True)
    parser.add_argument("--description", default="")
    parser.add_argument("--eval-envs", type=int, default=16)
    parser.add_argument("--epoch", type=int, default=None, help="ship agent_epoch_N.pt, not agent_best.pt")
    args = parser.parse_args(argv)
    card = export(args.run_dir, args.name, args.description, args.eval_envs, args.epoch)
    print(json.dumps(card["metrics"], indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

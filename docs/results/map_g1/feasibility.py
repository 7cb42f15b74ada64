"""Inverse-dynamics feasibility of every shipped G1 clip (issue 29), as a markdown table and json.

python docs/results/map_g1/feasibility.py --out docs/results/map_g1
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from mushroom_loco.environments.motion.g1_clips import clip_names, reference_clip
from mushroom_loco.expert_generation.biped.feasibility import FRICTION, dynamic_feasibility


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    rows = {}
    lines = [
        f"| clip | max \\|τ\\| / limit (joint) | frames over a limit | unexplained base force max (N) | "
        f"unexplained base moment max / p99 (N·m) | friction used (μ = {FRICTION}) | feasible |",
        "|---|---|---|---|---|---|---|",
    ]
    for name in clip_names():
        r = dynamic_feasibility(reference_clip(name))
        rows[name] = {
            "max_torque_ratio": round(r.max_torque_ratio, 3),
            "worst_joint": r.worst_joint,
            "frames_over_limit": r.frames_over_limit,
            "max_base_force_N": round(r.max_base_force, 2),
            "max_base_moment_Nm": round(r.max_base_torque, 2),
            "p99_base_moment_Nm": round(float(np.percentile(r.base_torque, 99)), 2),
            "max_friction_used": round(r.max_friction_used, 3),
            "weight_N": round(r.weight, 1),
            "feasible": r.feasible,
        }
        x = rows[name]
        lines.append(
            f"| {name} | {x['max_torque_ratio']:.2f} ({r.worst_joint.removesuffix('_joint')}) | "
            f"{x['frames_over_limit']:.2f} | {x['max_base_force_N']:.1f} | {x['max_base_moment_Nm']:.1f} / "
            f"{x['p99_base_moment_Nm']:.1f} | {x['max_friction_used']:.2f} | "
            f"{'yes' if r.feasible else 'no'} |"
        )
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "feasibility.json").write_text(json.dumps(rows, indent=1))
    (args.out / "feasibility.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()

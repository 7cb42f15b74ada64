"""Sim-to-sim: one exported policy evaluated in C MuJoCo and in PyBullet, everything else equal.

The policy acts from its ONNX file (onnxruntime, as on a robot); the env is the one named in the
file's metadata, built once per engine (``backend="mujoco"`` / ``"pybullet"``) with the same
seed, so both engines start from the same states, see the same commands and observe through the
same terms; the nominal robot (no domain randomization) and no pushes, unless asked for, so the
gap is the engines' alone. ``TrackingEvaluator`` measures both (APEX's Table 2 columns: the
forward velocity error after 100 start-up steps, the xy velocity and height RMS, episode length,
falls). The gap between the two rows is the policy's sim-to-sim gap.

    python -m mushroom_loco.deployment.sim_to_sim go2_trot.onnx --worlds 8 --steps 500
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from mushroom_loco.utils.command_line import output_file

ENGINES = ("mujoco", "pybullet")
NOMINAL = {"randomization": None, "pushes": False}  # the robot as specified, undisturbed


def evaluate_in_engines(
    policy_path: str | Path,
    n_worlds: int = 8,
    n_steps: int = 500,
    seed: int = 0,
    engines: tuple[str, ...] = ENGINES,
    env_options: dict | None = None,
) -> dict[str, dict[str, float]]:
    """``{engine: TrackingEvaluator metrics}`` of the ONNX policy at ``policy_path``;
    ``env_options`` override those of the file's metadata and the defaults (no randomization, no
    pushes)."""
    from mushroom_loco.deployment.onnx_policy import OnnxPolicy
    from mushroom_loco.environments.core.batched import BatchedLocoEnv
    from mushroom_loco.evaluation.tracking import TrackingEvaluator

    policy = OnnxPolicy(policy_path)
    env_name = policy.metadata.get("env_name")
    if not env_name:
        raise ValueError(
            f"{policy_path} names no env in its metadata; export it from a run folder or zoo name"
        )
    options = {**(policy.metadata.get("env_options") or {}), **NOMINAL, **(env_options or {})}
    results = {}
    for engine in engines:
        env = BatchedLocoEnv(env_name, n_worlds, seed=seed, n_threads=1, backend=engine, **options)
        if env.observation.dim != policy.obs_dim:
            raise ValueError(
                f"{env_name} observes {env.observation.dim} values; the policy expects {policy.obs_dim}"
            )
        try:
            evaluator = TrackingEvaluator(
                env, n_steps, forward_metric=True, skip_steps=min(100, n_steps // 2)
            )
            results[engine] = evaluator(policy)
        finally:
            env.close()
    return results


def main(argv: list[str] | None = None, prog: str | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog=prog, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("policy", type=Path, help="an ONNX policy (mushroom-loco export SOURCE --onnx)")
    parser.add_argument("--worlds", type=int, default=8)
    parser.add_argument("--steps", type=int, default=500, help="control steps per episode (10 s at 50 Hz)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=output_file, help="also write the metrics here")
    args = parser.parse_args(argv)
    if args.worlds < 1 or args.steps < 1:
        parser.error(f"--worlds and --steps must be >= 1, got {args.worlds} and {args.steps}")
    results = evaluate_in_engines(args.policy, args.worlds, args.steps, args.seed)
    keys = (
        "vel_x_rms",
        "vel_rms",
        "height_rms",
        "episode_length",
        "fall_rate",
        "forward_speed",
        "command_speed",
    )
    print(f"{'engine':<10}" + "".join(f"{k:>15}" for k in keys))
    for engine, metrics in results.items():
        print(f"{engine:<10}" + "".join(f"{metrics[k]:>15.4f}" for k in keys))
    if args.json:
        from mushroom_loco.utils.files import atomic_path

        with atomic_path(args.json) as tmp:
            tmp.write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

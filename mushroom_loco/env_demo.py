"""A quick look at the environment: load the A1 environment, run the
standing controller (PD targets at the default pose) and a random torque policy, print what
happened (steps, falls, base height, tracking metric) and write videos and a summary picture.

    python -m mushroom_loco.env_demo --out outputs/env_demo
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import asdict, dataclass
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402

from mushroom_loco.environments import LocoEnv  # noqa: E402
from mushroom_loco.environments.core.rendering import write_video  # noqa: E402
from mushroom_loco.utils.files import atomic_path  # noqa: E402


@dataclass
class RolloutSummary:
    policy: str
    env: str
    steps: int
    falls: int
    base_height_min: float
    base_height_mean: float
    base_height_final: float
    mean_tracking_reward: float


def rollout(env: LocoEnv, policy, n_steps: int, frame_every: int) -> tuple[RolloutSummary, np.ndarray, list]:
    """Run ``policy(obs) -> action`` for ``n_steps``, resetting after a fall; returns heights and frames."""
    obs = env.reset()
    heights, tracking, frames, falls, episode_steps = [], [], [], 0, 0
    for step in range(n_steps):
        obs, _, absorbing, info = env.step(policy(obs))
        heights.append(env.base_height)
        tracking.append(info["tracking_reward"])
        episode_steps += 1
        if frame_every and step % frame_every == 0:
            frames.append(env.render())
        if absorbing or episode_steps >= env.info.horizon:
            falls += int(absorbing)
            episode_steps = 0
            obs = env.reset()
    heights = np.asarray(heights)
    summary = RolloutSummary(
        "",
        "",
        n_steps,
        falls,
        float(heights.min()),
        float(heights.mean()),
        float(heights[-1]),
        float(np.mean(tracking)),
    )
    return summary, heights, frames


def save_summary_figure(path: Path, runs: dict[str, tuple[np.ndarray, list]], dt: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(
        len(runs), 4, figsize=(16, 3.2 * len(runs)), gridspec_kw={"width_ratios": [1, 1, 1, 1.6]}
    )
    for row, (name, (heights, frames)) in zip(np.atleast_2d(axes), runs.items()):
        picks = np.linspace(0, len(frames) - 1, 3).astype(int) if frames else []
        for ax, idx in zip(row[:3], picks):
            ax.imshow(frames[idx])
            ax.set_axis_off()
        row[0].set_title(name, loc="left")
        row[3].plot(np.arange(len(heights)) * dt, heights)
        row[3].set_xlabel("time (s)")
        row[3].set_ylabel("base height (m)")
        row[3].grid(alpha=0.3)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=80)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--out", type=Path, default=Path("outputs/env_demo"), help="folder for videos and figures"
    )
    parser.add_argument("--seconds", type=float, default=5.0, help="simulated seconds per policy")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-video", action="store_true", help="skip rendering (prints the summary only)")
    args = parser.parse_args(argv)

    rng = np.random.default_rng(args.seed)
    runs, summaries = {}, []
    for policy_name, env_name in (
        ("standing PD controller", "UnitreeA1.straight.position"),
        ("random torques", "UnitreeA1.straight.torque"),
    ):
        env = LocoEnv.make(env_name, seed=args.seed)
        if policy_name.startswith("standing"):
            stand = env.control.action_for_pose(env.robot.default_pose)

            def policy(obs, stand=stand):
                return stand
        else:

            def policy(obs, shape=env.info.action_space.shape):
                return rng.uniform(-1.0, 1.0, size=shape)

        n_steps = int(round(args.seconds / env.info.dt))
        frame_every = 0 if args.no_video else 4
        summary, heights, frames = rollout(env, policy, n_steps, frame_every)
        summary.policy, summary.env = policy_name, env_name
        summaries.append(summary)
        runs[policy_name] = (heights, frames)
        if frames:
            write_video(
                args.out / f"{policy_name.split()[0]}.mp4", frames, fps=1.0 / (env.info.dt * frame_every)
            )
        env.stop()

    print(
        f"{'policy':<24}{'env':<30}{'steps':>7}{'falls':>7}{'h_min':>8}{'h_mean':>8}{'h_end':>8}{'track':>8}"
    )
    for s in summaries:
        print(
            f"{s.policy:<24}{s.env:<30}{s.steps:>7}{s.falls:>7}{s.base_height_min:>8.3f}"
            f"{s.base_height_mean:>8.3f}{s.base_height_final:>8.3f}{s.mean_tracking_reward:>8.3f}"
        )
    args.out.mkdir(parents=True, exist_ok=True)
    with atomic_path(args.out / "summary.json") as tmp:
        tmp.write_text(json.dumps([asdict(s) for s in summaries], indent=2))
    if not args.no_video:
        save_summary_figure(args.out / "summary.png", runs, dt=0.01)
        print(f"wrote {args.out}/standing.mp4, {args.out}/random.mp4, {args.out}/summary.png")
    print(f"wrote {args.out}/summary.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())

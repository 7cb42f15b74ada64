"""Gait figures (the thesis's Fig. 5.4/5.8): foot heights of the right feet over an evaluation
episode of a trained agent, with the feet's standing height as a reference line, and a video."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mushroom_loco.environments import LocoEnv
from mushroom_loco.environments.core.rendering import write_video
from mushroom_loco.utils.files import atomic_path


def rollout_feet(agent, env: LocoEnv, n_steps: int = 300, render_every: int = 0) -> tuple[np.ndarray, list]:
    """Foot-site heights (n_steps, n_feet) of a deterministic episode, and frames if asked."""
    agent.deterministic = True
    obs = env.reset()
    heights, frames = [], []
    sites = [env.model.site(name).id for name in env.robot.feet]
    for step in range(n_steps):
        obs, _, absorbing, _ = env.step(np.asarray(agent.draw_action(obs)).reshape(-1))
        heights.append(env.data.site_xpos[sites, 2].copy())
        if render_every and step % render_every == 0:
            frames.append(env.render())
        if absorbing:
            break
    agent.deterministic = False
    return np.array(heights), frames


def plot_foot_heights(
    heights: np.ndarray, foot_names: tuple[str, ...], dt: float, path: str | Path, standing_height: float
) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    right = [i for i, name in enumerate(foot_names) if name.startswith(("FR", "RR"))] or list(
        range(len(foot_names))
    )
    fig, axes = plt.subplots(len(right), 1, figsize=(8, 1.8 * len(right)), sharex=True, squeeze=False)
    t = np.arange(len(heights)) * dt
    for ax, i in zip(axes[:, 0], right):
        ax.plot(t, heights[:, i], label=foot_names[i])
        ax.axhline(standing_height, color="red", lw=1, label="standing height")
        ax.set_ylabel("height (m)")
        ax.legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100)
    plt.close(fig)
    return Path(path)


def gait_report(agent, env: LocoEnv, out_dir: str | Path, n_steps: int = 300) -> dict[str, Path]:
    """Foot-height plot and an MP4 of one deterministic episode."""
    out_dir = Path(out_dir)
    heights, frames = rollout_feet(agent, env, n_steps, render_every=4)
    standing = env.robot.legs.foot_radius if env.robot.legs else float(heights.min())
    plot = plot_foot_heights(heights, env.robot.feet, env.info.dt, out_dir / "foot_heights.png", standing)
    video = write_video(out_dir / "episode.mp4", frames, fps=1.0 / (4 * env.info.dt))
    env.stop()
    return {"foot_heights": plot, "video": video}

"""Figure 14 of the APEX paper from ``evaluation.multi_gait.velocity_sweep`` rows: per gait, the
forward-velocity and yaw-rate tracking errors over the commanded forward speed, one line per yaw
command, falls marked, so a reader sees which gait tracks which command."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from mushroom_loco.utils.files import atomic_path


def plot_velocity_sweep(rows: Sequence[dict], path: str | Path) -> Path:
    """Two panels per gait (forward-velocity RMS, yaw-rate RMS against the forward command), a line
    per yaw command, a cross where the world fell."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not rows:
        raise ValueError("plot_velocity_sweep needs at least one sweep row")
    missing = {"gait", "command_vx", "command_yaw", "vel_x_rms", "yaw_rms", "fell"} - set(rows[0])
    if missing:
        raise ValueError(
            f"sweep rows need the columns {sorted(missing)} (evaluation.multi_gait.velocity_sweep)"
        )
    gaits = list(dict.fromkeys(row["gait"] for row in rows))
    fig, axes = plt.subplots(2, len(gaits), figsize=(3.2 * len(gaits), 5.2), squeeze=False, sharey="row")
    for column, gait in enumerate(gaits):
        of_gait = [row for row in rows if row["gait"] == gait]
        for yaw in sorted({row["command_yaw"] for row in of_gait}):
            line = sorted((r for r in of_gait if r["command_yaw"] == yaw), key=lambda r: r["command_vx"])
            vx = [r["command_vx"] for r in line]
            for ax, metric in zip(axes[:, column], ("vel_x_rms", "yaw_rms")):
                ax.plot(vx, [r[metric] for r in line], marker="o", label=f"yaw {yaw:+.1f} rad/s")
                fell = [r for r in line if r["fell"]]
                ax.scatter(
                    [r["command_vx"] for r in fell], [r[metric] for r in fell], marker="x", s=60, color="k"
                )
        axes[0, column].set_title(gait)
        axes[1, column].set_xlabel("forward command (m/s)")
        for ax in axes[:, column]:
            ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("forward velocity RMS (m/s)")
    axes[1, 0].set_ylabel("yaw rate RMS (rad/s)")
    axes[0, -1].legend(fontsize=7, title="×: fell", title_fontsize=7)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100)
    plt.close(fig)
    return Path(path)

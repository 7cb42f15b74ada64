"""Kinematic replay of a shipped G1 reference clip to an MP4 (what AMP and ADD imitate), e.g.

    MUJOCO_GL=egl python docs/results/map_g1/render_reference.py walk_0.5 \\
        docs/results/map_g1/reference_walk_0.5.mp4
"""

from __future__ import annotations

import sys

import mujoco

from mushroom_loco.environments.core.rendering import OffscreenRenderer, write_video
from mushroom_loco.robots import get_robot
from mushroom_loco.environments.motion.g1_clips import reference_clip


def main(name: str, out: str, width: int = 480, height: int = 320) -> None:
    clip = reference_clip(name)
    model = mujoco.MjModel.from_xml_path(str(get_robot("g1").mjcf_path))
    data = mujoco.MjData(model)
    renderer = OffscreenRenderer(model, width, height, camera="track")
    frames = []
    for qpos in clip.qpos:
        data.qpos[:] = qpos
        mujoco.mj_forward(model, data)
        frames.append(renderer.render(data))
    renderer.close()
    print(f"wrote {write_video(out, frames, clip.frequency)}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])

"""Offscreen rendering to RGB arrays and MP4 files (headless: EGL unless MUJOCO_GL says otherwise)."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import mujoco
import numpy as np

from mushroom_loco.utils.files import atomic_path

ARROW_RGBA = np.array([0.95, 0.45, 0.05, 1.0], dtype=np.float32)


class OffscreenRenderer:
    """Renders one model from a named camera and can draw an arrow (e.g. the goal direction)."""

    def __init__(
        self, model: mujoco.MjModel, width: int = 640, height: int = 360, camera: str | int = -1
    ) -> None:
        self._renderer = mujoco.Renderer(model, height=height, width=width)
        self._camera = camera

    def render(self, data: mujoco.MjData, arrow: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
        """RGB image (height, width, 3) uint8; ``arrow`` = (start, end) points in the world."""
        self._renderer.update_scene(data, camera=self._camera)
        if arrow is not None:
            self._add_arrow(*arrow)
        return self._renderer.render()

    def _add_arrow(self, start: np.ndarray, end: np.ndarray, width: float = 0.012) -> None:
        scene = self._renderer.scene
        if scene.ngeom >= scene.maxgeom:
            return
        geom = scene.geoms[scene.ngeom]
        mujoco.mjv_initGeom(
            geom, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3), np.eye(3).ravel(), ARROW_RGBA
        )
        mujoco.mjv_connector(
            geom,
            mujoco.mjtGeom.mjGEOM_ARROW,
            width,
            np.asarray(start, dtype=float),
            np.asarray(end, dtype=float),
        )
        scene.ngeom += 1

    def close(self) -> None:
        self._renderer.close()


def write_video(path: str | Path, frames: Iterable[np.ndarray], fps: float) -> Path:
    """Encode RGB frames to an MP4 (H.264 via imageio-ffmpeg), atomically: temp file, then rename."""
    import imageio.v2 as imageio

    path = Path(path)
    with atomic_path(path) as tmp:
        with imageio.get_writer(tmp, fps=fps, codec="libx264", macro_block_size=8, quality=7) as writer:
            for frame in frames:
                writer.append_data(np.asarray(frame))
    return path

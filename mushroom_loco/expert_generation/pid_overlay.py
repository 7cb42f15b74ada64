"""The thesis's PID overlay (4.2): a world-frame velocity command is integrated into a
desired pose (x, y from the start, yaw held at the start yaw); PIDs on x, y and yaw give the
world-frame correction, which is rotated into the body frame and clipped to the speed ellipse.
The MPC below it interprets commands in the body frame and drifts; the overlay makes the robot
walk a straight line in the commanded world direction at the commanded speed, whatever its yaw.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mushroom_loco.environments.mdp.speed_ellipse import THESIS_SPEED_ELLIPSE


@dataclass(frozen=True)
class PIDGains:
    """PID gains on (x, y, yaw) and the command limits (by default the thesis's speed ellipse,
    ``THESIS_SPEED_ELLIPSE``).

    feedforward: add the commanded world velocity to the PID output. The thesis's code had no
    feed-forward and gains kp 200/100/100, kd 10/20/10, ki 20/30/1 (``PIDGains.thesis()``); run
    every 1 ms here those saturate the ellipse and the yaw limit within a millimetre of error and
    the MPC starts hopping, so the defaults are feed-forward plus gentle PID terms.
    """

    kp: tuple[float, float, float] = (2.0, 2.0, 2.0)
    kd: tuple[float, float, float] = (0.0, 0.0, 0.0)
    ki: tuple[float, float, float] = (0.5, 0.5, 0.2)
    feedforward: bool = True
    max_forward: float = THESIS_SPEED_ELLIPSE.forward
    max_sideways: float = THESIS_SPEED_ELLIPSE.sideways
    max_yaw_rate: float = THESIS_SPEED_ELLIPSE.yaw_rate

    @classmethod
    def thesis(cls) -> PIDGains:
        return cls(kp=(200.0, 100.0, 100.0), kd=(10.0, 20.0, 10.0), ki=(20.0, 30.0, 1.0), feedforward=False)


def clip_to_ellipse(v_body: np.ndarray, max_forward: float, max_sideways: float) -> np.ndarray:
    """Scale (vx, vy) onto the ellipse (vx/a)² + (vy/b)² ≤ 1 if outside, keeping its direction."""
    norm = np.hypot(v_body[0] / max_forward, v_body[1] / max_sideways)
    return v_body / norm if norm > 1.0 else v_body


def ellipse_limit(direction_body: float, gains: PIDGains) -> float:
    """Largest speed along a body-frame direction that the ellipse allows."""
    c, s = np.cos(direction_body), np.sin(direction_body)
    return float(1.0 / np.hypot(c / gains.max_forward, s / gains.max_sideways))


class PIDVelocityOverlay:
    """Turns a world-frame velocity (vx, vy) into body-frame (vx, vy, yaw rate) commands."""

    def __init__(
        self, velocity_world: np.ndarray, start_xy: np.ndarray, start_yaw: float, gains: PIDGains = PIDGains()
    ) -> None:
        self.gains = gains
        self.velocity_world = np.asarray(velocity_world, dtype=float)
        self._origin = np.array([start_xy[0], start_xy[1], start_yaw], dtype=float)
        self._integral = np.zeros(3)
        self.time = 0.0

    def desired_pose(self, time: float) -> np.ndarray:
        """(x, y, yaw) the robot should be at after ``time`` seconds."""
        return self._origin + np.array([*(self.velocity_world * time), 0.0])

    def command(
        self, position_xy: np.ndarray, yaw: float, velocity_xy: np.ndarray, yaw_rate: float, dt: float
    ) -> np.ndarray:
        """Advance by ``dt`` and return the body-frame command (vx, vy, ω_z), clipped."""
        self.time += dt
        desired = self.desired_pose(self.time)
        error = desired - np.array([position_xy[0], position_xy[1], yaw])
        error[2] = (error[2] + np.pi) % (2.0 * np.pi) - np.pi
        error_rate = np.array([*(self.velocity_world - velocity_xy), -yaw_rate])
        self._integral += error * dt
        g = self.gains
        out = np.asarray(g.kp) * error + np.asarray(g.ki) * self._integral + np.asarray(g.kd) * error_rate
        if g.feedforward:
            out[:2] += self.velocity_world
        c, s = np.cos(yaw), np.sin(yaw)
        v_body = np.array([c * out[0] + s * out[1], -s * out[0] + c * out[1]])
        v_body = clip_to_ellipse(v_body, g.max_forward, g.max_sideways)
        return np.array([v_body[0], v_body[1], np.clip(out[2], -g.max_yaw_rate, g.max_yaw_rate)])

"""The speed ellipse of the thesis's expert (4.2): the body-frame commands it walks at.

Commands (vx, vy) are kept inside (vx / forward)² + (vy / sideways)² ≤ 1 and |ω_z| ≤ yaw_rate;
the demonstrations, and so the goals of the imitation tasks, sit at ``THESIS_SPEED_FRACTION``
of it along each direction (0.51 m/s forward, 0.34 m/s sideways).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SpeedEllipse:
    """Command limits of the expert's velocity overlay."""

    forward: float = 0.6  # m/s, semi-axis along the body x axis
    sideways: float = 0.4  # m/s, semi-axis along the body y axis
    yaw_rate: float = 0.8  # rad/s, largest |ω_z| command


THESIS_SPEED_ELLIPSE = SpeedEllipse()
THESIS_SPEED_FRACTION = 0.85  # fraction of the ellipse the demonstrations walk at

"""Per-robot settings of the MPC expert: what the robot spec does not say but the controller needs.

Physical facts (mass, inertia, leg geometry, foot radius, torque limits, standing height) come
from the ``RobotSpec`` and its MJCF; this table holds the expert's tuning per robot, looked up by
the spec's name. Every value lands in a dataset's metadata (``generator.expert_settings``).
"""

from __future__ import annotations

from dataclasses import dataclass

from mushroom_loco.expert_generation.convex_mpc import REFERENCE_STATE_WEIGHTS
from mushroom_loco.registry import Registry, UnknownNameError


class UnknownExpertRobotError(UnknownNameError):
    """A robot with no expert settings; the message lists the robots that have some."""


@dataclass(frozen=True)
class ExpertRobotSettings:
    """The expert's tuning for one robot.

    physics_dt: simulator step (s) the expert runs at, overriding the MJCF's own timestep;
    body_height: base height (m) the stance legs hold (None: the spec's ``default_base_height``);
    step_height: swing apex above the ground (m); raibert_gain: foothold velocity feedback k (s);
    swing_kp, swing_kd: joint PD of swing legs (N·m/rad, N·m·s/rad); mpc_state_weights: the MPC's
    diagonal state weights for [rpy, position, angular velocity, linear velocity];
    friction: μ of the stance solvers' friction pyramid (below the MJCF's foot friction).
    """

    physics_dt: float = 0.001
    body_height: float | None = None
    step_height: float = 0.08
    raibert_gain: float = 0.03
    swing_kp: float = 100.0
    swing_kd: float = 2.0
    mpc_state_weights: tuple[float, ...] = REFERENCE_STATE_WEIGHTS
    friction: float = 0.45

    def __post_init__(self) -> None:
        if len(self.mpc_state_weights) != 12:
            raise ValueError(f"mpc_state_weights needs 12 values, got {len(self.mpc_state_weights)}")
        if not self.physics_dt > 0:
            raise ValueError(f"physics_dt must be positive, got {self.physics_dt}")


EXPERT_SETTINGS: Registry[ExpertRobotSettings] = Registry("expert robot", error=UnknownExpertRobotError)
# The thesis's A1 expert (1 kHz physics, motion_imitation's MPC weights and swing gains).
EXPERT_SETTINGS.register("a1", ExpertRobotSettings())
# Go2 (15.2 kg, 0.213 m links; mass, inertia, legs, foot radius and torque limits from its spec
# and MJCF): the A1 tuning walks it as is (trot 0.5 m/s: 0.04 m/s RMS), so the values are the
# A1's, written out so a retune stays here. Physics at 1 ms, not the MJCF's 5 ms: the default
# 500 Hz record rate must divide the physics rate (trot also walks at 2 and 5 ms, measured).
EXPERT_SETTINGS.register(
    "go2",
    ExpertRobotSettings(
        physics_dt=0.001,
        body_height=None,
        step_height=0.08,
        raibert_gain=0.03,
        swing_kp=100.0,
        swing_kd=2.0,
        mpc_state_weights=REFERENCE_STATE_WEIGHTS,
        friction=0.45,
    ),
)


def get_expert_settings(robot: str) -> ExpertRobotSettings:
    return EXPERT_SETTINGS.get(robot)

"""Observation terms and groups.

A term is a named function of a ``StateView`` returning (N, size); a group (the policy's
observation, the privileged critic's, the discriminator's features) concatenates terms in
order, optionally with per-term Gaussian noise on live states. The same group runs over
dataset rows (``LocoEnv.obs_from_state``), which is what discriminators are fed.

Terms (``OBSERVATION_TERMS``):
  base_height          base z above the ground under it (the world z on flat ground) (1)
  base_rpy             roll, pitch, yaw of the base, intrinsic z-y-x (3)
  projected_gravity    gravity direction in the base frame (3)
  joint_pos            hinge positions in spec order (n_joints)
  joint_pos_rel        hinge positions minus the default pose (n_joints)
  joint_vel            hinge velocities (n_joints)
  base_lin_vel         base linear velocity, world frame (MuJoCo's free joint) (3)
  base_lin_vel_body    the same in the base frame (3)
  base_lin_vel_heading the same in the heading (yaw-only) frame (3)
  base_ang_vel         base angular velocity, base frame (MuJoCo's free joint) (3)
  base_ang_vel_world   the same in the world frame (3)
  goal                 the goal / command vector (goal_dim)
  last_action          the action of the last step (n_actions)
  phase                sin, cos of 2π·phase (2)
  phase_linear         the phase φ ∈ [0, 1) itself (APEX's phase variable) (1)
  feet_pos_heading     feet sites relative to the base, heading frame, forward kinematics (3·n_feet)
  feet_pos_base        feet sites relative to the base, base frame (AMP's foot positions) (3·n_feet)
  foot_contacts        foot contact flags (n_feet)
  foot_forces          world-frame foot contact forces (3·n_feet)

Terms that follow a tracked reference (``reference_next_frames``, ``reference_diff_*``) read the
state a ``ReferenceTracking`` hook publishes and are registered in tracking.py.

The thesis's A1 observation (eq. 4.1 plus the goal of eq. 4.3) is ``DEFAULT_PARTS``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from mushroom_loco.kinematics.view import StateView
from mushroom_loco.registry import Registry
from mushroom_loco.robots import RobotSpec

DEFAULT_PARTS = ("base_height", "base_rpy", "joint_pos", "base_lin_vel", "base_ang_vel", "joint_vel", "goal")


@dataclass(frozen=True)
class ObsSizes:
    """What term sizes depend on."""

    n_joints: int
    n_feet: int
    goal_dim: int
    n_actions: int
    reference_frames: int = 0  # future frames a tracking hook publishes (``ReferenceTracking``)
    n_hands: int = 0  # the robot's hand bodies (humanoids' key bodies besides the feet)


@dataclass(frozen=True)
class ObservationTerm:
    size: Callable[[ObsSizes], int]
    compute: Callable[[StateView], np.ndarray]


OBSERVATION_TERMS: Registry[ObservationTerm] = Registry("observation term")


def observation_term(name: str, size: Callable[[ObsSizes], int]):
    """Decorator registering ``fn(view) -> (N, size)`` as an observation term."""

    def register(fn: Callable[[StateView], np.ndarray]) -> Callable[[StateView], np.ndarray]:
        OBSERVATION_TERMS.register(name, ObservationTerm(size, fn))
        return fn

    return register


@observation_term("base_height", lambda s: 1)
def base_height(view: StateView) -> np.ndarray:
    return view.base_height[:, None]


@observation_term("base_rpy", lambda s: 3)
def base_rpy(view: StateView) -> np.ndarray:
    return view.rpy


@observation_term("base_rp", lambda s: 2)
def base_rp(view: StateView) -> np.ndarray:
    """Roll and pitch without the yaw: for observations that must not depend on the heading."""
    return view.rpy[:, :2]


@observation_term("projected_gravity", lambda s: 3)
def projected_gravity(view: StateView) -> np.ndarray:
    return -view.base_rotation[:, 2, :]  # Rᵀ·(0, 0, −1): minus the world z row of the base rotation


@observation_term("joint_pos", lambda s: s.n_joints)
def joint_pos(view: StateView) -> np.ndarray:
    return view.qpos[:, view.idx.joint_pos]


@observation_term("joint_pos_rel", lambda s: s.n_joints)
def joint_pos_rel(view: StateView) -> np.ndarray:
    return view.qpos[:, view.idx.joint_pos] - np.asarray(view.robot.default_pose)


@observation_term("joint_vel", lambda s: s.n_joints)
def joint_vel(view: StateView) -> np.ndarray:
    return view.qvel[:, view.idx.joint_vel]


@observation_term("base_lin_vel", lambda s: 3)
def base_lin_vel(view: StateView) -> np.ndarray:
    return view.qvel[:, view.idx.lin_vel]


@observation_term("base_lin_vel_body", lambda s: 3)
def base_lin_vel_body(view: StateView) -> np.ndarray:
    return view.to_base(view.qvel[:, view.idx.lin_vel])


@observation_term("base_lin_vel_heading", lambda s: 3)
def base_lin_vel_heading(view: StateView) -> np.ndarray:
    return view.to_heading(view.qvel[:, view.idx.lin_vel])


@observation_term("base_ang_vel", lambda s: 3)
def base_ang_vel(view: StateView) -> np.ndarray:
    return view.qvel[:, view.idx.ang_vel]


@observation_term("base_ang_vel_world", lambda s: 3)
def base_ang_vel_world(view: StateView) -> np.ndarray:
    return np.einsum("nij,nj->ni", view.base_rotation, view.qvel[:, view.idx.ang_vel])


@observation_term("goal", lambda s: s.goal_dim)
def goal(view: StateView) -> np.ndarray:
    return view.require("goal", view.goal)


@observation_term("goal_heading", lambda s: s.goal_dim)
def goal_heading(view: StateView) -> np.ndarray:
    """The goal with its world-frame walking direction — the first two entries, (cos θ, sin θ) of
    ``DirectionSpeedGoal`` — turned into the heading frame: (cos(θ − ψ), sin(θ − ψ), v) at yaw ψ, so
    a policy need not work out θ − ψ from a yaw angle that wraps at ±π."""
    goal = np.asarray(view.require("goal", view.goal), dtype=float)
    if goal.shape[-1] < 2:
        raise ValueError(
            f"goal_heading needs a goal whose first two entries are a world xy direction, got {goal.shape}"
        )
    # one goal shared by the worlds, or one each
    goal = np.array(np.broadcast_to(goal, (len(view.qpos), goal.shape[-1])))
    direction = np.concatenate([goal[:, :2], np.zeros((len(goal), 1))], axis=-1)
    goal[:, :2] = view.to_heading(direction)[:, :2]
    return goal


@observation_term("last_action", lambda s: s.n_actions)
def last_action(view: StateView) -> np.ndarray:
    return view.action


@observation_term("phase", lambda s: 2)
def phase(view: StateView) -> np.ndarray:
    angle = 2.0 * np.pi * view.phase
    return np.stack([np.sin(angle), np.cos(angle)], axis=-1)


@observation_term("phase_linear", lambda s: 1)
def phase_linear(view: StateView) -> np.ndarray:
    return view.phase[:, None]


@observation_term("feet_pos_heading", lambda s: 3 * s.n_feet)
def feet_pos_heading(view: StateView) -> np.ndarray:
    relative = view.site_positions(view.robot.feet) - view.qpos[:, view.layout.base_pos][:, None, :]
    return view.to_heading(relative).reshape(view.n, -1)


@observation_term("feet_pos_base", lambda s: 3 * s.n_feet)
def feet_pos_base(view: StateView) -> np.ndarray:
    relative = view.site_positions(view.robot.feet) - view.qpos[:, view.layout.base_pos][:, None, :]
    return view.to_base(relative).reshape(view.n, -1)


@observation_term("foot_contacts", lambda s: s.n_feet)
def foot_contacts(view: StateView) -> np.ndarray:
    return view.foot_contacts.astype(float)


@observation_term("foot_forces", lambda s: 3 * s.n_feet)
def foot_forces(view: StateView) -> np.ndarray:
    return view.foot_forces.reshape(view.n, -1)


class Observation:
    """One observation group: named terms concatenated in order.

    Args:
        sizes (ObsSizes): robot/goal/action sizes the terms depend on;
        parts (tuple[str, ...]): term names, see ``OBSERVATION_TERMS``;
        noise (dict[str, float], None): std of Gaussian noise added to a term on live states;
        scales (dict[str, float], None): factors a term is multiplied by (e.g. legged_gym's obs scales).
    """

    def __init__(
        self,
        sizes: ObsSizes,
        parts: tuple[str, ...] = DEFAULT_PARTS,
        noise: dict[str, float] | None = None,
        scales: dict[str, float] | None = None,
    ) -> None:
        for part in parts:
            if part not in OBSERVATION_TERMS:
                raise ValueError(
                    f"unknown observation parts {[p for p in parts if p not in OBSERVATION_TERMS]}; "
                    f"expected a subset of {list(OBSERVATION_TERMS.names())}"
                )
        noise = dict(noise or {})
        if set(noise) - set(parts) or any(not std >= 0.0 for std in noise.values()):
            raise ValueError(f"noise must map terms of this group {parts} to stds >= 0, got {noise}")
        scales = dict(scales or {})
        if set(scales) - set(parts):
            raise ValueError(
                f"scales name terms outside this group {parts}: {sorted(set(scales) - set(parts))}"
            )
        self.parts = tuple(parts)
        self.noise = noise
        self.scales = scales
        self._terms = [OBSERVATION_TERMS.get(part).compute for part in self.parts]
        self.slices: dict[str, slice] = {}
        start = 0
        for part in self.parts:
            size = OBSERVATION_TERMS.get(part).size(sizes)
            self.slices[part] = slice(start, start + size)
            start += size
        self.dim = start
        self.goal_dim = sizes.goal_dim
        self._blocks = [(self.slices[part], term) for part, term in zip(self.parts, self._terms)]
        self._scaled = [(self.slices[part], scale) for part, scale in scales.items()]

    def __call__(
        self, view: StateView, rngs: list[np.random.Generator] | None = None, active: np.ndarray | None = None
    ) -> np.ndarray:
        """(N, dim) observations of a view; noise is drawn from the worlds' ``rngs`` if given, only in
        the ``active`` worlds (all by default), so a world not stepped draws nothing and stays in step
        with a single env of its seed."""
        out = np.empty((view.n, self.dim))
        for block, term in self._blocks:
            out[:, block] = term(view)
        for block, scale in self._scaled:
            out[:, block] *= scale
        if rngs is not None and self.noise:
            for part, std in self.noise.items():
                block = self.slices[part]
                width = block.stop - block.start
                rows = range(view.n) if active is None else np.flatnonzero(active)
                for i in rows:
                    out[i, block] += rngs[i].normal(0.0, std, width)
        return out

    def mask(self, parts: tuple[str, ...]) -> np.ndarray:
        """Boolean mask over the observation that keeps the named parts (for discriminators)."""
        keep = np.zeros(self.dim, dtype=bool)
        for part in parts:
            if part not in self.slices:
                raise ValueError(f"observation has no part {part!r}; it has {list(self.parts)}")
            keep[self.slices[part]] = True
        return keep


def observation_sizes(robot: RobotSpec, goal_dim: int) -> ObsSizes:
    return ObsSizes(robot.n_joints, len(robot.feet), goal_dim, robot.n_joints, n_hands=len(robot.hand_bodies))

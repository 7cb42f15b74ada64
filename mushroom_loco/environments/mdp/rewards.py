"""Environment rewards: small named terms with weights, assembled into groups.

A term sees a ``RewardContext`` (the step's ``StateView`` plus absorbing flags, target and base
velocity, torques, dt) and returns (N,) values; a term may keep per-world state (feet air time)
and is reset per world. Groups (e.g. APEX's "task" and "imitation") sum their weighted terms; the
env's mushroom-rl reward is the sum over groups, and every group's and term's value goes to
``info`` (``reward_group_<g>``, ``reward_<term>``) so a multi-critic agent finds them.

The thesis's MDP has no reward (an MDP\\R: the discriminator supplies it), so the default is
no term at all.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from mushroom_loco.kinematics.view import StateView
from mushroom_loco.registry import Registry


@dataclass(frozen=True)
class RewardContext:
    """What a reward term may look at after one control step, (N, ...) arrays."""

    view: StateView  # states, actions, contacts, kinematics
    absorbing: np.ndarray  # (N,) bool
    base_velocity_xy: np.ndarray  # (N, 2) world frame
    target_velocity_xy: np.ndarray  # (N, 2) world frame, what the goal asks for
    torques: np.ndarray | None  # (N, n_actuators) actuator forces of the last substep
    dt: float  # control step in s
    active: np.ndarray  # (N,) bool, the worlds that stepped (stateful terms update only these)


def velocity_tracking_metric(target_velocity: np.ndarray, velocity: np.ndarray) -> float | np.ndarray:
    """exp(−‖v* − v‖²): the thesis's per-step evaluation metric (eq. 5.1), batched."""
    err = np.asarray(target_velocity) - velocity
    value = np.exp(-(err * err).sum(axis=-1))
    return float(value) if np.ndim(value) == 0 else value


class RewardTerm:
    """A reward term; stateless terms only implement ``__call__``."""

    def bind(self, n_worlds: int, n_feet: int) -> None:
        """Allocate per-world state."""

    def reset(self, worlds: np.ndarray) -> None:
        """Forget the state of ``worlds`` (their episode restarts)."""

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        raise NotImplementedError


class FunctionTerm(RewardTerm):
    def __init__(self, fn: Callable[[RewardContext], np.ndarray]) -> None:
        self._fn = fn

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        return self._fn(ctx)


class FeetAirTime(RewardTerm):
    """Σ_feet (t_air − threshold) at each touchdown (legged_gym's feet air time): rewards steps
    that stay in the air longer than ``threshold`` seconds, with ``command_threshold`` only while
    the commanded xy speed exceeds it. Keeps each foot's air time per world."""

    def __init__(self, threshold: float = 0.5, command_threshold: float | None = None) -> None:
        self.threshold, self.command_threshold = threshold, command_threshold
        self.air_time = np.zeros((0, 0))

    def bind(self, n_worlds: int, n_feet: int) -> None:
        self.air_time = np.zeros((n_worlds, n_feet))
        self._was_in_contact = np.ones((n_worlds, n_feet), dtype=bool)

    def reset(self, worlds: np.ndarray) -> None:
        self.air_time[worlds] = 0.0
        self._was_in_contact[worlds] = True

    def __call__(self, ctx: RewardContext) -> np.ndarray:
        active = ctx.active[:, None]
        contact = ctx.view.foot_contacts
        self.air_time += ctx.dt * active
        touchdown = contact & ~self._was_in_contact & active
        value = np.sum((self.air_time - self.threshold) * touchdown, axis=-1)
        if self.command_threshold is not None:  # APEX: only while asked to move
            value = value * (np.linalg.norm(ctx.view.goal[:, :2], axis=-1) > self.command_threshold)
        self.air_time[contact & active] = 0.0
        self._was_in_contact = np.where(active, contact, self._was_in_contact)
        return value


def _velocity_tracking(ctx: RewardContext) -> np.ndarray:
    return velocity_tracking_metric(ctx.target_velocity_xy, ctx.base_velocity_xy)


def _velocity_tracking_sharp(ctx: RewardContext) -> np.ndarray:
    """exp(−‖v* − v‖² / 0.25), legged_gym's kernel: standing still on a 0.5 m/s goal earns 0.35
    of it, not the 0.77 the thesis metric's exp(−‖·‖²) gives, so a task reward built on it pays to walk."""
    error = np.sum(np.square(ctx.target_velocity_xy - ctx.base_velocity_xy), axis=-1)
    return np.exp(-error / 0.25)


def _alive(ctx: RewardContext) -> np.ndarray:
    return 1.0 - np.asarray(ctx.absorbing, dtype=float)


def _action_magnitude(ctx: RewardContext) -> np.ndarray:
    """‖a‖² of the normalized action; give it a negative weight to penalize effort."""
    return np.sum(np.square(ctx.view.action), axis=-1)


def _action_rate(ctx: RewardContext) -> np.ndarray:
    """‖a_t − a_{t−1}‖²; negative weight penalizes jerky actions."""
    return np.sum(np.square(ctx.view.action - ctx.view.previous_action), axis=-1)


def _torques(ctx: RewardContext) -> np.ndarray:
    """‖τ‖² of the actuator forces; negative weight penalizes effort."""
    if ctx.torques is None:
        raise ValueError("the torques term needs a live env")
    return np.sum(np.square(ctx.torques), axis=-1)


REWARD_TERMS: Registry[Callable[..., RewardTerm]] = Registry("reward term")
REWARD_TERMS.register("velocity_tracking", lambda: FunctionTerm(_velocity_tracking))
REWARD_TERMS.register("velocity_tracking_sharp", lambda: FunctionTerm(_velocity_tracking_sharp))
REWARD_TERMS.register("alive", lambda: FunctionTerm(_alive))
REWARD_TERMS.register("action_magnitude", lambda: FunctionTerm(_action_magnitude))
REWARD_TERMS.register("action_rate", lambda: FunctionTerm(_action_rate))
REWARD_TERMS.register("torques", lambda: FunctionTerm(_torques))
REWARD_TERMS.register("feet_air_time", FeetAirTime)

WeightSpec = float | tuple[float, dict]


class Reward:
    """Reward groups of weighted terms, e.g. ``Reward({"velocity_tracking": 1.0, "alive": 0.1})``
    (one group, "task") or ``Reward(groups={"task": {...}, "imitation": {...}})``.

    A weight is a float or ``(weight, {parameter: value})`` for a term with parameters.
    """

    def __init__(
        self,
        weights: dict[str, WeightSpec] | None = None,
        groups: dict[str, dict[str, WeightSpec]] | None = None,
    ) -> None:
        if weights and groups:
            raise ValueError("pass either weights (one group) or groups, not both")
        groups = {"task": dict(weights)} if weights else {g: dict(t) for g, t in (groups or {}).items()}
        unknown = sorted({t for terms in groups.values() for t in terms} - set(REWARD_TERMS))
        if unknown:
            raise ValueError(f"unknown reward terms {unknown}; expected some of {sorted(REWARD_TERMS)}")
        names = [t for terms in groups.values() for t in terms]
        if len(names) != len(set(names)):
            raise ValueError(f"a reward term may appear in one group only, got {groups}")
        self.groups: dict[str, dict[str, float]] = {}
        self.terms: dict[str, RewardTerm] = {}
        for group, terms in groups.items():
            self.groups[group] = {}
            for name, spec in terms.items():
                weight, params = spec if isinstance(spec, tuple) else (spec, {})
                self.groups[group][name] = float(weight)
                self.terms[name] = REWARD_TERMS.get(name)(**params)
        self.weights = {name: w for terms in self.groups.values() for name, w in terms.items()}

    def bind(self, n_worlds: int, n_feet: int) -> None:
        for term in self.terms.values():
            term.bind(n_worlds, n_feet)

    def reset(self, worlds: np.ndarray) -> None:
        for term in self.terms.values():
            term.reset(worlds)

    def __call__(self, ctx: RewardContext) -> tuple[np.ndarray, dict[str, np.ndarray], dict[str, np.ndarray]]:
        """(total (N,), per-group totals, per-term values)."""
        values = {name: self.terms[name](ctx) for name in self.weights}
        group_totals = {
            group: sum(weight * values[name] for name, weight in terms.items())
            for group, terms in self.groups.items()
        }
        total = sum(group_totals.values())
        return total, group_totals, values

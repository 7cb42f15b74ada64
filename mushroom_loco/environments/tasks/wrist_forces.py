"""External wrist forces with a curriculum (MAP, §3.2 eq. 4-6 and §4): box-carrying loads.

``WristForces`` is a hook that pushes on the wrist bodies of a humanoid through
``data.xfrc_applied[body, :3]`` (world frame; MuJoCo applies it at the body's centre of mass), in
every world on its own random stream. Two processes:

- ``mode="random"`` (eq. 4-5): f_t = f_{t-1} + f_new · 1[u < p], f_new ~ U(-1, 1)³ ⊙ s(t), one
  draw per world and wrist per control step, f reset to 0 at each episode reset. Eq. 4 alone is an
  unbounded random walk (its spread grows like √t); by default each component is clipped to the
  curriculum's current |s(t)| (``bound="scale"``), ``bound=None`` keeps the literal walk.
- ``mode="constant"`` (§4: "forces remain constant within each episode, but maximum magnitude
  increases across episodes as the curriculum progresses"): f = s(t) (``draw="fixed"``) or
  U(0, 1) · s(t) (``draw="uniform"``) drawn at each reset and held for the episode.

s(t) is ``ForceCurriculum.scale`` of the training progress (eq. 6: zero until ``start``, then a
linear ramp to s_max over ``ramp`` iterations). The current forces are published in
``worlds.hook_state["wrist_forces"]`` ((N, n_bodies, 3), N) for metrics and observation terms.
``test_forces`` replaces the trained process for evaluation (a fixed vector or a random process
of a given scale, independent of the curriculum). The forces live in ``MjData.xfrc_applied``,
which ``mjSTATE_INTEGRATION`` carries, so a pickled worlds object resumes with them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mushroom_loco.environments.mdp.hooks import Hook

if TYPE_CHECKING:
    from mushroom_loco.environments.core.worlds import LocoWorlds

# MAP §4's force configurations, N, world frame (x, y, z); their "[10, 10, 30] N" is taken downward.
CONFIGURATIONS: dict[str, tuple[float, float, float]] = {
    "none": (0.0, 0.0, 0.0),
    "down30": (0.0, 0.0, -30.0),  # constant light: a 3 kg box
    "down100": (0.0, 0.0, -100.0),  # constant heavy: a 10 kg box
    "multi": (10.0, 10.0, -30.0),  # multi-directional, against single-axis overcompensation
}

MODES = ("random", "constant")
DRAWS = ("fixed", "uniform")
COUNTERS = ("iteration", "global_step")


def force_vector(value: str | np.ndarray | tuple | list, option: str = "s_max") -> np.ndarray:
    """A configuration name or a (3,) / (n_bodies, 3) finite array of forces in N."""
    if isinstance(value, str):
        if value not in CONFIGURATIONS:
            raise ValueError(
                f"unknown {option} configuration {value!r}; expected one of {sorted(CONFIGURATIONS)}"
            )
        value = CONFIGURATIONS[value]
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{option} must be an array of forces in N, got {value!r}") from None
    if array.ndim not in (1, 2) or array.shape[-1] != 3:
        raise ValueError(f"{option} must have shape (3,) or (n_bodies, 3), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{option} must be finite, got {array}")
    return array


class ForceCurriculum:
    """s(t) of MAP eq. 6: 0 for t < start, then min(1, (t − start) / ramp) · s_max.

    The min is element-wise on magnitudes, so a negative component (a downward force) grows toward
    its s_max as a positive one does. ``ramp=0`` steps to s_max at ``start``; ``kind="none"`` (see
    ``ForceCurriculum.none()``) is always s_max. ``counter`` names the ``TrainingProgress`` field
    that is t: "iteration" (eq. 6) or "global_step". The defaults are the paper's 3000 / 6000
    iterations (of 20 k); shorter trainings want shorter ones.
    """

    def __init__(
        self, start: int = 3000, ramp: int = 6000, kind: str = "linear", counter: str = "iteration"
    ) -> None:
        if kind not in ("linear", "none"):
            raise ValueError(f"ForceCurriculum kind must be 'linear' or 'none', got {kind!r}")
        if counter not in COUNTERS:
            raise ValueError(f"ForceCurriculum counter must be one of {COUNTERS}, got {counter!r}")
        if not (np.isfinite(start) and start >= 0):
            raise ValueError(f"ForceCurriculum start must be >= 0, got {start}")
        if not (np.isfinite(ramp) and ramp >= 0):
            raise ValueError(f"ForceCurriculum ramp must be >= 0, got {ramp}")
        self.start, self.ramp, self.kind, self.counter = start, ramp, kind, counter

    @classmethod
    def none(cls) -> ForceCurriculum:
        """No curriculum: s_max from iteration 0."""
        return cls(0, 0, kind="none")

    def fraction(self, t: float) -> float:
        """How far the ramp is, in [0, 1]."""
        if self.kind == "none":
            return 1.0
        if t < self.start:
            return 0.0
        if self.ramp == 0:
            return 1.0
        return float(min(1.0, (t - self.start) / self.ramp))

    def scale(self, t: float, s_max: np.ndarray | tuple | list) -> np.ndarray:
        """s(t) for the maximum force vector ``s_max`` (any shape)."""
        return self.fraction(t) * np.asarray(s_max, dtype=float)

    def at(self, progress) -> float:
        """``fraction`` at a ``TrainingProgress``."""
        return self.fraction(getattr(progress, self.counter))

    def __repr__(self) -> str:
        if self.kind == "none":
            return "ForceCurriculum.none()"
        return f"ForceCurriculum(start={self.start}, ramp={self.ramp}, counter={self.counter!r})"


@dataclass(frozen=True)
class ForceOverride:
    """Evaluation forces: ``mode`` and ``draw`` as ``WristForces``'s, with ``scale`` (N; (3,) or
    (n_bodies, 3), or a configuration name) in place of the curriculum's s(t)."""

    scale: str | tuple | np.ndarray
    mode: str = "constant"
    draw: str = "fixed"

    def __post_init__(self) -> None:
        force_vector(self.scale, "test_forces scale")
        if self.mode not in MODES:
            raise ValueError(f"test_forces mode must be one of {MODES}, got {self.mode!r}")
        if self.draw not in DRAWS:
            raise ValueError(f"test_forces draw must be one of {DRAWS}, got {self.draw!r}")


class WristForces(Hook):
    """World-frame forces on the wrist bodies, random (eq. 4-5) or constant per episode, under a
    force curriculum (eq. 6). See the module docstring for the processes.

    Args:
        s_max (str | array, "down30"): maximum force vector in N, (3,) for every body or
            (n_bodies, 3), or a name in ``CONFIGURATIONS``; e.g. (0, 0, -30) is 30 N down;
        mode (str, "random"): "random" (eq. 4-5, per control step) or "constant" (per episode);
        curriculum (ForceCurriculum | str | None, "paper"): s(t); "paper" is ForceCurriculum(3000,
            6000), "none" or None no curriculum (s_max from iteration 0);
        probability (float, 0.2): p of eq. 4, chance per step and body that an increment is added;
        bound (str | array | None, "scale"): random mode only: "scale" clips each component to the
            current |s(t)|, an array (N, broadcast to (n_bodies, 3)) to a fixed bound, None leaves
            eq. 4's walk unbounded;
        draw (str, "fixed"): constant mode only: "fixed" is exactly s(t), "uniform" U(0, 1) · s(t)
            (same direction, one magnitude factor per world, body and episode);
        bodies (tuple[str, ...], None): the bodies pushed (default: the robot's ``hand_bodies``);
        test_forces (ForceOverride | str | array, None): evaluation forces instead of the
            curriculum; a name or array is a constant fixed force (see ``set_test_forces``).

    Per-world draws come from ``worlds.rngs[i]`` only (world i of N equals one env seeded seed + i).
    The hook sets (does not add to) the force part of ``xfrc_applied`` of its bodies.
    """

    state_name = "wrist_forces"

    def __init__(
        self,
        s_max: str | np.ndarray | tuple = "down30",
        mode: str = "random",
        curriculum: ForceCurriculum | str | None = "paper",
        probability: float = 0.2,
        bound: str | np.ndarray | tuple | None = "scale",
        draw: str = "fixed",
        bodies: tuple[str, ...] | None = None,
        test_forces: ForceOverride | str | np.ndarray | tuple | None = None,
    ) -> None:
        self.s_max = force_vector(s_max, "s_max")
        if mode not in MODES:
            raise ValueError(f"WristForces mode must be one of {MODES}, got {mode!r}")
        if draw not in DRAWS:
            raise ValueError(f"WristForces draw must be one of {DRAWS}, got {draw!r}")
        if not (np.isfinite(probability) and 0.0 <= probability <= 1.0):
            raise ValueError(f"WristForces probability must lie in [0, 1], got {probability}")
        if isinstance(curriculum, str):
            if curriculum not in ("paper", "none"):
                raise ValueError(
                    f"WristForces curriculum must be 'paper', 'none', a ForceCurriculum or None, "
                    f"got {curriculum!r}"
                )
            curriculum = ForceCurriculum() if curriculum == "paper" else None
        elif curriculum is not None and not isinstance(curriculum, ForceCurriculum):
            raise ValueError(f"WristForces curriculum must be a ForceCurriculum or None, got {curriculum!r}")
        if isinstance(bound, str):
            if bound != "scale":
                raise ValueError(f"WristForces bound must be 'scale', an array or None, got {bound!r}")
        elif bound is not None:
            bound = np.abs(np.array(bound, dtype=float))
            if bound.ndim > 2 or not np.all(np.isfinite(bound)):
                raise ValueError(
                    f"WristForces bound must be a finite array broadcast to (n_bodies, 3), got {bound}"
                )
        if bodies is not None and len(bodies) == 0:
            raise ValueError("WristForces bodies must name at least one body")
        self.mode, self.draw, self.probability, self.bound = mode, draw, float(probability), bound
        self.curriculum = curriculum
        self.bodies = None if bodies is None else tuple(bodies)
        self._body_ids = np.zeros(0, dtype=int)  # set in bind
        self.test_forces: ForceOverride | None = None
        self.set_test_forces(test_forces)
        self.forces = np.zeros((0, 0, 3))

    # evaluation ---------------------------------------------------------------------------
    def set_test_forces(self, test_forces: ForceOverride | str | np.ndarray | tuple | None) -> None:
        """Use ``test_forces`` (None: back to the trained process). Constant forces take effect at
        each world's next reset; a random process draws its next increments at the new scale."""
        if test_forces is not None and not isinstance(test_forces, ForceOverride):
            test_forces = ForceOverride(test_forces)
        self.test_forces = test_forces
        self._test_scale = (
            None if test_forces is None else force_vector(test_forces.scale, "test_forces scale")
        )
        if test_forces is not None and len(self._body_ids):
            self._per_body(self._test_scale, "test_forces scale")

    # the process --------------------------------------------------------------------------
    def current_scale(self, worlds: LocoWorlds) -> np.ndarray:
        """(n_bodies, 3) s(t) at the worlds' training progress, or the test forces' scale."""
        if self._test_scale is not None:
            scale = self._test_scale
        elif self.curriculum is None:
            scale = self.s_max
        else:
            scale = self.curriculum.scale(getattr(worlds.progress, self.curriculum.counter), self.s_max)
        return self._per_body(scale, "scale")

    @property
    def _mode(self) -> str:
        return self.mode if self.test_forces is None else self.test_forces.mode

    @property
    def _draw(self) -> str:
        return self.draw if self.test_forces is None else self.test_forces.draw

    def bind(self, worlds: LocoWorlds) -> None:
        bodies = self.bodies if self.bodies is not None else tuple(worlds.robot.hand_bodies)
        if not bodies:
            raise ValueError(f"WristForces needs bodies: robot {worlds.robot.name!r} has no hand_bodies")
        self._body_ids = np.array([worlds.model.body(name).id for name in bodies])
        self.body_names = bodies
        self._per_body(self.s_max, "s_max")  # shape check against the bodies
        if isinstance(self.bound, np.ndarray):
            self._per_body(self.bound, "bound")
        if self._test_scale is not None:
            self._per_body(self._test_scale, "test_forces scale")
        self.forces = np.zeros((worlds.n_worlds, len(bodies), 3))
        worlds.hook_state[self.state_name] = self.forces

    def _per_body(self, value: np.ndarray, option: str) -> np.ndarray:
        n = len(self._body_ids)
        value = np.asarray(value, dtype=float)
        try:
            return np.broadcast_to(value, (n, 3))
        except ValueError:
            raise ValueError(
                f"{option} of shape {value.shape} does not fit {n} bodies (need (3,) or ({n}, 3))"
            ) from None

    def on_reset(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        if self._mode == "random":
            self.forces[ids] = 0.0
        else:
            scale = self.current_scale(worlds)
            for i in ids:
                if self._draw == "uniform":
                    self.forces[i] = worlds.rngs[i].random((len(scale), 1)) * scale
                else:
                    self.forces[i] = scale
        self._apply(worlds, ids)

    def after_step(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        if self._mode != "random":
            return
        scale = self.current_scale(worlds)
        n = len(scale)
        if isinstance(self.bound, str):
            limit = np.abs(scale)
        elif self.bound is None:
            limit = None
        else:
            limit = self._per_body(self.bound, "bound")
        for i in ids:
            draws = worlds.rngs[i].random((n, 4))  # u, then U(0, 1)³ mapped to U(-1, 1)³
            change = (draws[:, :1] < self.probability) * (2.0 * draws[:, 1:] - 1.0) * scale
            force = self.forces[i] + change
            self.forces[i] = force if limit is None else np.clip(force, -limit, limit)
        self._apply(worlds, ids)

    def _apply(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        for i in ids:
            worlds.datas[i].xfrc_applied[self._body_ids, :3] = self.forces[i]

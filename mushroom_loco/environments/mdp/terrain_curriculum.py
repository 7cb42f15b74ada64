"""Worlds on a terrain grid: each world placed on its own tile at every reset, promoted to a harder
row when it walked far, demoted when it walked less than half of what it was commanded to (the
curriculum of legged_gym's terrain grid), and the height scan observation term.

A ``TerrainCurriculum`` hook owns each world's tile (its level = row of difficulty, its type =
column); its state (levels, the distances of the running episodes) pickles with the env, so a
resumed run continues with the same levels. The levels are published as ``"terrain_levels"``.

Term (``OBSERVATION_TERMS``):
  height_scan   the ground's height relative to the base at a grid of points around it, in the
                heading frame (``SCAN_POINTS``: 11 × 11 at 0.1 m, a 1 m square), clipped to ±1 m (121)
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mushroom_loco.environments.mdp.hooks import Hook
from mushroom_loco.environments.mdp.observation import observation_term
from mushroom_loco.environments.mdp.terrain import Terrain, TerrainConfig, generate_terrain
from mushroom_loco.kinematics.view import StateView

if TYPE_CHECKING:
    from mushroom_loco.environments.core.worlds import LocoWorlds

_AXIS = np.linspace(-0.5, 0.5, 11)
SCAN_POINTS = np.stack(np.meshgrid(_AXIS, _AXIS, indexing="ij"), axis=-1).reshape(-1, 2)  # heading frame, m


@observation_term("height_scan", lambda s: len(SCAN_POINTS))
def height_scan(view: StateView) -> np.ndarray:
    """Ground height minus base height at ``SCAN_POINTS`` around the base (heading frame): −0.3 or so
    under a standing quadruped on flat ground, larger before a step up. Flat ground without a
    terrain reads z = 0."""
    base = view.qpos[:, view.layout.base_pos]
    yaw = view.rpy[:, 2]
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    x = base[:, None, 0] + c * SCAN_POINTS[None, :, 0] - s * SCAN_POINTS[None, :, 1]
    y = base[:, None, 1] + s * SCAN_POINTS[None, :, 0] + c * SCAN_POINTS[None, :, 1]
    terrain = view.terrain
    ground = np.zeros_like(x) if terrain is None else terrain.height_at(np.stack([x, y], axis=-1))
    return np.clip(ground - base[:, 2:3], -1.0, 1.0)


class TerrainCurriculum(Hook):
    """Places world i on tile (level_i, type_i) at every reset (its start state's xy at the tile's
    centre, its height above the platform kept) and moves its level by the episode
    that just ended: up one row if it walked more than half a tile from the tile's centre, down
    one if it walked less than ``demote_fraction`` of the distance its commands asked for.

    Args:
        max_initial_level (int, 0): first levels are drawn uniformly from 0 .. this;
        curriculum (bool, True): False keeps every world on its first tile (evaluation);
        demote_fraction (float, 0.5): the share of the commanded distance below which a world moves down;
        owed_distance (str, "elapsed"): the commanded distance a world is judged by: "elapsed", what
            its commands asked for while the episode ran; "horizon", their mean speed over the whole
            horizon (legged_gym's: an episode cut short by a fall still owes the full distance);
        past_top (str, "stay"): a world promoted past the hardest row "stay"s on it, or goes to a
            "random" row below it (legged_gym's).
    """

    OWED_DISTANCES = ("elapsed", "horizon")
    PAST_TOP = ("stay", "random")

    def __init__(
        self,
        max_initial_level: int = 0,
        curriculum: bool = True,
        demote_fraction: float = 0.5,
        owed_distance: str = "elapsed",
        past_top: str = "stay",
    ) -> None:
        if max_initial_level < 0 or not 0.0 < demote_fraction <= 1.0:
            raise ValueError(
                f"TerrainCurriculum needs max_initial_level >= 0 and 0 < demote_fraction <= 1, "
                f"got {max_initial_level} and {demote_fraction}"
            )
        if owed_distance not in self.OWED_DISTANCES or past_top not in self.PAST_TOP:
            raise ValueError(
                f"TerrainCurriculum needs owed_distance in {self.OWED_DISTANCES} and past_top in "
                f"{self.PAST_TOP}, got {owed_distance!r} and {past_top!r}"
            )
        self.max_initial_level, self.curriculum, self.demote_fraction = (
            max_initial_level,
            curriculum,
            demote_fraction,
        )
        self.owed_distance, self.past_top = owed_distance, past_top

    def bind(self, worlds: LocoWorlds) -> None:
        terrain = worlds.terrain
        if terrain is None:
            raise ValueError("TerrainCurriculum needs an env with a terrain (WorldPieces.terrain)")
        self.terrain = terrain
        n = worlds.n_worlds
        top = min(self.max_initial_level, terrain.n_levels - 1)
        self.levels = np.array([worlds.rngs[i].integers(top + 1) for i in range(n)], dtype=int)
        self.types = np.arange(n) % terrain.n_types
        self.start = np.zeros((n, 2))
        self.last = np.zeros((n, 2))  # where each world stood after its last step
        self.commanded = np.zeros(n)  # metres the commands of the running episode asked for
        self.elapsed = np.zeros(n)  # seconds the running episode has lasted
        self.horizon_s = worlds.horizon * worlds.dt
        self.walked_episode = np.zeros(n, dtype=bool)  # a world that has run an episode since binding
        self._xy = worlds.layout.base_pos[:2]
        self._z = int(worlds.layout.base_pos[2])
        worlds.hook_state["terrain_levels"] = self.levels

    def __setstate__(self, state: dict) -> None:
        """Curricula pickled before ``owed_distance`` and ``past_top`` existed resume as they ran."""
        state.setdefault("owed_distance", "elapsed")
        state.setdefault("past_top", "stay")
        if "levels" in state:
            state.setdefault("elapsed", np.zeros(len(state["levels"])))
        self.__dict__.update(state)

    def on_reset(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        if self.curriculum:
            self._move(worlds, ids)
        centres = self.terrain.tile_center(self.levels[ids], self.types[ids])
        ground = self.terrain.height_at(centres)
        given = getattr(worlds, "given_start", np.zeros(worlds.n_worlds, dtype=bool))
        for k, i in enumerate(ids):
            if given[i]:  # a state given to reset is used as it is, wherever it stands
                continue
            data = worlds.datas[i]
            data.qpos[self._xy] = centres[k]  # the start state moved onto its tile's platform
            data.qpos[self._z] += ground[k]
        worlds.refresh(ids)
        self.start[ids] = self.last[ids] = worlds.qpos[ids][:, self._xy]
        self.commanded[ids] = 0.0
        self.elapsed[ids] = 0.0
        self.walked_episode[ids] = True

    def after_step(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        self.commanded[ids] += np.linalg.norm(worlds.target_velocity[ids, :2], axis=1) * worlds.dt
        self.elapsed[ids] += worlds.dt
        self.last[ids] = worlds.qpos[ids][:, self._xy]

    def _move(self, worlds: LocoWorlds, ids: np.ndarray) -> None:
        """The levels after the episodes of worlds ``ids`` ended (before they are placed again)."""
        ran = ids[self.walked_episode[ids]]
        if not len(ran):
            return
        walked = np.linalg.norm(self.last[ran] - self.start[ran], axis=1)
        owed = self.commanded[ran]
        if self.owed_distance == "horizon":
            owed = owed / np.maximum(self.elapsed[ran], 1e-9) * self.horizon_s
        up = walked > 0.5 * self.terrain.config.tile_size
        down = ~up & (walked < self.demote_fraction * owed)
        levels = self.levels[ran] + up - down
        top = self.terrain.n_levels - 1
        if self.past_top == "random":
            for k in np.flatnonzero(levels > top):
                levels[k] = worlds.rngs[ran[k]].integers(top + 1)
        self.levels[ran] = np.clip(levels, 0, top)

    def mean_level(self) -> float:
        return float(self.levels.mean())


TERRAIN_PRESETS: dict[str, TerrainConfig] = {
    "rough": TerrainConfig(types=("rough",)),
    "slopes": TerrainConfig(types=("slope_up", "slope_down")),
    "stairs": TerrainConfig(types=("stairs_up", "stairs_down")),
    "mixed": TerrainConfig(),
}


# legged_gym's curriculum as the APEX authors' code runs it (max_init_terrain_level 5 of 10 rows)
LEGGED_GYM_CURRICULUM = dict(max_initial_level=5, owed_distance="horizon", past_top="random")


def terrain_option(
    terrain: str | TerrainConfig | Terrain | None,
    curriculum: bool = True,
    max_initial_level: int = 0,
    tracking: bool = False,
    **curriculum_options,
) -> tuple[Terrain | None, tuple[Hook, ...]]:
    """(Terrain or None, hooks) of a task's ``terrain`` option: None (flat ground), a preset name
    of ``TERRAIN_PRESETS``, a ``TerrainConfig`` or a generated ``Terrain``. ``tracking``: the task
    tracks a clip in the world, which terrain refuses (the clip's root positions are flat-ground ones);
    ``curriculum_options``: further ``TerrainCurriculum`` arguments (``LEGGED_GYM_CURRICULUM``)."""
    if terrain is None:
        return None, ()
    if tracking:
        raise ValueError(
            "tracking compares root positions with the clip's flat-ground ones; it does not run on "
            "terrain yet (pass tracking=False)"
        )
    if isinstance(terrain, str):
        if terrain not in TERRAIN_PRESETS:
            raise ValueError(
                f"unknown terrain {terrain!r}; expected one of {sorted(TERRAIN_PRESETS)}, "
                "a TerrainConfig or None"
            )
        terrain = TERRAIN_PRESETS[terrain]
    if isinstance(terrain, TerrainConfig):
        terrain = generate_terrain(terrain)
    if not isinstance(terrain, Terrain):
        raise ValueError(
            f"terrain must be None, a preset name, a TerrainConfig or a Terrain, got {terrain!r}"
        )
    return terrain, (TerrainCurriculum(max_initial_level, curriculum, **curriculum_options),)

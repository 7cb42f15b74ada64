"""Curriculum terrain: one height field holding a grid of square tiles for many worlds.

Layout: levels (rising difficulty) run along +x, terrain types along +y. Tile (level k, type j)
covers x in [x0 + k·T, x0 + (k+1)·T], y in [y0 + j·T, y0 + (j+1)·T] with T = ``tile_size`` and
(x0, y0) the grid's corner just inside the flat ``border``; the whole height field, border
included, is centred at world (0, 0). Level k has difficulty k / (n_levels - 1) (0 for a single
level); every range ``(easy, hard)`` of the config is interpolated linearly in it.

Heights are sampled every ``resolution`` metres, on the tile corners too: neighbouring tiles
share their edge samples. Every tile is shifted so its outermost ring of samples is at height 0,
so tiles join without cliffs; the flat ``platform`` square at the tile centre (the spawn point)
therefore sits at 0 for flat, rough, obstacles and stepping stones, below 0 for slope_up /
stairs_up (a pit one climbs out of) and above 0 for slope_down / stairs_down (a hill).
Use :meth:`Terrain.height_at` at :meth:`Terrain.tile_center` for the spawn height.

Types and the config fields they read (per tile, relative to its platform):

- ``flat``: zeros.
- ``rough``: uniform noise of peak-to-peak ``rough_amplitude`` on a 0.25 m grid, bilinearly
  interpolated (walkable, zero mean), faded to 0 over one noise cell at the platform and the edge.
- ``slope_up`` / ``slope_down``: a pyramid rising / falling with ``slope`` (rise over run) from the
  platform's edge out to the tile's edge.
- ``stairs_up`` / ``stairs_down``: concentric square steps of tread ``step_width``, each
  ``step_height`` above / below the previous, from the platform out to the edge (the last tread
  may be narrower when the widths do not divide). Risers are vertical at the sample grid.
- ``obstacles``: 20 blocks per 64 m² with sides uniform in 0.4-2 m, raised or sunk (even odds)
  by uniform(½, 1) × ``obstacle_height``, so every block counts at its level; blocks overlap
  freely, the platform and the edge ring are kept clear.
- ``stepping_stones``: square stones of side ``stone_size`` with gaps ``stone_gap`` between them
  over pits ``STONE_PIT_DEPTH`` deep; the lattice is mirrored about the tile centre so a gap rings
  the platform; a flat rim one stone wide runs along the tile's edge. Gaps narrower than the
  resolution are lost in the sampling.

Random tiles (rough, obstacles) draw from a generator seeded with (seed, level, type column), so a
seed gives identical heights. :func:`add_to_spec` turns the floor plane of an ``MjSpec`` into the
height field.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

TERRAIN_TYPES: tuple[str, ...] = (
    "flat",
    "rough",
    "slope_up",
    "slope_down",
    "stairs_up",
    "stairs_down",
    "obstacles",
    "stepping_stones",
)
STONE_PIT_DEPTH = 1.0  # m, depth of the pits between stepping stones
HFIELD_BASE = 0.1  # m, depth of the box MuJoCo puts below the height field's lowest point
_ROUGH_CELL = 0.25  # m, spacing of the rough noise before interpolation
_OBSTACLES_PER_M2 = 20.0 / 64.0
_OBSTACLE_SIDES = (0.4, 2.0)  # m
_FLAT_ELEVATION = 1e-6  # m, MuJoCo needs elevation_z > 0 even for a flat field
_EPS = 1e-9

_RANGE_FIELDS = ("rough_amplitude", "slope", "step_height", "obstacle_height", "stone_gap")


@dataclass(frozen=True)
class TerrainConfig:
    """What to build; ranges are (difficulty 0, difficulty 1) and checked on construction."""

    types: tuple[str, ...] = ("rough", "slope_up", "slope_down", "stairs_up", "stairs_down", "obstacles")
    n_levels: int = 10
    tile_size: float = 8.0  # m, side of the square tiles
    resolution: float = 0.05  # m between height samples; must divide tile_size and border
    border: float = 0.0  # m of flat ground around the grid
    rough_amplitude: tuple[float, float] = (0.01, 0.10)  # m, peak-to-peak
    slope: tuple[float, float] = (0.0, 0.55)  # rise over run
    step_height: tuple[float, float] = (0.02, 0.18)  # m
    step_width: float = 0.30  # m, tread
    obstacle_height: tuple[float, float] = (0.02, 0.15)  # m, largest |block height|
    stone_gap: tuple[float, float] = (0.02, 0.20)  # m between stepping stones
    stone_size: float = 0.40  # m, side of a stone
    platform: float = 2.0  # m, side of the flat spawn square at each tile's centre
    seed: int = 0

    def __post_init__(self) -> None:
        if isinstance(self.types, str):
            raise _bad("types", "a tuple of type names, not a string", self.types)
        object.__setattr__(self, "types", tuple(self.types))
        if not self.types:
            raise _bad("types", "at least one terrain type", self.types)
        for name in self.types:
            if name not in TERRAIN_TYPES:
                raise _bad("types", f"names from {TERRAIN_TYPES}; unknown terrain type", name)
        _check_int(self, "n_levels", minimum=1)
        _check_int(self, "seed", minimum=0)
        for name in ("tile_size", "resolution", "step_width", "stone_size"):
            _check_number(self, name, positive=True)
        for name in ("border", "platform"):
            _check_number(self, name, positive=False)
        for name in _RANGE_FIELDS:
            value = getattr(self, name)
            try:
                pair = tuple(float(v) for v in value)
            except (TypeError, ValueError):
                pair = ()
            if len(pair) != 2 or not all(np.isfinite(v) and v >= 0 for v in pair):
                raise _bad(name, "a pair (easy, hard) of finite numbers >= 0", value)
            object.__setattr__(self, name, pair)
        for name in ("tile_size", "border"):
            if not _is_multiple(getattr(self, name), self.resolution):
                raise _bad(name, f"a multiple of resolution ({self.resolution})", getattr(self, name))
        if self.platform > self.tile_size:
            raise _bad("platform", f"at most tile_size ({self.tile_size})", self.platform)

    def difficulty(self, level: int) -> float:
        """Difficulty of a level row, in [0, 1]."""
        return level / (self.n_levels - 1) if self.n_levels > 1 else 0.0

    def at(self, name: str, difficulty: float) -> float:
        """A range field interpolated at a difficulty."""
        easy, hard = getattr(self, name)
        return easy + difficulty * (hard - easy)


def _bad(name: str, expected: str, value: object) -> ValueError:
    return ValueError(f"TerrainConfig.{name}: expected {expected}, got {value!r}")


def _check_int(config: TerrainConfig, name: str, minimum: int) -> None:
    value = getattr(config, name)
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise _bad(name, f"an integer >= {minimum}", value)


def _check_number(config: TerrainConfig, name: str, positive: bool) -> None:
    value = getattr(config, name)
    ok = isinstance(value, int | float | np.number) and not isinstance(value, bool) and np.isfinite(value)
    if not ok or (value <= 0 if positive else value < 0):
        raise _bad(name, f"a finite number {'> 0' if positive else '>= 0'}", value)


def _is_multiple(value: float, step: float) -> bool:
    ratio = value / step
    return abs(ratio - round(ratio)) < 1e-6


@dataclass(frozen=True)
class Terrain:
    """The sampled heights (row = y, column = x) and where they lie in the world."""

    heights: np.ndarray
    resolution: float
    origin: tuple[float, float]  # world (x, y) of heights[0, 0]
    config: TerrainConfig = field(repr=False)

    @property
    def n_levels(self) -> int:
        return self.config.n_levels

    @property
    def n_types(self) -> int:
        return len(self.config.types)

    @property
    def _grid_corner(self) -> np.ndarray:
        """World xy of the corner of tile (0, 0), just inside the border."""
        return np.asarray(self.origin) + self.config.border

    def tile_center(self, level: np.ndarray | int, type_index: np.ndarray | int) -> np.ndarray:
        """World xy (..., 2) of the centres of tiles (level, type_index), the spawn points."""
        level, type_index = np.broadcast_arrays(np.asarray(level), np.asarray(type_index))
        if np.any((level < 0) | (level >= self.n_levels)):
            raise ValueError(f"tile_center: expected levels in [0, {self.n_levels - 1}], got {level}")
        if np.any((type_index < 0) | (type_index >= self.n_types)):
            n = self.n_types - 1
            raise ValueError(f"tile_center: expected type indices in [0, {n}], got {type_index}")
        ij = np.stack([level, type_index], axis=-1).astype(np.float64)
        return self._grid_corner + (ij + 0.5) * self.config.tile_size

    def tile_of(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(level, type_index) of the tiles under world points (..., 2), clipped to the grid."""
        cell = np.floor((np.asarray(xy, dtype=np.float64) - self._grid_corner) / self.config.tile_size)
        level = np.clip(cell[..., 0], 0, self.n_levels - 1).astype(np.int64)
        type_index = np.clip(cell[..., 1], 0, self.n_types - 1).astype(np.int64)
        return level, type_index

    def height_at(self, xy: np.ndarray) -> np.ndarray:
        """Bilinear height (...) at world points (..., 2); outside the grid, the nearest edge's."""
        xy = np.asarray(xy, dtype=np.float64)
        return _bilinear(self.heights, (xy - np.asarray(self.origin)) / self.resolution)

    def hfield(self) -> tuple[np.ndarray, tuple[float, float, float, float], tuple[float, float, float]]:
        """(data in [0, 1] (n_y, n_x), MuJoCo hfield size, geom position) reproducing `heights`.

        MuJoCo puts data row 0 at y = pos_y - radius_y, spreads the ncol samples over
        [pos_x - radius_x, pos_x + radius_x] and lifts them to pos_z + data * elevation_z.
        """
        n_y, n_x = self.heights.shape
        low, high = float(self.heights.min()), float(self.heights.max())
        elevation = high - low if high - low > _FLAT_ELEVATION else _FLAT_ELEVATION
        data = (self.heights - low) / elevation
        radius_x, radius_y = (n_x - 1) * self.resolution / 2, (n_y - 1) * self.resolution / 2
        pos = (self.origin[0] + radius_x, self.origin[1] + radius_y, low)
        return data, (radius_x, radius_y, elevation, HFIELD_BASE), pos


def _bilinear(grid: np.ndarray, ij: np.ndarray) -> np.ndarray:
    """Bilinear lookup of `grid` (rows = second coordinate) at fractional (column, row) indices."""
    n_rows, n_cols = grid.shape
    col = np.clip(ij[..., 0], 0, n_cols - 1)
    row = np.clip(ij[..., 1], 0, n_rows - 1)
    c0 = np.minimum(np.floor(col).astype(np.int64), max(n_cols - 2, 0))
    r0 = np.minimum(np.floor(row).astype(np.int64), max(n_rows - 2, 0))
    c1, r1 = np.minimum(c0 + 1, n_cols - 1), np.minimum(r0 + 1, n_rows - 1)
    tc, tr = col - c0, row - r0
    bottom = grid[r0, c0] * (1 - tc) + grid[r0, c1] * tc
    top = grid[r1, c0] * (1 - tc) + grid[r1, c1] * tc
    return bottom * (1 - tr) + top * tr


# --- tiles: each maps local coordinates (u = x, v = y from the tile centre) to heights relative
# to the platform; `_seat` then moves the edge ring to 0.


def _flat(u, v, d, config, difficulty, rng) -> np.ndarray:
    return np.zeros_like(d)


def _rough(u, v, d, config, difficulty, rng) -> np.ndarray:
    amplitude, half = config.at("rough_amplitude", difficulty), config.tile_size / 2
    n_coarse = max(2, round(config.tile_size / _ROUGH_CELL)) + 1
    cell = config.tile_size / (n_coarse - 1)
    coarse = rng.uniform(-amplitude / 2, amplitude / 2, size=(n_coarse, n_coarse))
    noise = _bilinear(coarse, np.stack([u + half, v + half], axis=-1) / cell)
    fade = np.clip((d - config.platform / 2) / cell, 0, 1) * np.clip((half - d) / cell, 0, 1)
    return noise * fade


def _slope(sign: float):
    def tile(u, v, d, config, difficulty, rng) -> np.ndarray:
        return sign * config.at("slope", difficulty) * np.maximum(d - config.platform / 2, 0.0)

    return tile


def _stairs(sign: float):
    def tile(u, v, d, config, difficulty, rng) -> np.ndarray:
        step = np.ceil((d - config.platform / 2) / config.step_width - _EPS)
        return sign * config.at("step_height", difficulty) * np.maximum(step, 0.0)

    return tile


def _obstacles(u, v, d, config, difficulty, rng) -> np.ndarray:
    height, half = config.at("obstacle_height", difficulty), config.tile_size / 2
    n_blocks = max(1, round(_OBSTACLES_PER_M2 * config.tile_size**2))
    centres = rng.uniform(-half, half, size=(n_blocks, 2))
    sides = rng.uniform(*_OBSTACLE_SIDES, size=(n_blocks, 2))
    heights = rng.choice([-1.0, 1.0], size=n_blocks) * rng.uniform(height / 2, height, size=n_blocks)
    out = np.zeros_like(d)
    for (cx, cy), (sx, sy), h in zip(centres, sides, heights):
        out[(np.abs(u - cx) <= sx / 2) & (np.abs(v - cy) <= sy / 2)] = h
    out[d <= config.platform / 2 + _EPS] = 0.0
    return out


def _stepping_stones(u, v, d, config, difficulty, rng) -> np.ndarray:
    gap, size = config.at("stone_gap", difficulty), config.stone_size
    pitch, first = size + gap, config.platform / 2 + gap  # the first stone starts one gap out

    def on_stone(w: np.ndarray) -> np.ndarray:
        return np.mod(np.abs(w) - first + _EPS, pitch) <= size + 2 * _EPS

    out = np.where(on_stone(u) & on_stone(v), 0.0, -STONE_PIT_DEPTH)
    out[(d <= config.platform / 2 + _EPS) | (d >= config.tile_size / 2 - size - _EPS)] = 0.0
    return out


_TILES = {
    "flat": _flat,
    "rough": _rough,
    "slope_up": _slope(+1.0),
    "slope_down": _slope(-1.0),
    "stairs_up": _stairs(+1.0),
    "stairs_down": _stairs(-1.0),
    "obstacles": _obstacles,
    "stepping_stones": _stepping_stones,
}


def _seat(relative: np.ndarray) -> np.ndarray:
    """Shift a tile so its edge ring (level by construction) is at 0, the seam to its neighbours."""
    tile = relative - relative[0, 0]
    tile[[0, -1], :] = 0.0
    tile[:, [0, -1]] = 0.0
    return tile


def generate_terrain(config: TerrainConfig = TerrainConfig()) -> Terrain:
    """Build the tile grid of `config`, levels along +x and types along +y, centred at (0, 0)."""
    res = config.resolution
    n_tile, n_border = round(config.tile_size / res), round(config.border / res)
    n_x = config.n_levels * n_tile + 2 * n_border + 1
    n_y = len(config.types) * n_tile + 2 * n_border + 1
    heights = np.zeros((n_y, n_x))
    local = (np.arange(n_tile + 1) - n_tile / 2) * res
    u, v = np.meshgrid(local, local)  # u along x (columns), v along y (rows)
    d = np.maximum(np.abs(u), np.abs(v))  # square distance from the tile centre
    for level in range(config.n_levels):
        difficulty = config.difficulty(level)
        for column, name in enumerate(config.types):
            rng = np.random.default_rng([config.seed, level, column])
            tile = _seat(_TILES[name](u, v, d, config, difficulty, rng))
            x0, y0 = n_border + level * n_tile, n_border + column * n_tile
            heights[y0 : y0 + n_tile + 1, x0 : x0 + n_tile + 1] = tile
    origin = (-(n_x - 1) * res / 2, -(n_y - 1) * res / 2)
    return Terrain(heights=heights, resolution=res, origin=origin, config=config)


def add_to_spec(terrain: Terrain, spec: Any, floor_name: str = "floor") -> None:
    """Turn the plane geom `floor_name` of an ``mujoco.MjSpec`` into the terrain's height field.

    The geom is converted in place, so it keeps its name, id, parent and every contact setting
    (friction, contype/conaffinity, condim, solref, ...) and material; a height-field asset
    ``<floor_name>_hfield`` is added for it. Its position is set in the parent's frame, which for
    a floor is the world.
    """
    import mujoco

    geom = spec.geom(floor_name)
    if geom is None:
        raise ValueError(f"add_to_spec: expected a geom named {floor_name!r} in the spec")
    if geom.type != mujoco.mjtGeom.mjGEOM_PLANE:
        raise ValueError(f"add_to_spec: expected geom {floor_name!r} to be a plane, got {geom.type}")
    asset = f"{floor_name}_hfield"
    if spec.hfield(asset) is not None:
        raise ValueError(f"add_to_spec: the spec already has a height field named {asset!r}")
    data, size, pos = terrain.hfield()
    n_y, n_x = data.shape
    spec.add_hfield(name=asset, size=list(size), nrow=n_y, ncol=n_x, userdata=data.ravel().tolist())
    geom.type = mujoco.mjtGeom.mjGEOM_HFIELD
    geom.hfieldname = asset
    geom.pos = list(pos)
    geom.quat = [1.0, 0.0, 0.0, 0.0]
    geom.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT  # drop any euler/axisangle tilt


__all__ = [
    "STONE_PIT_DEPTH",
    "TERRAIN_TYPES",
    "Terrain",
    "TerrainConfig",
    "add_to_spec",
    "generate_terrain",
]

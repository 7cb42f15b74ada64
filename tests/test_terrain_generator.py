"""The curriculum terrain: each type's shape at several levels, seamless tiles, seeding, the grid
helpers, and the MuJoCo height field (measured with ray casts) reproducing the sampled heights."""

import dataclasses

import mujoco
import numpy as np
import pytest

from mushroom_loco.environments.mdp.terrain import (
    STONE_PIT_DEPTH,
    TERRAIN_TYPES,
    Terrain,
    TerrainConfig,
    add_to_spec,
    generate_terrain,
)
from mushroom_loco.robots import get_robot

# Small tiles keep the tests fast: 4 m tiles, a 1 m platform, 3 levels (difficulty 0, 0.5, 1).
SMALL = TerrainConfig(types=TERRAIN_TYPES, n_levels=3, tile_size=4.0, platform=1.0, border=0.5, seed=3)
LEVELS = (0, 1, 2)

TINY_MJCF = """
<mujoco>
  <asset><material name="ground" rgba="0.3 0.4 0.5 1"/></asset>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" material="ground" friction="0.7 0.01 0.002"
          contype="1" conaffinity="1" condim="3"/>
    <body name="box" pos="0 0 50">
      <freejoint/>
      <geom name="box" type="box" size="0.1 0.1 0.1" mass="1"/>
    </body>
  </worldbody>
</mujoco>
"""


@pytest.fixture(scope="module")
def small() -> Terrain:
    return generate_terrain(SMALL)


def compile_tiny(terrain: Terrain) -> tuple[mujoco.MjModel, mujoco.MjData]:
    spec = mujoco.MjSpec.from_string(TINY_MJCF)
    add_to_spec(terrain, spec)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


@pytest.fixture(scope="module")
def small_model(small):
    return compile_tiny(small)


def ray_heights(model: mujoco.MjModel, data: mujoco.MjData, xy: np.ndarray) -> np.ndarray:
    """Surface height under each point, by casting a ray straight down (the box body ignored)."""
    top, box = 20.0, model.body("box").id
    geomid, down = np.zeros(1, np.int32), np.array([0.0, 0.0, -1.0])
    out = np.empty(len(xy))
    for i, (x, y) in enumerate(xy):
        distance = mujoco.mj_ray(model, data, np.array([x, y, top]), down, None, 1, box, geomid)
        assert distance >= 0 and geomid[0] == model.geom("floor").id
        out[i] = top - distance
    return out


def tile(terrain: Terrain, level: int, name: str) -> np.ndarray:
    """One tile's samples, edge rings included (rows = y, columns = x)."""
    config = terrain.config
    n, b = round(config.tile_size / config.resolution), round(config.border / config.resolution)
    x0, y0 = b + level * n, b + config.types.index(name) * n
    return terrain.heights[y0 : y0 + n + 1, x0 : x0 + n + 1]


def local_distance(config: TerrainConfig) -> np.ndarray:
    """Square distance max(|u|, |v|) of a tile's samples from its centre."""
    n = round(config.tile_size / config.resolution)
    w = (np.arange(n + 1) - n / 2) * config.resolution
    return np.maximum(np.abs(w)[None, :], np.abs(w)[:, None])


def centre_row_outward(samples: np.ndarray) -> np.ndarray:
    """The tile's middle row from the centre to the +x edge."""
    n = samples.shape[0] - 1
    return samples[n // 2, n // 2 :]


# --- layout and helpers


def test_layout_levels_along_x_types_along_y_centred_at_origin(small):
    config, res = SMALL, SMALL.resolution
    n_x = round((config.n_levels * config.tile_size + 2 * config.border) / res) + 1
    n_y = round((len(config.types) * config.tile_size + 2 * config.border) / res) + 1
    assert small.heights.shape == (n_y, n_x) and small.heights.dtype == np.float64
    extent = (np.array([n_x, n_y]) - 1) * res
    np.testing.assert_allclose(np.asarray(small.origin) + extent / 2, 0.0, atol=1e-12)
    np.testing.assert_allclose(small.tile_center(0, 0), np.asarray(small.origin) + config.border + 2.0)
    np.testing.assert_allclose(small.tile_center(1, 0) - small.tile_center(0, 0), [4.0, 0.0])
    np.testing.assert_allclose(small.tile_center(0, 1) - small.tile_center(0, 0), [0.0, 4.0])
    assert small.n_levels == 3 and small.n_types == len(TERRAIN_TYPES)
    assert small.tile_center(np.arange(3)[:, None], np.arange(8)[None, :]).shape == (3, 8, 2)


def test_tile_center_and_tile_of_round_trip(small):
    rng = np.random.default_rng(0)
    level, kind = rng.integers(0, 3, 200), rng.integers(0, 8, 200)
    centres = small.tile_center(level, kind)
    got_level, got_kind = small.tile_of(centres + rng.uniform(-1.99, 1.99, (200, 2)))
    np.testing.assert_array_equal(got_level, level)
    np.testing.assert_array_equal(got_kind, kind)
    far = small.tile_of(np.array([[-1e3, -1e3], [1e3, 1e3]]))  # outside the grid: clipped
    np.testing.assert_array_equal(far[0], [0, 2])
    np.testing.assert_array_equal(far[1], [0, 7])
    with pytest.raises(ValueError, match="level"):
        small.tile_center(3, 0)
    with pytest.raises(ValueError, match="type"):
        small.tile_center(0, -1)


def test_height_at_samples_and_linear_between(small):
    h, res = small.heights, small.resolution
    rng = np.random.default_rng(1)
    rows, cols = rng.integers(0, h.shape[0] - 1, 500), rng.integers(0, h.shape[1] - 1, 500)
    at = np.asarray(small.origin) + res * np.stack([cols, rows], axis=-1)
    np.testing.assert_allclose(small.height_at(at), h[rows, cols], atol=1e-12)
    t = rng.uniform(0, 1, 500)
    along_x = small.height_at(at + np.stack([t * res, 0 * t], axis=-1))
    np.testing.assert_allclose(along_x, (1 - t) * h[rows, cols] + t * h[rows, cols + 1], atol=1e-12)
    along_y = small.height_at(at + np.stack([0 * t, t * res], axis=-1))
    np.testing.assert_allclose(along_y, (1 - t) * h[rows, cols] + t * h[rows + 1, cols], atol=1e-12)
    centre = small.height_at(at + res / 2)
    quad = (h[rows, cols] + h[rows + 1, cols] + h[rows, cols + 1] + h[rows + 1, cols + 1]) / 4
    np.testing.assert_allclose(centre, quad, atol=1e-12)
    outside = np.array([[-1e3, small.origin[1] + 5 * res], [1e3, small.origin[1] + 5 * res]])
    np.testing.assert_allclose(small.height_at(outside), [h[5, 0], h[5, -1]])
    assert small.height_at(at.reshape(50, 10, 2)).shape == (50, 10)


# --- the types


def test_flat_is_zero(small):
    assert all(np.all(tile(small, k, "flat") == 0) for k in LEVELS)


@pytest.mark.parametrize("level", LEVELS)
def test_rough_within_amplitude_zero_mean_and_walkable(small, level):
    amplitude = SMALL.at("rough_amplitude", SMALL.difficulty(level))
    samples = tile(small, level, "rough")
    assert 0.5 * amplitude <= np.ptp(samples) <= amplitude + 1e-12
    assert abs(samples.mean()) < 0.1 * amplitude
    assert np.all(samples[local_distance(SMALL) <= SMALL.platform / 2] == 0)
    jumps = max(np.abs(np.diff(samples, axis=0)).max(), np.abs(np.diff(samples, axis=1)).max())
    assert jumps <= 0.3 * amplitude  # smooth: no sample-to-sample step over 30 % of the amplitude


@pytest.mark.parametrize("level", LEVELS)
@pytest.mark.parametrize("name, sign", [("slope_up", 1.0), ("slope_down", -1.0)])
def test_slope_is_a_pyramid_with_the_levels_gradient(small, level, name, sign):
    slope, res = SMALL.at("slope", SMALL.difficulty(level)), SMALL.resolution
    samples = tile(small, level, name)
    gradient = max(np.abs(np.diff(samples, axis=0)).max(), np.abs(np.diff(samples, axis=1)).max()) / res
    assert gradient == pytest.approx(slope, abs=1e-9)
    outward = np.diff(centre_row_outward(samples))
    assert np.all(sign * outward >= -1e-12)  # up: climbs outward, down: descends
    rise = slope * (SMALL.tile_size - SMALL.platform) / 2
    platform = samples[local_distance(SMALL) <= SMALL.platform / 2]
    np.testing.assert_allclose(platform, -sign * rise, atol=1e-12)


@pytest.mark.parametrize("level", LEVELS)
@pytest.mark.parametrize("name, sign", [("stairs_up", 1.0), ("stairs_down", -1.0)])
def test_stairs_have_sharp_risers_of_one_step(small, level, name, sign):
    step = SMALL.at("step_height", SMALL.difficulty(level))
    samples = tile(small, level, name)
    for jumps in (np.diff(samples, axis=0), np.diff(samples, axis=1)):
        ok = np.isclose(np.abs(jumps), 0, atol=1e-12) | np.isclose(np.abs(jumps), step, atol=1e-12)
        assert np.all(ok)
    risers = np.diff(centre_row_outward(samples))
    n_steps = int(np.ceil((SMALL.tile_size - SMALL.platform) / 2 / SMALL.step_width - 1e-9))
    assert np.sum(np.abs(risers) > 1e-12) == n_steps
    assert np.all(sign * risers >= -1e-12)


@pytest.mark.parametrize("step_width", [0.30, 0.32])
def test_stairs_measured_by_mujoco_rays(step_width):
    """Ray casts along a line from the platform outward: plateau-to-plateau height = step_height
    (1 mm), riser-to-riser distance = step_width (one resolution)."""
    config = TerrainConfig(
        types=("stairs_up", "stairs_down"), n_levels=2, tile_size=4.0, platform=1.0, step_width=step_width
    )
    terrain = generate_terrain(config)
    model, data = compile_tiny(terrain)
    res = config.resolution
    for level in range(2):
        step = config.at("step_height", config.difficulty(level))
        for column in range(2):
            centre = terrain.tile_center(level, column)
            x = np.arange(0.0, config.tile_size / 2 - 0.05, 0.005)
            z = ray_heights(model, data, np.stack([centre[0] + x, centre[1] + 0.3 * res + 0 * x], -1))
            flat = np.abs(np.diff(z)) < 1e-6
            runs, start = [], 0  # (first, last) index of each plateau at least 0.1 m long
            for i in range(1, len(z)):
                if not flat[i - 1]:
                    if x[i - 1] - x[start] >= 0.1:
                        runs.append((start, i - 1))
                    start = i
            runs.append((start, len(z) - 1))
            plateaus = np.array([np.median(z[a : b + 1]) for a, b in runs])
            np.testing.assert_allclose(np.abs(np.diff(plateaus)), step, atol=1e-3)
            assert len(runs) == int(np.ceil((config.tile_size - config.platform) / 2 / step_width - 1e-9)) + 1
            risers = np.array([(x[runs[i][1]] + x[runs[i + 1][0]]) / 2 for i in range(len(runs) - 1)])
            assert risers[0] == pytest.approx(config.platform / 2, abs=res)
            np.testing.assert_allclose(np.diff(risers), step_width, atol=res + 1e-9)


@pytest.mark.parametrize("level", LEVELS)
def test_obstacles_are_bounded_blocks_off_the_platform(small, level):
    height = SMALL.at("obstacle_height", SMALL.difficulty(level))
    samples = tile(small, level, "obstacles")
    assert np.abs(samples).max() <= height + 1e-12
    assert np.all((samples == 0) | (np.abs(samples) >= 0.5 * height - 1e-12))
    assert np.mean(samples != 0) >= 0.1
    assert np.all(samples[local_distance(SMALL) <= SMALL.platform / 2] == 0)
    assert len(np.unique(samples)) <= 6  # piecewise constant: 5 blocks on a 16 m² tile, plus the ground
    assert (samples > 0).any() and (samples < 0).any()


def runs_of(mask: np.ndarray) -> list[int]:
    """Lengths of the runs of True in a 1-D mask."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1))


@pytest.mark.parametrize("level", LEVELS)
def test_stepping_stones_sizes_gaps_and_pits(small, level):
    gap, size, res = SMALL.at("stone_gap", SMALL.difficulty(level)), SMALL.stone_size, SMALL.resolution
    samples, d = tile(small, level, "stepping_stones"), local_distance(SMALL)
    assert set(np.unique(samples)) <= {0.0, -STONE_PIT_DEPTH}
    assert np.all(samples[(d <= SMALL.platform / 2) | (d >= SMALL.tile_size / 2 - size)] == 0)
    if gap < res:  # gaps narrower than the sampling vanish
        return
    n = samples.shape[0] - 1
    row = round((SMALL.platform / 2 + gap + size / 2) / res) + n // 2  # through the first ring of stones
    band = samples[row, n // 2 : round((SMALL.tile_size / 2 - size) / res) + n // 2]
    stones, pits = runs_of(band == 0)[1:-1], runs_of(band < 0)  # skip the cut stones at the ends
    assert stones and pits
    np.testing.assert_allclose((np.array(stones) - 1) * res, size, atol=res + 1e-9)
    np.testing.assert_allclose((np.array(pits) + 1) * res, gap, atol=res + 1e-9)
    first_out = samples[n // 2, n // 2 + int(SMALL.platform / 2 / res) + 1]
    assert first_out == -STONE_PIT_DEPTH  # a gap rings the platform


def test_single_level_uses_the_easy_end():
    config = TerrainConfig(types=("slope_up",), n_levels=1, tile_size=4.0, platform=1.0, slope=(0.2, 0.5))
    samples = generate_terrain(config).heights
    assert np.abs(np.diff(samples, axis=1)).max() / config.resolution == pytest.approx(0.2)


# --- seams and seeds


def test_tiles_are_seamless(small):
    h, config = small.heights, SMALL
    n, b = round(config.tile_size / config.resolution), round(config.border / config.resolution)
    worst = max(
        config.step_height[1],
        config.rough_amplitude[1],
        config.obstacle_height[1],
        config.slope[1] * config.resolution,
    )
    assert np.all(h[: b + 1] == 0) and np.all(h[-b - 1 :] == 0)  # the border is flat ground
    assert np.all(h[:, : b + 1] == 0) and np.all(h[:, -b - 1 :] == 0)
    for axis, count in ((1, config.n_levels), (0, len(config.types))):
        for k in range(count + 1):
            line = b + k * n
            edge = np.take(h, line, axis=axis)
            assert np.all(edge == 0)  # every tile's edge ring is at 0
            if 0 < k < count:
                for side in (line - 1, line + 1):
                    assert np.abs(np.take(h, side, axis=axis) - edge).max() <= worst + 1e-12


def test_same_seed_same_terrain_other_seed_other_random_tiles(small):
    again = generate_terrain(SMALL)
    assert np.array_equal(again.heights, small.heights)
    other = generate_terrain(dataclasses.replace(SMALL, seed=4))
    for name in ("rough", "obstacles"):
        assert all(not np.array_equal(tile(other, k, name), tile(small, k, name)) for k in LEVELS)
    for name in ("flat", "slope_up", "slope_down", "stairs_up", "stairs_down", "stepping_stones"):
        assert all(np.array_equal(tile(other, k, name), tile(small, k, name)) for k in LEVELS)


# --- MuJoCo


def test_hfield_data_reproduces_heights(small):
    data, (rx, ry, elevation, base), pos = small.hfield()
    assert data.shape == small.heights.shape and data.min() == 0 and data.max() == pytest.approx(1)
    np.testing.assert_allclose(pos[2] + data * elevation, small.heights, atol=1e-12)
    n_y, n_x = data.shape
    np.testing.assert_allclose([pos[0] - rx, pos[1] - ry], small.origin, atol=1e-12)
    np.testing.assert_allclose([2 * rx / (n_x - 1), 2 * ry / (n_y - 1)], small.resolution)
    assert base > 0
    flat = generate_terrain(TerrainConfig(types=("flat",), n_levels=1, tile_size=2.0, platform=1.0)).hfield()
    assert flat[1][2] > 0 and np.all(flat[0] == 0)


def test_mujoco_surface_equals_heights(small, small_model):
    """At the samples the ray height equals `heights` (float32 storage: 1e-4 m). Between samples
    MuJoCo splits each cell into two triangles, which differ from the bilinear `height_at` by at most
    a quarter of the cell's twist |h00 - h10 - h01 + h11|; on the planar parts the twist is 0."""
    model, data = small_model
    h, res = small.heights, small.resolution
    rng = np.random.default_rng(2)
    rows, cols = rng.integers(1, h.shape[0] - 1, 300), rng.integers(1, h.shape[1] - 1, 300)
    at = np.asarray(small.origin) + res * np.stack([cols, rows], axis=-1)
    np.testing.assert_allclose(ray_heights(model, data, at), h[rows, cols], atol=1e-4)
    lo, hi = np.asarray(small.origin), -np.asarray(small.origin)
    points = rng.uniform(lo + 1e-3, hi - 1e-3, (1000, 2))
    c, r = ((points - lo) / res).astype(int).T
    twist = np.abs(h[r, c] - h[r, c + 1] - h[r + 1, c] + h[r + 1, c + 1])
    error = np.abs(ray_heights(model, data, points) - small.height_at(points))
    assert np.all(error <= twist / 4 + 1e-4)
    assert np.all(error[twist == 0] <= 1e-3) and np.mean(twist == 0) > 0.5


def test_add_to_spec_keeps_the_floors_contact_settings_and_a_box_rests_on_it(small):
    spec = mujoco.MjSpec.from_string(TINY_MJCF)
    before = spec.compile()
    floor_id = before.geom("floor").id
    add_to_spec(small, spec)
    model = spec.compile()
    floor = model.geom("floor")
    assert floor.id == floor_id and model.geom_type[floor.id] == mujoco.mjtGeom.mjGEOM_HFIELD
    assert model.nhfield == 1 and model.hfield_nrow[0] == small.heights.shape[0]
    for attribute in ("friction", "contype", "conaffinity", "condim", "matid"):
        np.testing.assert_array_equal(getattr(floor, attribute), getattr(before.geom("floor"), attribute))
    # a box dropped on the raised platform of the hardest stairs_down tile lands on it
    data = mujoco.MjData(model)
    centre = small.tile_center(2, TERRAIN_TYPES.index("stairs_down"))
    ground = small.height_at(centre)
    assert ground > 0.3
    data.qpos[:3] = [centre[0], centre[1], ground + 0.3]
    for _ in range(1000):
        mujoco.mj_step(model, data)
    assert data.qpos[2] == pytest.approx(ground + 0.1, abs=5e-3)


def test_add_to_spec_on_the_go2():
    terrain = generate_terrain(TerrainConfig(types=("stairs_up", "rough"), n_levels=2, tile_size=4.0))
    path = str(get_robot("go2").mjcf_path)
    before = mujoco.MjModel.from_xml_path(path)
    spec = mujoco.MjSpec.from_file(path)
    add_to_spec(terrain, spec)
    model = spec.compile()
    floor = model.geom("floor")
    assert model.geom_type[floor.id] == mujoco.mjtGeom.mjGEOM_HFIELD and floor.id == before.geom("floor").id
    for attribute in ("friction", "contype", "conaffinity", "matid"):
        np.testing.assert_array_equal(getattr(floor, attribute), getattr(before.geom("floor"), attribute))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    assert model.nq == before.nq and model.nbody == before.nbody


def test_add_to_spec_levels_a_tilted_floor(small):
    spec = mujoco.MjSpec.from_string(TINY_MJCF.replace('condim="3"', 'condim="3" euler="0 20 0"'))
    add_to_spec(small, spec)
    model = spec.compile()
    np.testing.assert_allclose(model.geom("floor").quat, [1, 0, 0, 0])
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    centres = small.tile_center(np.arange(3), TERRAIN_TYPES.index("slope_down"))
    np.testing.assert_allclose(ray_heights(model, data, centres), small.height_at(centres), atol=1e-4)


def test_add_to_spec_rejects_a_missing_or_non_plane_floor(small):
    spec = mujoco.MjSpec.from_string(TINY_MJCF)
    with pytest.raises(ValueError, match="ground"):
        add_to_spec(small, spec, floor_name="ground")
    with pytest.raises(ValueError, match="plane"):
        add_to_spec(small, spec, floor_name="box")


# --- validation


@pytest.mark.parametrize(
    "changes, field",
    [
        ({"types": ("rough", "lava")}, "types"),
        ({"types": ()}, "types"),
        ({"types": "rough"}, "types"),
        ({"n_levels": 0}, "n_levels"),
        ({"n_levels": 2.5}, "n_levels"),
        ({"tile_size": 0.0}, "tile_size"),
        ({"tile_size": -8.0}, "tile_size"),
        ({"resolution": 0.0}, "resolution"),
        ({"resolution": 0.03}, "resolution"),  # does not divide 8 m
        ({"border": -1.0}, "border"),
        ({"border": 0.07}, "border"),
        ({"rough_amplitude": (0.1,)}, "rough_amplitude"),
        ({"slope": (-0.1, 0.5)}, "slope"),
        ({"step_height": (0.02, float("nan"))}, "step_height"),
        ({"step_width": 0.0}, "step_width"),
        ({"obstacle_height": 0.1}, "obstacle_height"),
        ({"stone_gap": (0.1, -0.2)}, "stone_gap"),
        ({"stone_size": -0.4}, "stone_size"),
        ({"platform": 9.0}, "platform"),
        ({"platform": -1.0}, "platform"),
        ({"seed": -1}, "seed"),
    ],
)
def test_bad_config_raises_naming_the_field(changes, field):
    with pytest.raises(ValueError, match=field):
        TerrainConfig(**changes)


def test_lists_are_accepted_as_tuples():
    config = TerrainConfig(types=["flat", "rough"], slope=[0.0, 0.3])
    assert config.types == ("flat", "rough") and config.slope == (0.0, 0.3)
    assert hash(config) == hash(TerrainConfig(types=("flat", "rough"), slope=(0.0, 0.3)))

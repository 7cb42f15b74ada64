"""How a policy fares on each kind of ground: worlds on fixed tiles of a terrain grid (one per
(type, level) asked for), the deterministic policy walking at its commands, and per tile type and
level the success rate (walked out of the tile's platform and across ``n_features`` stair steps or
equivalent distance of the tile, without falling; with its Wilson 95 % interval, since a few worlds
per tile give a coarse rate), the distance walked, the fall rate and the
episode length, and whether the gait survives the ground: touchdowns per second, periodicity and
double steps (``gait.gait_metrics``, foot heights above the ground under each foot) and the feet's
pairing (``footfalls.contact_statistics``, of the tile's first world). The curriculum is
switched off: a world stays on the tile it is put on, and its episode ends where it reaches the
tile's edge (a fast gait would otherwise walk on into the neighbouring tiles and fall there).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mushroom_loco.environments.mdp.terrain_curriculum import TerrainCurriculum
from mushroom_loco.evaluation.gait import gait_metrics, mean_gait_metrics
from mushroom_loco.evaluation.metrics import wilson_interval

TILE_GAIT_KEYS = ("touchdowns_per_s", "periodicity", "double_step_fraction", "steps_per_stride")

if TYPE_CHECKING:
    from mushroom_loco.environments.core.batched import BatchedLocoEnv


class TerrainEvaluator:
    """Per (type, level) metrics of a policy on ``env``'s terrain grid.

    Args:
        env (BatchedLocoEnv): an env with ``terrain`` (its worlds are dealt over the tiles asked for:
            world i on ``tiles[i % len(tiles)]``);
        tiles (list[(type name, level)], None): the tiles to evaluate; None: every type at the
            hardest level;
        n_steps (int, 500): control steps per episode;
        n_features (int, 4): a success walks past the platform's edge plus this many treads
            (``step_width``; for every tile type, so successes compare across types).
    """

    def __init__(self, env: BatchedLocoEnv, tiles=None, n_steps: int = 500, n_features: int = 4) -> None:
        core = env.core
        if core.terrain is None:
            raise ValueError("TerrainEvaluator needs an env with a terrain")
        self.curriculum = next((h for h in core.hooks if isinstance(h, TerrainCurriculum)), None)
        if self.curriculum is None:
            raise ValueError("the env's terrain has no TerrainCurriculum hook to place the worlds")
        config = core.terrain.config
        if tiles is None:
            tiles = [(name, config.n_levels - 1) for name in config.types]
        for name, level in tiles:
            if name not in config.types or not 0 <= level < config.n_levels:
                raise ValueError(
                    f"no tile ({name!r}, {level}) in a grid of {config.types} × {config.n_levels} levels"
                )
        if n_steps < 1 or n_features < 0:
            raise ValueError(f"need n_steps >= 1 and n_features >= 0, got {n_steps} and {n_features}")
        self.env, self.tiles, self.n_steps = env, list(tiles), int(n_steps)
        self.success_distance = config.platform / 2 + n_features * config.step_width
        self.edge_distance = config.tile_size / 2  # m from the centre: the next tile begins
        if self.success_distance >= self.edge_distance:
            raise ValueError(
                f"{n_features} treads past the platform ({self.success_distance:.2f} m) do not fit in a "
                f"{config.tile_size} m tile"
            )

    def __call__(self, agent) -> dict[str, dict[str, float]]:
        from mushroom_loco.evaluation.footfalls import contact_statistics

        env, core, curriculum = self.env, self.env.core, self.curriculum
        n = env.n_worlds
        assigned = [self.tiles[i % len(self.tiles)] for i in range(n)]
        names = core.terrain.config.types
        curriculum.curriculum = False
        curriculum.types[:] = [names.index(name) for name, _ in assigned]
        curriculum.levels[:] = [level for _, level in assigned]
        env.set_training_progress(action_prior_weight=0.0)
        was_deterministic = agent.deterministic
        agent.deterministic = True
        obs, _ = env.reset()
        start = core.qpos[:, :2].copy()
        alive = np.ones(n, dtype=bool)
        fell = np.zeros(n, dtype=bool)
        length = np.zeros(n, dtype=int)
        farthest = np.zeros(n)
        feet = core.robot.feet
        contacts = np.zeros((self.n_steps, n, len(feet)), dtype=bool)
        clearance = np.zeros((self.n_steps, n, len(feet)))
        for t in range(self.n_steps):
            obs, _, absorbing, info = env.step(np.asarray(agent.draw_action(obs)).reshape(n, -1), mask=alive)
            view = core.view()
            positions = view.site_positions(feet)
            contacts[t] = view.foot_contacts
            clearance[t] = positions[..., 2] - core.terrain.height_at(positions[..., :2])
            length += alive
            farthest = np.where(
                alive, np.maximum(farthest, np.linalg.norm(core.qpos[:, :2] - start, axis=1)), farthest
            )
            fell |= absorbing & alive
            at_edge = np.linalg.norm(core.qpos[:, :2] - start, axis=1) >= self.edge_distance
            alive &= ~(absorbing | info["timeout"] | at_edge)
            if not alive.any():
                break
        agent.deterministic = was_deterministic
        success = (farthest >= self.success_distance) & ~fell
        gaits = [
            gait_metrics(contacts[: length[i], i], clearance[: length[i], i], core.dt)
            if length[i] >= 2
            else None
            for i in range(n)
        ]
        metrics = {}
        for tile in dict.fromkeys(assigned):
            worlds = np.array([a == tile for a in assigned])
            tile_gaits = [gaits[i] for i in np.flatnonzero(worlds) if gaits[i] is not None]
            gait = mean_gait_metrics(tile_gaits) if tile_gaits else {}
            first = int(np.flatnonzero(worlds)[0])
            pairing = (
                contact_statistics(contacts[: length[first], first], feet).pairing
                if length[first] >= 2
                else "none"
            )
            metrics[f"{tile[0]}@{tile[1]}"] = {
                "success_rate": float(success[worlds].mean()),
                "success_interval": wilson_interval(int(success[worlds].sum()), int(worlds.sum())),
                "distance": float(farthest[worlds].mean()),
                "fall_rate": float(fell[worlds].mean()),
                "episode_length": float(length[worlds].mean()),
                "worlds": int(worlds.sum()),
                **{key: gait[key] for key in TILE_GAIT_KEYS if key in gait},
                "pairing": pairing,
            }
        return metrics

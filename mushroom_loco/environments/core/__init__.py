"""The machinery of N worlds: ``LocoWorlds`` (the one reset and step), its two public faces —
``LocoEnv`` (mushroom-rl's single env) and ``BatchedLocoEnv`` (N worlds on (N, ...) arrays) — and
model building, contact models, rendering and the registry of env names."""

from mushroom_loco.environments.core.worlds import ActionError, LocoWorlds, WorldPieces  # noqa: I001
from mushroom_loco.environments.core.single import LocoEnv
from mushroom_loco.environments.core.batched import BatchedLocoEnv

__all__ = ["ActionError", "BatchedLocoEnv", "LocoEnv", "LocoWorlds", "WorldPieces"]

"""``mushroom-loco sim2sim POLICY.onnx``: an exported policy in C MuJoCo and in PyBullet, side by
side; the options are ``python -m mushroom_loco.deployment.sim_to_sim``'s (one parser for both)."""

from __future__ import annotations

import importlib


def main(argv: list[str], prog: str) -> int:
    return importlib.import_module("mushroom_loco.deployment.sim_to_sim").main(argv, prog=prog)

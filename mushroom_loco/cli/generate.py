"""``mushroom-loco generate``: expert demonstrations from the MPC expert, written as one validated
dataset; the options are ``python -m mushroom_loco.expert_generation``'s (one parser for both)."""

from __future__ import annotations

import importlib


def main(argv: list[str], prog: str) -> int:
    return importlib.import_module("mushroom_loco.expert_generation.__main__").main(argv, prog=prog)

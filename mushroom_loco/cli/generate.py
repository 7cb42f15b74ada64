"""``mushroom-loco generate``: expert demonstrations from the MPC expert, written as one validated
dataset; the options are ``python -m mushroom_loco.expert_generation``'s."""

from __future__ import annotations

import importlib

from mushroom_loco.cli.wrapped import run_documented


def main(argv: list[str], prog: str) -> int:
    return run_documented(importlib.import_module("mushroom_loco.expert_generation.__main__"), argv, prog)

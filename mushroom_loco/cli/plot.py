"""``mushroom-loco plot``: seed-averaged curves and results tables of a results folder; the options
are ``python -m mushroom_loco.plotting``'s."""

from __future__ import annotations

import importlib

from mushroom_loco.cli.wrapped import run_documented


def main(argv: list[str], prog: str) -> int:
    return run_documented(importlib.import_module("mushroom_loco.plotting.__main__"), argv, prog)

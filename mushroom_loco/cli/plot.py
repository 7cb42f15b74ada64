"""``mushroom-loco plot``: seed-averaged curves and results tables of a results folder; the options
are ``python -m mushroom_loco.plotting``'s (one parser for both)."""

from __future__ import annotations

import importlib


def main(argv: list[str], prog: str) -> int:
    return importlib.import_module("mushroom_loco.plotting.__main__").main(argv, prog=prog)

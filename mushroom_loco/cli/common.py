"""Pieces every subcommand uses: the help formatter (``utils.command_line``), the
error a command reports without a traceback, and ``KEY=VALUE`` options. Standard library only, so
that ``--help`` stays fast."""

from __future__ import annotations

import json
from pathlib import Path

from mushroom_loco.utils.command_line import HelpFormatter, default_note, has_display, one_line, show_default

PROG = "mushroom-loco"


class CommandError(Exception):
    """A problem of the command line or its inputs: printed as ``<prog>: error: ...``, exit status 2."""


def parse_key_values(pairs: list[str] | None, what: str = "option") -> dict[str, object]:
    """``["pushes=false", "randomization=null", "task=trot"]`` → {"pushes": False, ...}: values are
    JSON where they parse as JSON (numbers, true/false, null, lists), strings otherwise."""
    values: dict[str, object] = {}
    for pair in pairs or []:
        key, sep, text = pair.partition("=")
        if not sep or not key:
            raise CommandError(f"expected {what} as KEY=VALUE, got {pair!r}")
        try:
            values[key] = json.loads(text)
        except json.JSONDecodeError:
            values[key] = text
    return values


def repository_root() -> Path:
    """The folder above the package: a source checkout's root (in an installed wheel, site-packages)."""
    return Path(__file__).resolve().parents[2]


__all__ = [
    "PROG",
    "CommandError",
    "HelpFormatter",
    "default_note",
    "has_display",
    "one_line",
    "parse_key_values",
    "repository_root",
    "show_default",
]

"""Command-line helpers every layer may use (standard library only, so ``--help`` stays fast): the
help formatter that shows each option's default on its help line, and whether a window can open."""

from __future__ import annotations

import argparse
import os
import sys
import textwrap
from pathlib import Path


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Descriptions as written (line breaks kept); every option that takes a value shows its default
    unless its help already mentions one (flags, which take none, are off unless given); help lines
    wrap at spaces only."""

    def _split_lines(self, text: str, width: int) -> list[str]:
        # argparse's own, but never breaking "comma-separated" or "GAILfO-PPO" at the hyphen
        return textwrap.wrap(" ".join(text.split()), width, break_on_hyphens=False)

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        note = default_note(action)
        if note and "%(default)" not in text and "default" not in text:
            text = f"{text} {note}" if text else note
        return text


def default_note(action: argparse.Action) -> str | None:
    """'(default: X)' for an action that takes a value and has a default, else None (help-escaped)."""
    takes_value = action.nargs in ("?", "*") if not action.option_strings else action.nargs != 0
    if not takes_value or action.default is argparse.SUPPRESS or action.default is None:
        return None
    return f"(default: {show_default(action.default).replace('%', '%%')})"


def show_default(value: object) -> str:
    if isinstance(value, str):
        return value if value else "''"
    if isinstance(value, list | tuple):
        return " ".join(str(v) for v in value) if value else "none"
    if isinstance(value, Path):
        return str(value)
    return str(value)


def one_line(text: str) -> str:
    return " ".join(text.split())


def has_display() -> bool:
    """Whether a window can open: an X11 or Wayland display (macOS: always, under mjpython)."""
    if sys.platform == "darwin":
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))

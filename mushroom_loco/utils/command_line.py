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


def bounded(kind: type, low: float | None = None, high: float | None = None, low_open: bool = False):
    """An argparse ``type`` for numbers of ``kind`` within [low, high] (low excluded when
    ``low_open``): the bad value is refused where it is parsed, the option named by argparse."""

    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected {'an integer' if kind is int else 'a number'}, got {text!r}"
            ) from None
        if value != value or value in (float("inf"), float("-inf")):
            raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
        if low is not None and (value <= low if low_open else value < low):
            raise argparse.ArgumentTypeError(
                f"expected a value {'>' if low_open else '>='} {low:g}, got {text}"
            )
        if high is not None and value > high:
            raise argparse.ArgumentTypeError(f"expected a value <= {high:g}, got {text}")
        return value

    parse.__name__ = kind.__name__  # argparse names the type in its messages
    return parse


positive_int = bounded(int, 1)
positive_float = bounded(float, 0.0, low_open=True)
nonnegative_float = bounded(float, 0.0)


def _blocked_by_a_file(path: Path) -> Path | None:
    """The first existing parent of ``path`` that is a file (its folder cannot be made), if any."""
    for parent in reversed(path.parents):
        if parent.exists() and not parent.is_dir():
            return parent
    return None


def output_file(text: str) -> Path:
    """An argparse ``type`` for a file to write: not a folder, and no parent of it a file, so that the
    mistake is refused where it is parsed (the option named), not after the work as a traceback."""
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a folder; expected the path of a file to write")
    if (blocker := _blocked_by_a_file(path)) is not None:
        raise argparse.ArgumentTypeError(f"cannot write {text}: {blocker} is a file, not a folder")
    return path


def output_location(text: str) -> Path:
    """An argparse ``type`` for a file or a folder to write into: no parent of it a file."""
    path = Path(text)
    if (blocker := _blocked_by_a_file(path)) is not None:
        raise argparse.ArgumentTypeError(f"cannot write into {text}: {blocker} is a file, not a folder")
    return path

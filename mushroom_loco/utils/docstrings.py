"""Per-option help text from a function's docstring, so that a command line built from a signature
(``train``, ``python -m mushroom_loco.experiments.<x>``) documents each option where the function
does, without a second copy of the text that could drift.

Two docstring styles are read:

- a Google-style ``Args:`` section, one ``name (type, default): text`` entry per parameter (several
  names may share one entry: ``a, b: text``), continuation lines indented deeper;
- the compact style of the experiment functions, entries ``name: text`` separated by ``;`` (an
  entry may continue after a ``;`` with text that names no parameter, and ends at a sentence end);
  a segment that starts with a parameter name and has no colon (``n_envs > 1 runs ...``) is text of
  that parameter as a whole.

Text in parentheses never splits an entry; RST double backquotes are dropped.
"""

from __future__ import annotations

import inspect
import re
from collections.abc import Callable

_NAMES = re.compile(
    r"^\s*((?:``)?\w+(?:``)?(?:\s*,\s*(?:``)?\w+(?:``)?)*)(?:\s*\([^)]*\))?\s*:\s*(.*)$", re.S
)
_ARGS_HEADER = re.compile(r"^(\s*)(Args|Arguments|Parameters):\s*$")


def option_texts(function: Callable) -> dict[str, str]:
    """{parameter name: its text} for the parameters the docstring of ``function`` describes
    (including a ``**kwargs`` parameter, under its own name)."""
    names = set(inspect.signature(function).parameters)
    doc = inspect.getdoc(function) or ""
    texts = _google_args(doc, names)
    return texts if texts else _compact(doc, names)


def _google_args(doc: str, names: set[str]) -> dict[str, str]:
    lines = doc.splitlines()
    start = next((i for i, line in enumerate(lines) if _ARGS_HEADER.match(line)), None)
    if start is None:
        return {}
    header = _ARGS_HEADER.match(lines[start])
    texts: dict[str, str] = {}
    current: list[str] = []
    entry_indent = None
    for line in lines[start + 1 :]:
        if not line.strip():
            break
        indent = len(line) - len(line.lstrip())
        if indent <= len(header.group(1)):
            break
        if entry_indent is None:
            entry_indent = indent
        match = _NAMES.match(line) if indent == entry_indent else None
        if match and _known(match.group(1), names):
            current = _split_names(match.group(1))
            for name in current:
                texts[name] = match.group(2).strip()
        elif current:
            for name in current:
                texts[name] = f"{texts[name]} {line.strip()}"
    return {name: _clean(text) for name, text in texts.items()}


def _compact(doc: str, names: set[str]) -> dict[str, str]:
    text = " ".join(doc.split())
    texts: dict[str, str] = {}
    current: list[str] = []
    for separator, segment in _segments(text):
        if not segment:
            continue
        match = _NAMES.match(segment)
        first = re.match(r"^(?:``)?(\w+)(?:``)?\b", segment)
        if match and _known(match.group(1), names):
            current = _split_names(match.group(1))
            for name in current:
                texts[name] = match.group(2).strip()
        elif first and first.group(1) in names:
            current = [first.group(1)]
            texts[current[0]] = f"{texts[current[0]]}; {segment}" if current[0] in texts else segment
        elif current and separator == ";":
            for name in current:
                texts[name] = f"{texts[name]}; {segment}"
        else:
            current = []
    return {name: _clean(text) for name, text in texts.items()}


def _segments(text: str) -> list[tuple[str, str]]:
    """(separator before it, segment) for the pieces of ``text`` between top-level ``;`` and
    sentence ends (``. `` outside parentheses and quotes)."""
    pieces, depth, quoted, start, separator = [], 0, False, 0, ""
    for i, char in enumerate(text):
        if char == '"':
            quoted = not quoted
        elif char in "([" and not quoted:
            depth += 1
        elif char in ")]" and not quoted:
            depth = max(depth - 1, 0)
        elif depth == 0 and not quoted:
            end_of_sentence = char == "." and (i + 1 == len(text) or text[i + 1] == " ")
            if char == ";" or end_of_sentence:
                pieces.append((separator, text[start:i].strip()))
                separator, start = (";" if char == ";" else "."), i + 1
    pieces.append((separator, text[start:].strip()))
    return pieces


def _split_names(group: str) -> list[str]:
    return [name.strip().strip("`") for name in group.split(",")]


def _known(group: str, names: set[str]) -> bool:
    return all(name in names for name in _split_names(group))


def _clean(text: str) -> str:
    return text.replace("``", "").strip().rstrip(";.").strip()

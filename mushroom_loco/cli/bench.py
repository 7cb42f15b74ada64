"""``mushroom-loco bench [NAME [ARGS...]]``: run one of the repository's benchmark scripts
(``benchmarks/NAME.py``, its own options after the name), or list them.

``benchmarks/`` is not part of the package: it sits next to ``mushroom_loco/`` in a source checkout
and is absent from an installed wheel; ``--dir`` points to another copy."""

from __future__ import annotations

import argparse
import ast
import subprocess
import sys
from pathlib import Path

from mushroom_loco.cli.common import CommandError, HelpFormatter, repository_root

DEFAULT_DIR = repository_root() / "benchmarks"


def build_parser(prog: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=prog,
        usage=f"{prog} [-h] [--dir DIR] [--list] [NAME [ARGS ...]]",
        description=__doc__.replace("``", ""),
        epilog=f"'{prog} NAME --help' shows a benchmark's own options.",
        formatter_class=HelpFormatter,
    )
    parser.add_argument("--dir", type=Path, default=DEFAULT_DIR, help="folder of the benchmark scripts")
    parser.add_argument("--list", action="store_true", help="list the benchmarks with their first doc line")
    parser.add_argument("name", nargs="?", help="benchmark script name, without .py; none: list them")
    parser.add_argument("args", nargs=argparse.REMAINDER, help="options passed to the script")
    return parser


def main(argv: list[str], prog: str) -> int:
    # our options come before NAME; everything after NAME belongs to the script (its --help too)
    split = next(
        (i for i, arg in enumerate(argv) if not arg.startswith("-") and not _is_dir_value(argv, i)), None
    )
    ours, theirs = (argv, []) if split is None else (argv[: split + 1], argv[split + 1 :])
    args = build_parser(prog).parse_args(ours)
    folder = benchmark_dir(args.dir)
    scripts = benchmarks(folder)
    if args.list or args.name is None:
        width = max(map(len, scripts), default=0)
        for name, path in scripts.items():
            print(f"{name:<{width}}  {first_doc_line(path)}")
        return 0
    if args.name not in scripts:
        raise CommandError(f"no benchmark {args.name!r} in {folder}; expected one of: {', '.join(scripts)}")
    return subprocess.call([sys.executable, str(scripts[args.name]), *theirs])


def _is_dir_value(argv: list[str], i: int) -> bool:
    return i > 0 and argv[i - 1] == "--dir"


def benchmark_dir(folder: Path) -> Path:
    if not folder.is_dir():
        raise CommandError(
            f"no benchmarks folder at {folder}: the benchmark scripts come with the source repository "
            "(benchmarks/ next to mushroom_loco/), not with an installed package; run from a checkout "
            "or pass --dir"
        )
    return folder


def benchmarks(folder: Path) -> dict[str, Path]:
    return {path.stem: path for path in sorted(folder.glob("*.py")) if not path.name.startswith("_")}


def first_doc_line(path: Path) -> str:
    """The script's docstring's first line, read without running it."""
    try:
        doc = ast.get_docstring(ast.parse(path.read_text()))
    except (SyntaxError, UnicodeDecodeError):
        return ""
    return doc.strip().splitlines()[0].replace("``", "") if doc else ""

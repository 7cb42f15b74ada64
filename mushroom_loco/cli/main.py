"""``mushroom-loco``: one command line for the package's tools.

Each subcommand lives in its own module, imported only when that subcommand runs, and imports the
heavy libraries (torch, mujoco, mushroom-rl) inside its body, so ``mushroom-loco --help`` and most
``<command> --help`` never load them. The existing ``python -m`` entry points stay as they are;
``generate``, ``plot`` and ``train`` hand their arguments to them.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from dataclasses import dataclass

from mushroom_loco.cli.common import PROG, CommandError, HelpFormatter


@dataclass(frozen=True)
class Command:
    module: str  # defines main(argv, prog) -> int
    summary: str


COMMANDS = {
    "envs": Command(
        "mushroom_loco.cli.envs", "list the environment names; show one's observation and action layout"
    ),
    "generate": Command(
        "mushroom_loco.cli.generate",
        "write expert demonstrations (python -m mushroom_loco.expert_generation)",
    ),
    "train": Command("mushroom_loco.cli.train", "run an experiment (imitation, apex) with its options"),
    "plot": Command(
        "mushroom_loco.cli.plot", "curves and tables of a results folder (mushroom_loco.plotting)"
    ),
    "play": Command(
        "mushroom_loco.cli.play",
        "run a checkpoint in the interactive viewer, or write an MP4 of it (no display / --video)",
    ),
    "zoo": Command("mushroom_loco.cli.zoo", "list the trained policies shipped in the package, or show one"),
    "import": Command(
        "mushroom_loco.cli.import_motion", "convert a motion file into a validated dataset (.npz)"
    ),
    "export": Command(
        "mushroom_loco.cli.export",
        "a trained policy as an ONNX file (--onnx), or a run into the model zoo (--zoo)",
    ),
    "sim2sim": Command(
        "mushroom_loco.cli.sim2sim",
        "an exported ONNX policy evaluated in C MuJoCo and in PyBullet, side by side",
    ),
    "bench": Command("mushroom_loco.cli.bench", "run a benchmark script of the repository's benchmarks/"),
}


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser; only for help and errors: a command's arguments go to its own module."""
    parser = argparse.ArgumentParser(
        prog=PROG,
        description=__doc__.split("\n\n")[0].replace("``", ""),
        epilog=f"'{PROG} COMMAND --help' lists a command's options.",
        formatter_class=HelpFormatter,
    )
    from mushroom_loco import __version__

    parser.add_argument("--version", action="version", version=f"mushroom_loco {__version__}")
    commands = parser.add_subparsers(title="commands", metavar="COMMAND")
    for name, command in COMMANDS.items():
        commands.add_parser(name, help=command.summary, add_help=False)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser()
    if not argv or argv[0].startswith("-"):
        parser.parse_args(argv)  # --help / --version exit here
        parser.print_help()
        return 2
    name, rest = argv[0], argv[1:]
    if name not in COMMANDS:
        parser.error(f"unknown command {name!r}; expected one of: {', '.join(COMMANDS)}")
    prog = f"{PROG} {name}"
    try:
        return importlib.import_module(COMMANDS[name].module).main(rest, prog)
    except (CommandError, FileNotFoundError) as err:
        print(f"{prog}: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:
        from mushroom_loco.utils.files import DiskFullError  # light: standard library only

        if not isinstance(err, DiskFullError):
            raise
        print(f"{prog}: error: {err.strerror}", file=sys.stderr)
        return 28  # ENOSPC
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())

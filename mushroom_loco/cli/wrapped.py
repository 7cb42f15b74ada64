"""Running an existing ``python -m`` command line as a subcommand.

``generate`` and ``plot`` hand their arguments to ``mushroom_loco.expert_generation``'s and
``mushroom_loco.plotting``'s own ``main(argv)``, so that the two entry points cannot drift apart.
Those modules build their parser inside ``main``. While it runs, the name ``argparse`` *in that
module only* points to a stand-in whose ``ArgumentParser`` differs from argparse's in how help looks:
the subcommand's name as ``prog`` (``python -m mushroom_loco.cli`` would show ``__main__.py``) and
every option's default on its help line, also for options defined without a help text. Parsing is
argparse's own; nothing outside that module sees the stand-in.
"""

from __future__ import annotations

import argparse
import types
from collections.abc import Callable

from mushroom_loco.cli.common import HelpFormatter, default_note


def run_documented(module: types.ModuleType, argv: list[str], prog: str) -> int:
    """``module.main(argv)`` with its argparse help in this package's format under the name ``prog``."""

    class DocumentedParser(argparse.ArgumentParser):
        def __init__(self, *args, **kwargs) -> None:
            kwargs["prog"] = prog
            kwargs["formatter_class"] = HelpFormatter
            super().__init__(*args, **kwargs)

        def format_help(self) -> str:
            for action in self._actions:
                if action.help is None:  # argparse prints nothing, not even the default, for these
                    action.help = default_note(action)
            return super().format_help()

    stand_in = types.ModuleType("argparse")
    stand_in.__dict__.update(vars(argparse))
    stand_in.ArgumentParser = DocumentedParser
    if getattr(module, "argparse", None) is not argparse:
        raise RuntimeError(f"{module.__name__} does not use 'import argparse'; call its main directly")
    main: Callable[[list[str]], int] = module.main
    module.argparse = stand_in
    try:
        return main(argv)
    finally:
        module.argparse = argparse

"""experiment_launcher's command line with a help line per option.

``experiment_launcher.run_experiment`` builds an argparse from an experiment function's signature
without help strings, and the launchers' SLURM scripts rely on exactly that parser
(``python .../imitation.py --results_dir DIR --env_name ... --seed 4 --grid control ...``: every
signature option, ``--seed``, ``--results_dir``, unknown ``--key value`` pairs as labels). So the
parser here *is* theirs, built by experiment_launcher's own functions in the same order, and only
the ``help`` of its actions is filled in afterwards: per-option text from the function's docstring
(``docstrings.option_texts``), the hyper-parameters' from their config fields
(``function.hyper_parameter_help``, set by ``HyperParameters.expose``), and the default of each.
Parsing, defaults and the call are unchanged, but for one fix: a bare bool flag (``--sampled_commands``
with no value) means True, where experiment_launcher's parser gave it the option's default.
"""

from __future__ import annotations

import argparse
import inspect
import re
import sys
import textwrap
from collections.abc import Callable

from mushroom_loco.utils.command_line import HelpFormatter, one_line
from mushroom_loco.utils.docstrings import option_texts
from mushroom_loco.utils.errors import OptionError

# experiment_launcher's base options (not in the docstrings of our experiment functions)
BASE_OPTION_HELP = {
    "seed": "seed of the run (torch, numpy and the worlds' generators); the run writes <results_dir>/<seed>/",
    "results_dir": "folder of the results; each seed writes its own subfolder",
}


def experiment_parser(function: Callable, prog: str | None = None) -> argparse.ArgumentParser:
    """experiment_launcher's parser of ``function``, with a help line for every option."""
    from experiment_launcher.launcher import (  # imported here: it pulls in joblib and friends
        add_launcher_base_args,
        get_experiment_default_params,
        translate_experiment_params_to_argparse,
    )

    doc = inspect.getdoc(function) or ""
    texts = option_texts(function)
    var_keyword = next(
        (p.name for p in inspect.signature(function).parameters.values() if p.kind is p.VAR_KEYWORD), None
    )
    epilog = None
    if var_keyword is not None:  # unknown --key value pairs land there (experiment_launcher)
        about = texts.get(var_keyword, "passed on as keyword arguments")
        epilog = textwrap.fill(f"Other --key value pairs (**{var_keyword}): {about}.", 100)
    parser = argparse.ArgumentParser(
        prog=prog,
        description=one_line(doc.split("\n\n")[0].replace("``", "")) if doc else None,
        epilog=epilog,
        formatter_class=HelpFormatter,
    )
    translate_experiment_params_to_argparse(parser, function)
    _bare_flags_mean_true(parser, function)
    add_launcher_base_args(parser)
    parser.set_defaults(**get_experiment_default_params(function))
    hyper = getattr(function, "hyper_parameter_help", {})
    for action in parser._actions:  # argparse keeps no public list; the attribute is stable since 3.2
        if not action.option_strings or action.dest == "help":
            continue
        text = hyper.get(action.dest) or texts.get(action.dest) or BASE_OPTION_HELP.get(action.dest)
        if text is None:
            options = {k: v for k, v in texts.items() if k != var_keyword}
            text = (
                _mentioned_in(action.dest, options)
                or f"(no description in {function.__name__}()'s docstring)"
            )
        action.help = one_line(text).replace("%", "%%")
    return parser


def _bare_flags_mean_true(parser: argparse.ArgumentParser, function: Callable) -> None:
    """experiment_launcher gives a bare ``--flag`` of a bool option its default (``const=default``):
    ``--sampled_commands`` alone silently ran with False. A bare flag now means True; ``--flag
    False`` / ``--flag True`` (what its SLURM scripts write) parse as before."""
    booleans = {
        name
        for name, parameter in inspect.signature(function).parameters.items()
        if getattr(parameter.annotation, "__name__", parameter.annotation) in (bool, "bool")
    }
    for action in parser._actions:
        if action.dest in booleans and action.nargs == "?":
            action.const = True


def parse_experiment_args(function: Callable, argv: list[str] | None = None, prog: str | None = None) -> dict:
    """The keyword arguments of ``function`` from a command line, as experiment_launcher's
    ``parse_args`` gives them (unknown ``--key value`` pairs included when it takes ``**kwargs``)."""
    from experiment_launcher.launcher import has_kwargs, parse_unknown_args

    parser = experiment_parser(function, prog)
    if has_kwargs(function):
        args, unknown = parser.parse_known_args(argv)
        args = vars(args)
        args.update(parse_unknown_args(unknown))
        return args
    return vars(parser.parse_args(argv))


def run_experiment(function: Callable, args: dict | None = None):
    """Drop-in for ``experiment_launcher.run_experiment``: the same parsing and call, with ``--help``
    describing every option; a request refused before work (:class:`OptionError`, an unknown name, a
    malformed dataset, a full disk) is one line on stderr and exit status 2, not a traceback."""
    if not args:
        args = parse_experiment_args(function)
    try:
        return function(**args)
    except Exception as err:
        if not is_user_error(err):
            raise
        prog = sys.modules[function.__module__].__spec__
        print(f"{prog.name if prog else function.__module__}: error: {err}", file=sys.stderr)
        raise SystemExit(2) from None


def is_user_error(err: Exception) -> bool:
    """A request refused for what was asked (say it in one line), not a fault of the code (a traceback)."""
    from mushroom_loco.datasets.format import DatasetError
    from mushroom_loco.registry import UnknownNameError
    from mushroom_loco.utils.files import DiskFullError

    return isinstance(err, (OptionError, UnknownNameError, DatasetError, DiskFullError))


def _mentioned_in(name: str, texts: dict[str, str]) -> str | None:
    """'see --x' when option x's text names this one (expert_samples in dataset_path's)."""
    word = re.compile(rf"\b{re.escape(name)}\b")
    return next((f"see --{other}" for other, text in texts.items() if word.search(text)), None)

"""``mushroom-loco train EXPERIMENT [options]``: one run of an experiment function.

Its command line is the one experiment_launcher gives it, as ``python -m
mushroom_loco.experiments.<x>`` and the launchers' SLURM scripts use it: every option of the
function's signature (hyper-parameters included), ``--seed``, ``--results_dir``, and other
``--key value`` pairs as labels; ``EXPERIMENT --help`` gives each option's help line."""

from __future__ import annotations

import argparse
import importlib
from dataclasses import dataclass

from mushroom_loco.cli.common import CommandError, HelpFormatter


@dataclass(frozen=True)
class Experiment:
    module: str  # holds experiment(**options)
    summary: str


EXPERIMENTS = {
    "imitation": Experiment(
        "mushroom_loco.experiments.imitation",
        "the thesis study: GAIL, GAILfO, VAIL, VAILfO on TRPO or PPO, imitating MPC demonstrations on the A1",
    ),
    "apex": Experiment(
        "mushroom_loco.experiments.apex",
        "the APEX study: multi-critic PPO with a decaying action prior on the Go2 (and its baselines)",
    ),
    "off_policy": Experiment(
        "mushroom_loco.experiments.off_policy_imitation",
        "off-policy adversarial imitation (DAC, VDAC, DACfO, VDACfO: SAC on a discriminator) on the A1",
    ),
}


def build_parser(prog: str) -> argparse.ArgumentParser:
    """The parser of ``train`` itself (which experiment); the experiment's options are its own."""
    listing = "\n".join(f"  {name:<10} {experiment.summary}" for name, experiment in EXPERIMENTS.items())
    parser = argparse.ArgumentParser(
        prog=prog,
        usage=f"{prog} [-h] EXPERIMENT [options]",
        description=__doc__.replace("``", ""),
        epilog=f"experiments:\n{listing}\n\n'{prog} EXPERIMENT --help' lists an experiment's options.",
        formatter_class=HelpFormatter,
    )
    parser.add_argument("experiment", choices=list(EXPERIMENTS), help="which experiment function runs")
    parser.add_argument("options", nargs=argparse.REMAINDER, help="its options (see EXPERIMENT --help)")
    return parser


def main(argv: list[str], prog: str) -> int:
    parser = build_parser(prog)
    if not argv:
        parser.print_help()
        return 2
    if argv[0].startswith("-") or argv[0] not in EXPERIMENTS:
        parser.parse_args(argv[:1])  # help, or the error that lists the experiments
        return 2
    from mushroom_loco.experiments.common.command_line import is_user_error, parse_experiment_args

    name, rest = argv[0], argv[1:]
    function = importlib.import_module(EXPERIMENTS[name].module).experiment
    try:
        function(**parse_experiment_args(function, rest, prog=f"{prog} {name}"))
    except Exception as err:
        if not is_user_error(err):
            raise
        raise CommandError(str(err)) from None
    return 0

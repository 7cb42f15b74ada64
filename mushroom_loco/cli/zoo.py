"""``mushroom-loco zoo [NAME]``: the trained policies shipped in the package (``mushroom_loco.zoo``):
their envs, how they were trained and the metrics they reached; with ``--evaluate`` a policy's
metrics are measured again here. Film one with ``mushroom-loco play NAME --video out.mp4``."""

from __future__ import annotations

import argparse
import json
import math

from mushroom_loco.cli.common import CommandError, HelpFormatter, parse_key_values
from mushroom_loco.utils.command_line import positive_int


def build_parser(prog: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=prog, description=__doc__.replace("``", ""), formatter_class=HelpFormatter
    )
    parser.add_argument("name", nargs="?", help="a zoo policy (default: list them all)")
    parser.add_argument("--evaluate", action="store_true", help="measure the policy's metrics again (slow)")
    parser.add_argument("--envs", type=positive_int, default=8, help="worlds of --evaluate")
    parser.add_argument("--steps", type=positive_int, default=1000, help="control steps of --evaluate")
    parser.add_argument("--seed", type=int, default=0, help="seed of --evaluate's env")
    parser.add_argument(
        "--start",
        choices=("walking", "rest"),
        default="walking",
        help="episode starts of --evaluate: the card's walking starts, or rest (the default pose)",
    )
    parser.add_argument(
        "--direction",
        type=float,
        metavar="DEG",
        help="ask an A1 direction task for this walking direction only (degrees, 0 = +x)",
    )
    parser.add_argument(
        "--env-option",
        action="append",
        metavar="KEY=VALUE",
        help="env option of --evaluate (value as JSON), e.g. friction=0.4; repeatable",
    )
    return parser


def main(argv: list[str], prog: str) -> int:
    args = build_parser(prog).parse_args(argv)
    from mushroom_loco.zoo import ZOO, ZooError, load_policy

    if args.name is None:
        for name in ZOO.names():
            entry = ZOO.get(name)
            print(f"{name:<14} {entry.env_name:<28} {entry.description}")
        return 0
    try:
        entry = ZOO.get(args.name)
    except ZooError as err:
        raise CommandError(str(err)) from None
    print(
        json.dumps(
            {"env_name": entry.env_name, "description": entry.description, "metrics": entry.metrics}, indent=1
        )
    )
    if args.evaluate:
        options = parse_key_values(args.env_option, "--env-option")
        if args.direction is not None:
            if not entry.env_name.startswith("UnitreeA1"):
                raise CommandError(
                    f"--direction asks an A1 direction task; {args.name} runs {entry.env_name}"
                )
            from mushroom_loco.environments.mdp.goals import DirectionSpeedGoal

            options["goal"] = DirectionSpeedGoal((math.radians(args.direction),))
        try:
            metrics = load_policy(args.name).evaluate(
                n_worlds=args.envs, n_steps=args.steps, seed=args.seed, start=args.start, **options
            )
        except TypeError as err:  # an unknown env option
            raise CommandError(f"--env-option: {err}") from None
        print(json.dumps(metrics, indent=1))
    return 0

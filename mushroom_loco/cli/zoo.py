"""``mushroom-loco zoo [NAME]``: the trained policies shipped in the package (``mushroom_loco.zoo``):
their envs, how they were trained and the metrics they reached; with ``--evaluate`` a policy's
metrics are measured again here. Film one with ``mushroom-loco play NAME --video out.mp4``."""

from __future__ import annotations

import argparse
import json

from mushroom_loco.cli.common import CommandError, HelpFormatter


def build_parser(prog: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=prog, description=__doc__.replace("``", ""), formatter_class=HelpFormatter
    )
    parser.add_argument("name", nargs="?", help="a zoo policy (default: list them all)")
    parser.add_argument("--evaluate", action="store_true", help="measure the policy's metrics again (slow)")
    parser.add_argument("--envs", type=int, default=8, help="worlds of --evaluate")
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
        print(json.dumps(load_policy(args.name).evaluate(n_worlds=args.envs), indent=1))
    return 0

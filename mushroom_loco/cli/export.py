"""``mushroom-loco export SOURCE --onnx [--out FILE]``: a trained BatchedPPO policy (a run folder,
an agent file or a zoo name) as one ONNX file, observation normalizer included, that onnxruntime
runs without torch; its metadata names the env and its options. ``--zoo NAME`` instead puts a
finished run into the package's model zoo (``python -m mushroom_loco.zoo.export``)."""

from __future__ import annotations

import argparse

from mushroom_loco.cli.common import CommandError, HelpFormatter
from mushroom_loco.utils.command_line import output_file


def build_parser(prog: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=prog, description=__doc__.replace("``", ""), formatter_class=HelpFormatter
    )
    parser.add_argument("source", help="a run folder (its agent_best.pt), an agent .pt file or a zoo name")
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--onnx", action="store_true", help="write the policy as ONNX")
    what.add_argument("--zoo", metavar="NAME", help="put the run into the model zoo under NAME")
    parser.add_argument(
        "--out", type=output_file, help="the ONNX file (default: <source>.onnx beside the agent file)"
    )
    parser.add_argument("--description", default="", help="the zoo card's description (with --zoo)")
    return parser


def main(argv: list[str], prog: str) -> int:
    args = build_parser(prog).parse_args(argv)
    from mushroom_loco.deployment.sources import resolve_policy
    from mushroom_loco.experiments.common.checkpoints import CheckpointDamaged

    try:
        source = resolve_policy(args.source)
    except (FileNotFoundError, ValueError, CheckpointDamaged) as err:
        raise CommandError(str(err)) from None
    if args.zoo:
        from mushroom_loco.zoo.export import export as export_to_zoo

        if source.agent_path.name != "agent_best.pt":
            raise CommandError(f"--zoo takes a finished run folder (with agent_best.pt), not {args.source!r}")
        export_to_zoo(source.agent_path.parent, args.zoo, args.description)
        print(f"zoo policy {args.zoo!r} written")
        return 0
    from mushroom_loco.algorithms import BatchedPPO
    from mushroom_loco.algorithms.checkpoint import CheckpointError
    from mushroom_loco.deployment.onnx_policy import export_onnx

    out = args.out or source.agent_path.with_suffix(".onnx")
    try:
        agent = BatchedPPO.load(source.agent_path)
    except CheckpointError as err:
        raise CommandError(str(err)) from None
    metadata = {"env_name": source.env_name, "env_options": source.env_options, "source": source.label}
    export_onnx(agent, out, metadata)
    print(f"{out}: obs {agent.obs_dim} -> action {agent.act_dim} (env {source.env_name})")
    return 0

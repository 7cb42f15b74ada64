"""``mushroom-loco play CHECKPOINT``: watch a trained agent on its env, the action prior off.

With a display it opens MuJoCo's viewer in real time and the keyboard steers the goal (the keys are
printed at the start, see ``mushroom_loco.viewer``); without one (no DISPLAY / WAYLAND_DISPLAY), or
with ``--video``, it writes an MP4 instead. The env defaults to the run's own: ``env_name`` of the
``config.json`` next to the checkpoint, and for APEX runs their evaluation env (``pd_law``,
``randomization`` as trained, pushes as ``eval_pushes``)."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from mushroom_loco.cli.common import CommandError, HelpFormatter, has_display, parse_key_values
from mushroom_loco.utils.command_line import bounded, output_file, positive_int

FRAME_SIZE = bounded(int, 16, 4096)  # pixels of a video frame side


def build_parser(prog: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=prog, description=__doc__.replace("``", ""), formatter_class=HelpFormatter
    )
    parser.add_argument(
        "checkpoint",
        type=Path,
        help="BatchedPPO checkpoint (.pt), GAIL-family agent (.msh), or the name of a zoo policy "
        "(mushroom-loco zoo lists them)",
    )
    parser.add_argument("--env", help="env name (default: env_name of the config.json beside the checkpoint)")
    parser.add_argument(
        "--video",
        type=output_file,
        nargs="?",
        const=Path("play.mp4"),
        help="write this MP4 instead of opening the viewer (bare --video: play.mp4, also without a display)",
    )
    parser.add_argument(
        "--steps", type=positive_int, help="control steps to run (default: viewer until closed, video 500)"
    )
    parser.add_argument(
        "--seed", type=int, default=0, help="seed of the env (start states, goals, randomization)"
    )
    parser.add_argument(
        "--stochastic", action="store_true", help="sample actions instead of the policy's mean"
    )
    parser.add_argument("--prior-weight", type=float, default=0.0, help="action-prior weight (0: deployment)")
    parser.add_argument(
        "--goal",
        type=_floats,
        help="goal vector held throughout, comma-separated in the env's goal layout (see 'envs NAME')",
    )
    parser.add_argument("--width", type=FRAME_SIZE, default=640, help="video frame width in pixels")
    parser.add_argument("--height", type=FRAME_SIZE, default=360, help="video frame height in pixels")
    parser.add_argument(
        "--env-option",
        action="append",
        metavar="KEY=VALUE",
        help="keyword argument of LocoEnv.make (value as JSON), overriding the run's; repeatable",
    )
    return parser


def main(argv: list[str], prog: str) -> int:
    args = build_parser(prog).parse_args(argv)
    zoo_name = _zoo_name(args.checkpoint)
    if zoo_name is None and not args.checkpoint.is_file():
        raise CommandError(f"no checkpoint at {args.checkpoint}, and no zoo policy of that name")
    config = {} if zoo_name else _run_config(args.checkpoint)
    video = args.video if args.video is not None or has_display() else Path("play.mp4")
    if video is not None:
        os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: offscreen without a display
    from mushroom_loco.algorithms import CheckpointError
    from mushroom_loco.environments import UnknownEnvironmentError
    from mushroom_loco.viewer import PlayError, load_agent, play

    if zoo_name:
        from mushroom_loco.zoo import load_policy

        policy = load_policy(zoo_name)
        env_name, run_options, agent = args.env or policy.entry.env_name, policy.env_options(), policy.agent
    else:
        env_name, run_options, agent = args.env or config.get("env_name"), env_options_of_run(config), None
    if not env_name:
        raise CommandError(f"no config.json with env_name beside {args.checkpoint}; pass --env NAME")
    env_options = {**run_options, **parse_key_values(args.env_option, "--env-option")}
    try:
        agent = agent or load_agent(args.checkpoint)
        written = play(
            agent,
            env_name,
            video=video,
            n_steps=args.steps,
            seed=args.seed,
            deterministic=not args.stochastic,
            prior_weight=args.prior_weight,
            goal=args.goal,
            width=args.width,
            height=args.height,
            env_options=env_options,
        )
    except (CheckpointError, UnknownEnvironmentError, PlayError) as err:
        raise CommandError(str(err)) from None
    if written is not None:
        print(f"wrote {written}")
    return 0


def env_options_of_run(config: dict) -> dict:
    """The env options of a run's evaluation env (``experiments.evaluation_envs``)."""
    from mushroom_loco.experiments.evaluation_envs import evaluation_env_options

    return evaluation_env_options(config)


def _zoo_name(checkpoint: Path) -> str | None:
    """``checkpoint`` as a zoo policy's name (a bare name that is no file), else None."""
    if checkpoint.is_file() or len(checkpoint.parts) != 1 or checkpoint.suffix:
        return None
    from mushroom_loco.zoo import ZOO

    return str(checkpoint) if str(checkpoint) in ZOO else None


def _run_config(checkpoint: Path) -> dict:
    path = checkpoint.parent / "config.json"
    if not path.is_file():
        return {}
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError:
        return {}


def _floats(text: str) -> list[float]:
    try:
        return [float(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None

"""``mushroom-loco envs [NAME]``: the registered environment names, or one environment's layout
(observation groups with each term's slice, actions = joint names, goal, dt, horizon), so that a
policy's inputs and outputs can be read off without opening the code."""

from __future__ import annotations

import argparse
import json

from mushroom_loco.cli.common import CommandError, HelpFormatter, parse_key_values

SUMMARY = __doc__.split("\n\n")[0]


def build_parser(prog: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog=prog, description=SUMMARY, formatter_class=HelpFormatter)
    parser.add_argument(
        "name",
        nargs="?",
        help="an environment name, e.g. UnitreeA1.straight.torque; without it: list every registered name",
    )
    parser.add_argument("--json", action="store_true", help="print JSON instead of text")
    parser.add_argument(
        "--env-option",
        action="append",
        metavar="KEY=VALUE",
        help="keyword argument of LocoEnv.make (value as JSON, e.g. pushes=false); repeatable",
    )
    return parser


def main(argv: list[str], prog: str) -> int:
    args = build_parser(prog).parse_args(argv)
    if args.name is None:
        names = registered_env_names()
        print(json.dumps(names, indent=2) if args.json else "\n".join(names))
        return 0
    layout = env_layout(args.name, **parse_key_values(args.env_option, "--env-option"))
    print(json.dumps(layout, indent=2) if args.json else format_layout(layout))
    return 0


def registered_env_names() -> list[str]:
    """Every valid ``LocoEnv.make`` name (``environments.environment_names``)."""
    from mushroom_loco.environments import environment_names

    return environment_names()


def env_layout(name: str, **env_options) -> dict:
    """What a policy on env ``name`` sees and commands, as plain data."""
    import numpy as np

    from mushroom_loco.environments import LocoEnv, UnknownEnvironmentError

    try:
        env = LocoEnv.make(name, **env_options)
    except UnknownEnvironmentError as err:
        raise CommandError(str(err)) from None
    info, core = env.info, env.core
    groups = {}
    for group, observation in core.observations.items():
        groups[group] = {
            "dim": observation.dim,
            "where": "returned by reset/step" if group == "policy" else f'info["obs_{group}"]',
            "terms": {term: [s.start, s.stop] for term, s in observation.slices.items()},
            "scales": {term: np.asarray(v, dtype=float).tolist() for term, v in observation.scales.items()},
        }
    goal = env.goal_space
    layout = {
        "name": name,
        "class": type(env).__name__,
        "robot": env.robot.name,
        "control": env.control.name,
        "dt": float(info.dt),
        "horizon": int(info.horizon),
        "gamma": float(info.gamma),
        "goal": {
            "names": list(getattr(goal, "names", ())),
            "low": [float(v) for v in goal.low],
            "high": [float(v) for v in goal.high],
            "set_by": _goal_source(env),
        },
        "observation_groups": groups,
        "actions": {
            "dim": int(info.action_space.shape[0]),
            "names": list(env.robot.joint_names),
            "low": float(info.action_space.low.min()),
            "high": float(info.action_space.high.max()),
        },
        "reward_groups": {group: dict(terms) for group, terms in core.reward.groups.items()},
    }
    env.stop()
    core.close()
    return layout


def _goal_source(env) -> str:
    reference = getattr(env, "reference", None)
    if reference is not None and getattr(reference, "commands_from_clip", False):
        return "the reference clip, every step (ReferenceMotion.commands_from_clip)"
    hooks = [type(hook).__name__ for hook in env.core.hooks]
    if "CommandResampler" in hooks:
        return "drawn from the ranges at reset and every few seconds (CommandResampler)"
    return "drawn at reset from the task's goals"


def format_layout(layout: dict) -> str:
    dt = layout["dt"]
    goal = layout["goal"]
    lines = [
        f"{layout['name']}  ({layout['class']}, robot {layout['robot']}, control {layout['control']})",
        f"dt {dt:g} s ({1 / dt:g} Hz), horizon {layout['horizon']} steps ({layout['horizon'] * dt:g} s), "
        f"gamma {layout['gamma']:g}",
        f"goal ({len(goal['names'])}): {goal['set_by']}",
    ]
    for name, low, high in zip(goal["names"], goal["low"], goal["high"]):
        lines.append(f"  {name:<24} [{low:g}, {high:g}]")
    for group, spec in layout["observation_groups"].items():
        lines.append(f"observation group {group!r} ({spec['dim']}), {spec['where']}:")
        for term, (start, stop) in spec["terms"].items():
            scale = spec["scales"].get(term)
            suffix = f"  x {scale}" if scale is not None else ""
            lines.append(f"  {start:>3}:{stop:<3} {term}{suffix}")
    actions = layout["actions"]
    lines.append(
        f"actions ({actions['dim']}) in [{actions['low']:g}, {actions['high']:g}], the robot's joints:"
    )
    lines += [f"  {i:>3}     {name}" for i, name in enumerate(actions["names"])]
    if layout["reward_groups"]:
        lines.append("reward groups:")
        for group, terms in layout["reward_groups"].items():
            lines.append(f"  {group}: " + ", ".join(f"{t} {w:g}" for t, w in terms.items()))
    return "\n".join(lines)

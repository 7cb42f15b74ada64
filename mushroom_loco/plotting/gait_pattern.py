"""Gait patterns of a multi-gait policy (APEX, Figure 4): foot contacts over time while φ
is held in each gait's interval, and contact statistics that let a reader check a gait by numbers.

``gait_pattern`` rolls out the deterministic policy with the action prior off (deployment) once per
held phase; ``plot_gait_pattern`` draws one panel per gait, a row per foot, a red dot per step the
foot touches the ground; ``contact_statistics`` gives each foot's duty factor and which foot pairs
move together (trot: the diagonal pairs, pace: the lateral pairs, pronk: all four feet, bound: the
front and the rear pair); ``reference_contacts`` gives the same contacts for a reference clip.

    python -m mushroom_loco.plotting.gait_pattern --agent logs/0/agent_best.pt \\
        --env_name UnitreeGo2.gaits --out gait_pattern.png --n_steps 150
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import mujoco
import numpy as np

from mushroom_loco.datasets import TrajectoryDataset
from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.motion.multi_gait import MultiGaitReference
from mushroom_loco.environments.motion.reference import clip_foot_contacts
from mushroom_loco.evaluation.footfalls import (  # noqa: F401 (re-exported: their old home)
    PAIR_KINDS,
    GaitStatistics,
    _leg,
    contact_statistics,
)
from mushroom_loco.kinematics.layout import StateLayout
from mushroom_loco.kinematics.view import StateView
from mushroom_loco.robots import get_robot
from mushroom_loco.utils.command_line import output_file
from mushroom_loco.utils.files import atomic_path


def multi_gait_reference(env: BatchedLocoEnv) -> MultiGaitReference:
    """The env's ``MultiGaitReference`` hook, or a ValueError naming what to use instead."""
    for hook in env.core.hooks:
        if isinstance(hook, MultiGaitReference):
            return hook
    raise ValueError("the env has no MultiGaitReference hook; use a multi-gait task such as UnitreeGo2.gaits")


def gait_pattern(
    agent, env: BatchedLocoEnv, n_steps: int = 150, phases: Sequence[float] | None = None, world: int = 0
) -> dict[str, np.ndarray]:
    """Foot contacts (n, n_feet) of world ``world`` per gait, φ held at each value of ``phases``
    (default: every interval's midpoint), the deterministic policy acting with the prior off.

    Each gait starts a fresh episode (with RSI: at a random frame of that gait's clip). A rollout
    ends early where the world falls or times out, so n ≤ ``n_steps`` (contacts after a fall say
    nothing about a gait). The agent's ``deterministic`` flag, the prior weight and the held phase
    are restored afterwards.
    """
    if n_steps < 1:
        raise ValueError(f"gait_pattern needs n_steps >= 1, got {n_steps}")
    if not 0 <= world < env.n_worlds:
        raise ValueError(f"world {world} out of range for an env of {env.n_worlds} worlds")
    reference = multi_gait_reference(env)
    if phases is None:
        phases = [reference.midpoint(k) for k in range(reference.n_gaits)]
    names = [reference.names[reference.gait_of(phase)] for phase in phases]
    if len(set(names)) != len(names):
        raise ValueError(f"give one phase per gait; the phases {list(phases)} fall in the gaits {names}")
    core = env.core
    was_deterministic, was_held = agent.deterministic, reference.held
    prior_weight = core.progress.action_prior_weight
    env.set_training_progress(action_prior_weight=0.0)
    agent.deterministic = True
    patterns = {}
    try:
        for name, phase in zip(names, phases):
            reference.hold_phase(phase)
            obs, _ = env.reset()
            contacts = []
            for _ in range(n_steps):
                actions = np.asarray(agent.draw_action(obs)).reshape(env.n_worlds, -1)
                obs, _, absorbing, info = env.step(actions)
                if absorbing[world]:
                    break
                contacts.append(core.view().foot_contacts[world].copy())
                if info["timeout"][world]:
                    break
            patterns[name] = np.array(contacts, dtype=bool).reshape(-1, len(core.robot.foot_geoms))
    finally:
        reference.hold_phase(was_held)
        agent.deterministic = was_deterministic
        env.set_training_progress(action_prior_weight=prior_weight)
    return patterns


def plot_gait_pattern(
    patterns: dict[str, np.ndarray],
    foot_names: Sequence[str],
    dt: float,
    path: str | Path,
    phases: dict[str, float] | None = None,
) -> Path:
    """One panel per gait (a row per foot, a red dot per step in contact), titled with the gait and,
    if given, its held φ and the pairing ``contact_statistics`` finds."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not patterns:
        raise ValueError("plot_gait_pattern needs at least one gait pattern")
    labels = [_leg(name) for name in foot_names]
    longest = max(max(len(c) for c in patterns.values()), 1)  # one time axis: a short (fallen) run shows
    fig, axes = plt.subplots(
        len(patterns), 1, figsize=(8, 1.3 + 0.35 * len(labels) * len(patterns)), squeeze=False
    )
    for ax, (gait, contacts) in zip(axes[:, 0], patterns.items()):
        contacts = np.asarray(contacts, dtype=bool)
        steps, feet = np.nonzero(contacts)
        ax.scatter(steps * dt, feet, s=14, color="red", marker="o")
        ax.set_yticks(range(len(labels)), labels)
        ax.set_ylim(len(labels) - 0.5, -0.5)
        ax.set_xlim(-dt, longest * dt)
        title = gait if phases is None or gait not in phases else f"{gait} (φ = {phases[gait]:.3f})"
        if len(contacts):
            title += f" — pairing: {contact_statistics(contacts, foot_names).pairing}"
        ax.set_title(title, fontsize=10)
        ax.grid(axis="x", alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100)
    plt.close(fig)
    return Path(path)


def reference_contacts(clip: TrajectoryDataset, margin: float = 0.01) -> np.ndarray:
    """(T, n_feet) contacts of a reference clip: its ``contacts`` field if it has one, else a foot
    whose site (forward kinematics of qpos) is below foot radius + ``margin`` (m). FK rather than
    ``feet_pos``: the APEX clips' feet_pos are the retargeting's targets, off the joints' FK by the
    IK residual, and the FK feet are what the imitation foot term compares against."""
    if clip.contacts is not None:
        return np.asarray(clip.contacts, dtype=bool)
    robot = get_robot(clip.robot)
    model = mujoco.MjModel.from_xml_path(str(robot.mjcf_path))
    view = StateView(StateLayout.from_model(model, robot), robot, model, clip.qpos, clip.qvel)
    return clip_foot_contacts(clip, view, robot, margin)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--agent", type=Path, required=True, help="a BatchedPPO checkpoint (agent_best.pt)")
    parser.add_argument("--env_name", default="UnitreeGo2.gaits")
    parser.add_argument("--out", type=output_file, default=Path("gait_pattern.png"))
    parser.add_argument("--n_steps", type=int, default=150)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--pd_law", default="python", help="the PD law the agent was trained with")
    args = parser.parse_args(argv)
    from mushroom_loco.algorithms.ppo import BatchedPPO  # torch: only when plotting a policy

    agent = BatchedPPO.load(args.agent)
    env = BatchedLocoEnv(
        args.env_name, 1, seed=args.seed, n_threads=1, pushes=False, randomization=None, pd_law=args.pd_law
    )
    try:
        reference = multi_gait_reference(env)
        patterns = gait_pattern(agent, env, args.n_steps)
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    phases = {name: reference.midpoint(name) for name in patterns}
    feet = env.core.robot.foot_geoms
    plot_gait_pattern(patterns, feet, env.info.dt, args.out, phases)
    for name, contacts in patterns.items():
        if len(contacts) == 0:
            print(f"{name}: fell at once")
            continue
        stats = contact_statistics(contacts, feet)
        duty = ", ".join(f"{leg} {d:.2f}" for leg, d in stats.duty.items())
        print(f"{name} (φ = {phases[name]:.3f}, {len(contacts)} steps): pairing {stats.pairing}; duty {duty}")
    print("wrote", args.out)
    env.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())

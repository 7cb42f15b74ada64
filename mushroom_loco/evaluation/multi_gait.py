"""A multi-gait policy shown as the APEX paper shows it (section 2.3): the footfall pattern of each
gait while its phase interval is held (Figure 4), gait switches within an episode without falling,
and the velocity sweep (Figure 14: forward and yaw-rate commands, the tracking error per gait).

All three run the deterministic policy with the prior off on ``UnitreeGo2.gaits`` worlds
(``MultiGaitReference``); the sweep needs an env of ``sampled_commands=True, command_interval=None``
so that the commands it sets hold for the whole episode.
"""

from __future__ import annotations

import numpy as np

from mushroom_loco.environments.core.batched import BatchedLocoEnv
from mushroom_loco.environments.motion.multi_gait import MultiGaitReference


def _reference(env: BatchedLocoEnv) -> MultiGaitReference:
    reference = next((h for h in env.core.hooks if isinstance(h, MultiGaitReference)), None)
    if reference is None:
        raise ValueError("expected an env of several gaits (UnitreeGo2.gaits: a MultiGaitReference hook)")
    return reference


def _rollout(agent, env: BatchedLocoEnv, n_steps: int, on_reset=None):
    """(contacts (T, N, feet), heading-frame velocities (T, N, 2), yaw rates (T, N), episode lengths,
    fell) of the deterministic policy, prior off; ``on_reset(env)`` runs right after the reset."""
    core, n = env.core, env.n_worlds
    env.set_training_progress(action_prior_weight=0.0)
    was_deterministic, agent.deterministic = agent.deterministic, True
    obs, _ = env.reset()
    if on_reset is not None:
        on_reset(env)
        obs = core.observe("policy")
    alive, fell = np.ones(n, dtype=bool), np.zeros(n, dtype=bool)
    length = np.zeros(n, dtype=int)
    contacts = np.zeros((n_steps, n, len(core.robot.feet)), dtype=bool)
    velocity, yaw_rate = np.zeros((n_steps, n, 2)), np.zeros((n_steps, n))
    for t in range(n_steps):
        obs, _, absorbing, info = env.step(np.asarray(agent.draw_action(obs)).reshape(n, -1), mask=alive)
        view = core.view()
        contacts[t] = view.foot_contacts
        velocity[t] = view.to_heading(core.qvel[:, core._idx.lin_vel])[:, :2]
        # the free joint's angular velocity is in the base frame: the yaw rate is its world z
        yaw_rate[t] = np.einsum("nij,nj->ni", view.base_rotation, core.qvel[:, core._idx.ang_vel])[:, 2]
        length += alive
        fell |= absorbing & alive
        alive &= ~(absorbing | info["timeout"])
        if not alive.any():
            break
    agent.deterministic = was_deterministic
    return contacts, velocity, yaw_rate, length, fell


def held_gait_footfalls(agent, env: BatchedLocoEnv, n_steps: int = 300) -> dict[str, dict]:
    """Per gait, its phase held at the interval's midpoint (the authors' selection): the feet's
    pairing, in-phase pairs, duty factors and touchdowns per second (world 0 of ``env``; Figure 4)."""
    from mushroom_loco.evaluation.footfalls import contact_statistics
    from mushroom_loco.evaluation.walking import touchdowns_per_second

    reference = _reference(env)
    feet = env.core.robot.feet
    out = {}
    try:
        for name in reference.names:
            reference.hold_phase(reference.midpoint(name))
            contacts, _, _, length, fell = _rollout(agent, env, n_steps)
            world = contacts[: max(length[0], 2), 0]
            stats = contact_statistics(world, feet)
            out[name] = {
                "steps": int(length[0]),
                "fell": bool(fell[0]),
                "pairing": stats.pairing,
                "in_phase": ["-".join(pair) for pair in stats.in_phase],
                "duty": {foot.split("_")[0]: round(float(d), 3) for foot, d in zip(feet, world.mean(0))},
                "touchdowns_per_s": round(float(touchdowns_per_second(world, env.core.dt).mean()), 3),
            }
    finally:
        reference.hold_phase(None)
    return out


def gait_switching(agent, env: BatchedLocoEnv, n_steps: int = 1000) -> dict[str, float]:
    """Episodes of an env with ``gait_switch_interval``: how many switches happened and how many
    worlds fell (a policy that switches gaits cleanly keeps every world up)."""
    reference = _reference(env)
    if reference.switch_interval is None:
        raise ValueError("expected an env with gait_switch_interval (gaits switched within episodes)")
    switches = np.zeros(env.n_worlds, dtype=int)
    last = {}

    def remember(env):
        last["gait"] = reference.gait.copy()

    class Counting:  # counts the switches after every step of the rollout
        deterministic = True

        def draw_action(self, obs):
            gait = reference.gait.copy()
            if "gait" in last:
                switches[:] += gait != last["gait"]
            last["gait"] = gait
            return agent.draw_action(obs)

    counting = Counting()
    _, _, _, length, fell = _rollout(counting, env, n_steps, on_reset=remember)
    return {
        "fall_rate": float(fell.mean()),
        "episode_length": float(length.mean()),
        "switches_per_world": float(switches.mean()),
    }


def velocity_sweep(
    agent,
    env: BatchedLocoEnv,
    gait: str,
    forward: tuple[float, ...] = (0.0, 0.5, 1.0, 1.5, 2.0),
    yaw: tuple[float, ...] = (-1.5, 0.0, 1.5),
    n_steps: int = 250,
    skip_steps: int = 50,
) -> list[dict[str, float]]:
    """Figure 14: each (forward, yaw-rate) command held for an episode of ``gait``; the RMS errors
    of the heading-frame forward velocity and of the yaw rate after ``skip_steps``. ``env`` needs
    one world per command (``len(forward) · len(yaw)``) and fixed commands (``command_interval=None``)."""
    reference = _reference(env)
    commands = np.array([[vx, 0.0, wz] for vx in forward for wz in yaw])
    if env.n_worlds != len(commands):
        raise ValueError(
            f"the sweep has {len(commands)} commands; give an env of that many worlds, not {env.n_worlds}"
        )
    if reference.commands_from_clip:
        raise ValueError("the sweep sets its own commands: build the env with sampled_commands=True")
    if n_steps <= skip_steps:
        raise ValueError(f"need n_steps > skip_steps, got {n_steps} and {skip_steps}")
    reference.hold_phase(reference.midpoint(gait))
    try:
        _, velocity, yaw_rate, length, fell = _rollout(
            agent, env, n_steps, on_reset=lambda env: env.core.set_goal(np.arange(env.n_worlds), commands)
        )
    finally:
        reference.hold_phase(None)
    rows = []
    for i, (vx, _, wz) in enumerate(commands):
        steps = slice(skip_steps, max(length[i], skip_steps + 1))
        rows.append(
            {
                "gait": gait,
                "command_vx": float(vx),
                "command_yaw": float(wz),
                "vel_x_rms": float(np.sqrt(np.mean((velocity[steps, i, 0] - vx) ** 2))),
                "yaw_rms": float(np.sqrt(np.mean((yaw_rate[steps, i] - wz) ** 2))),
                "fell": bool(fell[i]),
            }
        )
    return rows

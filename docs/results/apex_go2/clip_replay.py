"""Can the Go2's PD controller replay each APEX clip open loop? The PD target is the clip's joint
angles at every step (a = (q_ref − q0) / 0.25, prior off), from the clip's own state (RSI), no
pushes or randomization; at the Go2's gains (kp 20, kd 0.5) and stiffer ones. Reports the feet's
pairing against the clip's, duty factors, the forward speed against the clip's command and the
joint error — what a policy has to add to the clip to walk it.

    python docs/results/apex_go2/clip_replay.py --out docs/results/apex_go2/authors/clip_replay.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from mushroom_loco.environments import BatchedLocoEnv
from mushroom_loco.evaluation.footfalls import contact_statistics

GAITS = ("pace", "pronk", "trot", "canter")


def replay(gait: str, kp_factor: float = 1.0, n_steps: int = 500, seed: int = 1) -> dict:
    env = BatchedLocoEnv(
        f"UnitreeGo2.{gait}",
        1,
        seed=seed,
        n_threads=1,
        pushes=False,
        randomization=None,
        reference_state_init=True,
    )
    core = env.core
    reference = next(h for h in core.hooks if hasattr(h, "foot_contacts") and hasattr(h, "frame"))
    control = core.control
    control.kp *= kp_factor
    control.kd *= np.sqrt(kp_factor)  # the same damping ratio
    env.set_training_progress(action_prior_weight=0.0)
    env.reset()
    contacts, forward, joint_error = [], [], []
    for _ in range(n_steps):
        target = reference.joint_pos[reference.frame]
        _, _, absorbing, _ = env.step((target - control.default_pose) / control.action_scale)
        view = core.view()
        contacts.append(view.foot_contacts[0].copy())
        forward.append(view.to_heading(core.qvel[:, core._idx.lin_vel])[0, 0])
        joint_error.append(
            np.sqrt(
                np.mean((core.qpos[0, core.layout.joint_pos] - reference.joint_pos[reference.frame[0]]) ** 2)
            )
        )
        if absorbing[0]:
            break
    contacts = np.array(contacts)
    stats = contact_statistics(contacts, core.robot.feet)
    clip = contact_statistics(reference.foot_contacts, core.robot.feet)
    return {
        "gait": gait,
        "kp_factor": kp_factor,
        "steps": len(contacts),
        "fell": bool(len(contacts) < n_steps),
        "pairing": stats.pairing,
        "clip_pairing": clip.pairing,
        "in_phase": ["-".join(pair) for pair in stats.in_phase],
        "duty": np.round(contacts.mean(0), 2).tolist(),
        "clip_duty": np.round(reference.foot_contacts.mean(0), 2).tolist(),
        "forward_speed": round(float(np.mean(forward[100:])), 3) if len(forward) > 100 else None,
        "clip_speed": round(float(reference.clip.goals[:, 0].mean()), 3),
        "joint_rms": round(float(np.mean(joint_error)), 3),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="json file of the replays")
    args = parser.parse_args()
    rows = [replay(gait, factor) for gait in GAITS for factor in (1.0, 2.0, 4.0)]
    for row in rows:
        print(
            f"{row['gait']:7s} kp×{row['kp_factor']:.0f}: {row['steps']} steps, pairing {row['pairing']} "
            f"(clip {row['clip_pairing']}), duty {row['duty']} (clip {row['clip_duty']}), "
            f"v {row['forward_speed']} (clip {row['clip_speed']}), joint RMS {row['joint_rms']} rad"
        )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()

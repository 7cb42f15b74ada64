"""Spike for issue 26: MuJoCo Warp (`mujoco-warp==4.0.0`, Warp's CPU device here) against C MuJoCo
on our own models, from the same start states and controls.

    pip install mujoco-warp==4.0.0 warp-lang   # not a project dependency yet
    python docs/results/warp_spike/agreement.py --env UnitreeA1.straight.torque --worlds 16 --steps 20

Builds the env's compiled model (ours: `LocoWorlds.model`), draws N start states with the env's
own reset, applies the same random controls for `--steps` control steps of `n_substeps` physics
steps each, and prints the largest qpos/qvel difference per control step, then world-steps/s of
each engine (Warp timed after a warm-up step, so its kernel compile is not counted; the compile
time is printed on its own).
"""

from __future__ import annotations

import argparse
import json
import time

import mujoco
import numpy as np


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="UnitreeA1.straight.torque")
    parser.add_argument("--worlds", type=int, default=16)
    parser.add_argument("--steps", type=int, default=20, help="control steps compared")
    parser.add_argument("--scale", type=float, default=0.3, help="uniform control amplitude (x ctrlrange)")
    parser.add_argument("--json", default="")
    args = parser.parse_args()

    import warp as wp

    import mujoco_warp as mjw
    from mushroom_loco.environments import BatchedLocoEnv

    env = BatchedLocoEnv(args.env, args.worlds, seed=0, n_threads=1)
    env.reset()
    core = env.core
    model, n = core.model, args.worlds
    n_sub = core.n_substeps
    datas = core.datas
    rng = np.random.default_rng(0)
    low, high = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    ctrls = rng.uniform(low * args.scale, high * args.scale, (args.steps, n, model.nu))

    t0 = time.perf_counter()
    wmodel = mjw.put_model(model)
    wdata = mjw.put_data(model, datas[0], nworld=n, nconmax=64 * n, njmax=256 * n)
    wdata.qpos.assign(wp.array(np.stack([d.qpos for d in datas]), dtype=float))
    wdata.qvel.assign(wp.array(np.stack([d.qvel for d in datas]), dtype=float))
    mjw.forward(wmodel, wdata)
    wp.synchronize()
    setup = time.perf_counter() - t0

    refs = [mujoco.MjData(model) for _ in range(n)]
    for ref, data in zip(refs, datas):
        ref.qpos[:], ref.qvel[:] = data.qpos, data.qvel
        mujoco.mj_forward(model, ref)

    rows, compile_s = [], None
    for t in range(args.steps):
        for ref, ctrl in zip(refs, ctrls[t]):
            ref.ctrl[:] = ctrl
            mujoco.mj_step(model, ref, nstep=n_sub)
        wdata.ctrl.assign(wp.array(ctrls[t], dtype=float))
        start = time.perf_counter()
        for _ in range(n_sub):
            mjw.step(wmodel, wdata)
        wp.synchronize()
        if compile_s is None:
            compile_s = time.perf_counter() - start
        qpos, qvel = wdata.qpos.numpy(), wdata.qvel.numpy()
        want_qpos = np.stack([r.qpos for r in refs])
        want_qvel = np.stack([r.qvel for r in refs])
        rows.append(
            {
                "step": t + 1,
                "qpos_max_abs": float(np.abs(qpos - want_qpos).max()),
                "qvel_max_abs": float(np.abs(qvel - want_qvel).max()),
                "base_z_warp": float(qpos[:, 2].mean()),
                "base_z_c": float(want_qpos[:, 2].mean()),
            }
        )
        print(json.dumps(rows[-1]))

    reps = 5
    start = time.perf_counter()
    for _ in range(reps * n_sub):
        mjw.step(wmodel, wdata)
    wp.synchronize()
    warp_rate = reps * n / (time.perf_counter() - start)
    start = time.perf_counter()
    for _ in range(reps):
        for ref in refs:
            mujoco.mj_step(model, ref, nstep=n_sub)
    c_rate = reps * n / (time.perf_counter() - start)
    summary = {
        "env": args.env,
        "worlds": n,
        "device": str(wp.get_device()),
        "setup_s": setup,
        "first_step_s (kernel compile or cache load)": compile_s,
        "warp_control_steps_per_s": warp_rate,
        "c_mujoco_one_thread_control_steps_per_s": c_rate,
        "max_qpos_diff": max(r["qpos_max_abs"] for r in rows),
        "max_qvel_diff": max(r["qvel_max_abs"] for r in rows),
    }
    print(json.dumps(summary, indent=1))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"rows": rows, "summary": summary}, f, indent=1)


if __name__ == "__main__":
    main()

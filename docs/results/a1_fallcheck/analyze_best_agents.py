import sys, json
import numpy as np
from mushroom_loco.algorithms import GAILfO
from mushroom_loco.environments import LocoEnv, FallLimits
from mushroom_loco.rotations import quat_to_rpy
out = {}
for name in ("before", "after"):
    agent = GAILfO.load(f"/tmp/demo_{name}/runs/algorithm__GAILfO/0/agent_best.msh")
    agent.deterministic = True
    env = LocoEnv.make("UnitreeA1.straight.torque", seed=123, fall_limits=FallLimits(10.0, 10.0, -10.0))
    obs = env.reset()
    start = env.base_height
    z, rp, vx = [], [], []
    for t in range(1000):
        obs, *_ = env.step(np.asarray(agent.draw_action(obs)).reshape(-1))
        z.append(env.base_height); rp.append(quat_to_rpy(env.data.qpos[3:7])[:2]); vx.append(env.data.qvel[0])
    z, rp, vx = np.array(z), np.abs(np.array(rp)), np.array(vx)
    def first(mask):
        idx = np.flatnonzero(mask); return int(idx[0]) + 1 if len(idx) else None
    tilt = (rp[:, 0] > 0.2793) | (rp[:, 1] > 0.192)
    out[name] = dict(
        best=json.load(open(f"/tmp/demo_{name}/runs/algorithm__GAILfO/0/best.json")),
        old_rule_end=first(tilt | (z < start - 0.24)), new_rule_end=first(tilt | (z < 0.19)),
        z_at_100=float(z[99]), z_median_last_500=float(np.median(z[500:])), z_min=float(z.min()),
        mean_vx=float(vx.mean()))
print(json.dumps(out, indent=1))

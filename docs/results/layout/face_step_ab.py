"""A/B timing of the batched face's step and reset loop (A1, N=32) and the Go2 runner rollout."""
import sys, time, json
import numpy as np
try:
    from mushroom_loco.environments import BatchedLocoEnv
except ImportError:
    from mushroom_loco.environments.vector import BatchedLocoEnv
def loop(name, n, steps, **kw):
    env = BatchedLocoEnv(name, n, seed=0, n_threads=1, **kw)
    env.reset()
    a = np.zeros((n, env.info.action_space.shape[0]))
    t = time.process_time()
    for _ in range(steps):
        _, _, absorbing, info = env.step(a)
        done = absorbing | info["timeout"]
        if done.any():
            env.reset(done)
    return n * steps / (time.process_time() - t)
out = {"a1_N32": loop("UnitreeA1.straight.torque", 32, 300), "go2_N32": loop("UnitreeGo2.trot", 32, 150)}
print(json.dumps(out))

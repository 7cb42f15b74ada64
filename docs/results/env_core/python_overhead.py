import time, numpy as np, mujoco, sys
import mushroom_loco.environments as E
mods = [m for m in ("mushroom_loco.environments.core.worlds", "mushroom_loco.environments.core.single") if m in sys.modules]
for m in mods:
    if hasattr(sys.modules[m], "mujoco"):
        class Fake:
            def __getattr__(self, k): return getattr(mujoco, k)
            @staticmethod
            def mj_step(*a, **k): pass
        sys.modules[m].mujoco = Fake()
from mushroom_loco.environments import LocoEnv
for name in ("UnitreeA1.straight.torque", "UnitreeA1.straight.position"):
    env = LocoEnv.make(name, seed=0); env.reset()
    acts = np.random.default_rng(0).uniform(-0.1, 0.1, (5000, 12))
    best = 1e9
    for r in range(5):
        t0 = time.perf_counter()
        for a in acts: env.step(a)
        best = min(best, (time.perf_counter() - t0) / len(acts) * 1e6)
    print(name, f"{best:.1f} us python per step")

"""A/B: VectorCore collection speed (rollout.py's vector_core loops) on one tree."""
import json, sys, time
sys.path.insert(0, "benchmarks")
import rollout
out = {}
for n in (8, 32):
    out[f"vector_core_N{n}"] = rollout.vector_steps_per_s(n, 6400)
out["core_1_env"] = rollout.core_steps_per_s(3000)
print(json.dumps(out))

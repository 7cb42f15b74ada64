import json, sys, tempfile
sys.path.insert(0, "tests/regression")
from a1_cases import run_experiment
with tempfile.TemporaryDirectory() as d:
    rows = run_experiment(d)
json.dump(rows, open(sys.argv[1], "w"))
print(rows[-1])

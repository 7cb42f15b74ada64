"""Cross-version resume: start the tiny thesis experiment with one tree (1 epoch, checkpoint every
epoch), continue it with another (3 epochs); print the rows."""
import json, sys
sys.path.insert(0, "tests/regression")
from a1_cases import EXPERIMENT, EXPERT
from mushroom_loco.experiments.imitation import experiment, read_metrics
out, n_epochs = sys.argv[1], int(sys.argv[2])
cfg = {**EXPERIMENT, "n_epochs": n_epochs, "checkpoint_every": 1}
experiment(dataset_path="/tmp/a1_expert_small.npz", results_dir=out, **cfg)
rows = read_metrics(f"{out}/{cfg['seed']}")
print(json.dumps([{k: v for k, v in r.items() if k != "wall_time"} for r in rows]))

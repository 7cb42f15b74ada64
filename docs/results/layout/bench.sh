#!/usr/bin/env bash
# before (base tree) and after (this tree), alternating, in one run on this machine
set -u
PY=/work/main/.venv/bin/python
OUT=/work/notes/bench
mkdir -p $OUT
for round in 1 2; do
  for tree in base main; do
    (cd /work/$tree && PYTHONPATH=/work/$tree $PY benchmarks/rollout.py --steps 6400 --rounds 1 --json $OUT/rollout_${tree}_$round.json > $OUT/rollout_${tree}_$round.txt 2>&1)
    (cd /work/$tree && PYTHONPATH=/work/$tree $PY benchmarks/train_throughput.py --iterations 4 --json $OUT/train_${tree}_$round.json > $OUT/train_${tree}_$round.txt 2>&1)
  done
done
echo done > $OUT/DONE

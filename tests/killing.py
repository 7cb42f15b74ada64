"""Kill a training run mid-epoch, as a crash would: wait for a checkpoint, go on a little, SIGKILL; and
compare the metrics of the killed-and-resumed run with an uninterrupted one."""

import csv
import json
import signal
import subprocess
import time
from pathlib import Path


def kill_after_checkpoint(args: list[str], state: Path, epoch: int, env: dict, delay: float) -> int:
    """Start ``args``, wait until ``state`` (state.json) records ``epoch``, wait ``delay`` s more (into
    the next epoch), SIGKILL it; returns the epoch of the last checkpoint."""
    process = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env)
    deadline = time.time() + 120
    while time.time() < deadline and not (state.exists() and json.loads(state.read_text())["epoch"] >= epoch):
        time.sleep(0.05)
    time.sleep(delay)
    process.send_signal(signal.SIGKILL)
    process.wait()
    return json.loads(state.read_text())["epoch"]


# columns that measure time, not learning
TIMING_COLUMNS = {"wall_time", "collect_time", "learn_time", "train_steps_per_s"}


def metric_cells(run_dir: Path) -> list[dict]:
    """metrics.csv rows of a run as strings, without the timing columns (equal for equal learning)."""
    with (run_dir / "metrics.csv").open() as f:
        return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in csv.DictReader(f)]

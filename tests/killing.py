"""Kill a training run mid-epoch, as a crash would: wait for a checkpoint, go on a little, SIGKILL."""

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

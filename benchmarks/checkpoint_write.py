"""What a checkpoint costs to write: the run folder's atomic unit (resume file + agent file, both
hashed into checkpoint.json, written last) against the plain writes it replaced (pickle and
torch.save under temporary names, no hashes), at the APEX study's sizes (a 21 MB resume snapshot,
a 7 MB agent file); interleaved repeats, the ratio is the figure to read, beside the share of a
60 s epoch that one checkpoint takes.

    python benchmarks/checkpoint_write.py [--repeats 5] [--resume-mb 21] [--agent-mb 7] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import pickle
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from mushroom_loco.algorithms.checkpoint import save_checkpoint
from mushroom_loco.experiments.common.checkpoints import write_checkpoint
from mushroom_loco.utils.files import atomic_path

EPOCH_S = 60.0  # one epoch of the APEX study here (25 PPO iterations × 64 worlds × 64 steps)


def payloads(resume_mb: float, agent_mb: float) -> tuple[dict, dict]:
    rng = np.random.default_rng(0)
    snapshot = {"storage": rng.standard_normal(int(resume_mb * 2**20 / 8)), "epoch": 3}
    agent = {"agent_class": "BatchedPPO", "weights": torch.randn(int(agent_mb * 2**20 / 4))}
    return snapshot, agent


def plain(folder: Path, epoch: int, snapshot: dict, agent: dict) -> None:
    """The writes before the manifest: each file atomic on its own, nothing tying them together."""
    with atomic_path(folder / "resume.pkl") as tmp, tmp.open("wb") as f:
        pickle.dump(snapshot, f, protocol=5)
    with atomic_path(folder / f"agent_epoch_{epoch}.pt") as tmp:
        torch.save(agent, tmp)


def manifest(folder: Path, epoch: int, snapshot: dict, agent: dict) -> None:
    agent_file = save_checkpoint(folder / f"agent_epoch_{epoch}.pt", agent)
    write_checkpoint(folder, epoch, {"config_sha256": "0" * 64}, snapshot, agent_file)


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--resume-mb", type=float, default=21.0)
    parser.add_argument("--agent-mb", type=float, default=7.0)
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    snapshot, agent = payloads(args.resume_mb, args.agent_mb)
    writers = {"plain": plain, "manifest": manifest}
    times = {name: [] for name in writers}
    with tempfile.TemporaryDirectory() as tmp:
        for repeat in range(args.repeats):  # interleaved so the machine's drift hits both alike
            for name, write in writers.items():
                folder = Path(tmp) / name
                folder.mkdir(exist_ok=True)
                start = time.perf_counter()
                write(folder, repeat + 1, snapshot, agent)
                times[name].append(time.perf_counter() - start)
    seconds = {name: float(np.median(t)) for name, t in times.items()}
    result = {
        "resume_mb": args.resume_mb,
        "agent_mb": args.agent_mb,
        "seconds": {k: round(v, 4) for k, v in seconds.items()},
        "manifest_over_plain": round(seconds["manifest"] / seconds["plain"], 3),
        "share_of_a_60s_epoch": round(seconds["manifest"] / EPOCH_S, 5),
    }
    print(json.dumps(result, indent=1))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)
    return result


if __name__ == "__main__":
    main()

"""A run folder's checkpoint as one atomic unit: its files written first, then ``checkpoint.json``
(the manifest) renamed into place, naming each file with its size and sha256, the epoch, the seed
and the configuration's hash. A kill at any point leaves the manifest of the last complete
checkpoint; the one before it is kept too, so a damaged newest checkpoint falls back to it.

What resuming trusts: only files the manifest names and whose bytes match it; a file damaged,
truncated, swapped in from another run or missing is named with what was expected, and the run
falls back to the previous checkpoint or refuses, saying how to go on. ``metrics.csv`` is rebuilt
from the checkpoint's own rows, so a deleted or damaged CSV costs nothing. Run folders written
before the manifest (``resume.pkl`` + ``state.json``) still resume, checked as before.
"""

from __future__ import annotations

import hashlib
import json
import pickle
from collections.abc import Sequence
from pathlib import Path

from mushroom_loco.utils.files import atomic_path, write_bytes_atomically

MANIFEST = "checkpoint.json"
FORMAT = 1
_CHUNK = 1 << 20


class CheckpointDamaged(RuntimeError):
    """No intact checkpoint to resume from: each reason names a file and what was expected."""


def file_record(path: Path) -> dict:
    """{"size", "sha256"} of a file, read in chunks (resume files of adversarial runs are large)."""
    digest = hashlib.sha256()
    with path.open("rb") as f:
        while chunk := f.read(_CHUNK):
            digest.update(chunk)
    return {"size": path.stat().st_size, "sha256": digest.hexdigest()}


def text_sha256(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def problems(run_dir: Path, files: dict[str, dict]) -> list[str]:
    """What is wrong with the files a checkpoint names (empty: intact)."""
    found = []
    for name, expected in files.items():
        path = run_dir / name
        if not path.is_file():
            found.append(f"{path} is missing")
            continue
        size = path.stat().st_size
        if size != expected["size"]:
            found.append(f"{path} has {size} bytes, the checkpoint wrote {expected['size']}")
        elif file_record(path)["sha256"] != expected["sha256"]:
            found.append(f"{path} is not the file the checkpoint wrote (sha256 differs: damaged or replaced)")
    return found


def read_manifest(run_dir: Path) -> dict | None:
    path = run_dir / MANIFEST
    if not path.exists():
        return None
    try:
        manifest = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise CheckpointDamaged(
            f"{path} is not readable JSON ({err}); restore it, or delete the run folder to start again"
        ) from None
    if not isinstance(manifest, dict) or manifest.get("format") != FORMAT:
        raise CheckpointDamaged(f"{path} is not a checkpoint manifest of format {FORMAT}")
    return manifest


def write_checkpoint(run_dir: Path, epoch: int, identity: dict, snapshot: dict, agent_file: Path) -> None:
    """Write the resume file of ``epoch`` (``snapshot`` pickled), then the manifest naming it and
    ``agent_file``; keep the previous checkpoint's files, remove older resume files."""
    resume = run_dir / f"resume_epoch_{epoch}.pkl"
    write_bytes_atomically(resume, pickle.dumps(snapshot, protocol=5))  # a full disk: refused, named
    old = read_manifest(run_dir) if (run_dir / MANIFEST).exists() else None
    current = {
        "epoch": epoch,
        "files": {path.name: file_record(path) for path in (resume, agent_file)},
        "resume": resume.name,
    }
    previous = (
        {k: old[k] for k in ("epoch", "files", "resume")} if old and old.get("epoch") != epoch else None
    )
    manifest = {"format": FORMAT, **identity, **current, "previous": previous}
    with atomic_path(run_dir / MANIFEST) as tmp:
        tmp.write_text(json.dumps(manifest, indent=1))
    keep = {resume.name, *([previous["resume"]] if previous else [])}
    for path in run_dir.glob("resume_epoch_*.pkl"):
        if path.name not in keep:
            path.unlink(missing_ok=True)


def load_checkpoint(
    run_dir: Path, identity: dict, also: Sequence[dict] = ()
) -> tuple[dict | None, list[str]]:
    """(the newest intact snapshot or None, what was wrong with the checkpoints passed over).
    ``also``: identities the run had before (accepted beside ``identity``). Raises
    ``CheckpointDamaged`` when the manifest names checkpoints and none is intact."""
    manifest = read_manifest(run_dir)
    if manifest is None:
        return None, []

    def matches(candidate: dict) -> bool:
        return all(manifest.get(key) == value for key, value in candidate.items())

    if not any(matches(candidate) for candidate in (identity, *also)):
        key, value = next((k, v) for k, v in identity.items() if manifest.get(k) != v)
        raise CheckpointDamaged(
            f"{run_dir / MANIFEST} belongs to another run ({key}: {manifest.get(key)!r}, this run "
            f"{value!r}); it was copied or moved here: use the folder it was written in"
        )
    passed_over: list[str] = []
    for entry in (manifest, manifest.get("previous")):
        if not entry:
            continue
        wrong = problems(run_dir, entry["files"])
        if wrong:
            passed_over += [f"epoch {entry['epoch']}: {w}" for w in wrong]
            continue
        with (run_dir / entry["resume"]).open("rb") as f:
            snapshot = pickle.load(f)
        if snapshot.get("epoch") != entry["epoch"]:
            passed_over.append(
                f"epoch {entry['epoch']}: {entry['resume']} holds epoch {snapshot.get('epoch')}"
            )
            continue
        return snapshot, passed_over
    raise CheckpointDamaged(
        f"no intact checkpoint in {run_dir}: "
        + "; ".join(passed_over)
        + ". Restore the files named, or delete the run folder to start again"
    )


def verify_agent_file(path: str | Path) -> Path:
    """``path``, after checking it against what its run folder recorded of it (``best.json`` for
    ``agent_best*``, the manifest for an epoch's agent); a file no record names passes as it is."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no agent file at {path}")
    records = []
    best = path.parent / "best.json"
    if path.stem == "agent_best" and best.is_file():
        try:
            record = json.loads(best.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError) as err:
            raise CheckpointDamaged(f"{best} is not readable JSON ({err})") from None
        if "sha256" in record:
            records.append(record)
    manifest = read_manifest(path.parent)
    for entry in (manifest, (manifest or {}).get("previous")) if manifest else ():
        if entry and path.name in entry["files"]:
            records.append(entry["files"][path.name])
    for record in records[:1]:
        wrong = problems(path.parent, {path.name: {"size": record["size"], "sha256": record["sha256"]}})
        if wrong:
            raise CheckpointDamaged(f"{wrong[0]}; the run folder recorded it when it was written")
    return path

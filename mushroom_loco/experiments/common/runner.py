"""``ExperimentRunner``: what every study's run shares — one results folder per configuration and
seed, epochs of training and evaluation, ``metrics.csv`` and TensorBoard, agent checkpoints, the
best agent, and exact resume — so an experiment is a short function that builds a ``Trainer``.

A ``Trainer`` is any object with ``train_epoch() -> dict`` (train, return that epoch's training
columns, at least ``env_steps``), ``evaluate() -> dict`` (evaluation columns), ``save_agent(path)``
the attribute ``agent_suffix`` (".msh", ".pt"), and optionally ``checkpoint_summary() -> dict``
(readable facts for ``state.json``, e.g. the training progress). The runner pickles the whole trainer (agent,
optimizers, envs with every world's MuJoCo state and generators) together with the global numpy,
torch and Python generators and the metrics rows so far into ``resume_epoch_<E>.pkl`` at every
checkpoint, then ``checkpoint.json`` names that file and the agent file with their sizes and hashes
(``checkpoints``: one atomic unit, verified at resume, the previous checkpoint kept to fall back
to). A run killed at any moment and started again continues from the last intact checkpoint and
writes the same metrics as an uninterrupted run (all columns but time measurements). The resume
files are pickle: load only folders you wrote.

Folder ``<results_dir>/<seed>/``: ``config.json``, ``metrics.csv`` (one row per epoch),
``tensorboard/``, ``agent_epoch_<E><suffix>`` every ``checkpoint_every`` epochs and at the last,
``agent_best<suffix>`` + ``best.json`` ({epoch, metric, value, sha256 of the agent file}),
``state.json`` (the last checkpoint, readable), ``resume_epoch_<E>.pkl`` (the last two),
``checkpoint.json`` and ``done``. Folders of before the manifest (``resume.pkl``) resume too.
"""

import csv
import json
import pickle
import random
import time
from collections.abc import Callable
from pathlib import Path
from typing import Protocol

import numpy as np
import torch

from mushroom_loco.experiments.common.checkpoints import (
    file_record,
    load_checkpoint,
    text_sha256,
    write_checkpoint,
)
from mushroom_loco.utils.errors import OptionError
from mushroom_loco.utils.files import atomic_path

INTEGER_COLUMNS = ("epoch", "env_steps")
# Keys a rerun in the same folder may change: where and how fast it runs, and how far it goes.
RESUMABLE_KEYS = ("n_epochs", "checkpoint_every", "torch_threads", "results_dir")
RESUME_FILE = "resume.pkl"


class Trainer(Protocol):
    agent_suffix: str

    def train_epoch(self) -> dict: ...

    def evaluate(self) -> dict: ...

    def save_agent(self, path: Path) -> None: ...


class ExperimentRunner:
    """One run's folder and epoch loop.

    Args:
        run_dir (Path): ``<results_dir>/<seed>``;
        config (dict): the run's whole configuration (JSON-able); a folder holding another
            configuration (keys other than ``resumable_keys`` differ) is refused;
        n_epochs (int), checkpoint_every (int): epochs in all, epochs between checkpoints;
        best_metric (str): the metrics column whose maximum picks ``agent_best``;
        best_mode (str, "max"): "max" or "min" (errors are minimized);
        resumable_keys (tuple): config keys a rerun may change.
    """

    def __init__(
        self,
        run_dir: str | Path,
        config: dict,
        n_epochs: int,
        checkpoint_every: int,
        best_metric: str,
        best_mode: str = "max",
        resumable_keys: tuple[str, ...] = RESUMABLE_KEYS,
    ) -> None:
        if best_mode not in ("max", "min"):
            raise ValueError(f"best_mode must be 'max' or 'min', got {best_mode!r}")
        check_counts(n_epochs=n_epochs, checkpoint_every=checkpoint_every)
        self.run_dir = Path(run_dir)
        self.config = config
        self.n_epochs, self.checkpoint_every = n_epochs, checkpoint_every
        self.best_metric, self.best_mode = best_metric, best_mode
        self.resumable_keys = resumable_keys
        check_same_configuration(self.run_dir, config, resumable_keys)
        self._stored_config = read_json(self.run_dir / "config.json")  # before ``prepare`` rewrites it

    @property
    def done(self) -> bool:
        return (self.run_dir / "done").exists()

    def last_metrics(self) -> dict:
        rows = read_metrics(self.run_dir)
        return rows[-1] if rows else {}

    def finished(self) -> dict:
        """The last row of a ``done`` run (it is not run again)."""
        print(f"{self.run_dir} is done; delete its 'done' file to run it again")
        return self.last_metrics()

    def begin(self, seed: int, torch_threads: int):
        """Create the folder and config, set torch's threads; the resumed trainer, or None for a fresh
        start, with the global torch and numpy generators seeded by ``seed``."""
        self.prepare()
        torch.set_num_threads(torch_threads)
        trainer = self.resume()
        # only now: a resume that fails must leave the stored configuration as the checkpoints know it
        write_json(self.run_dir / "config.json", self.config)
        if trainer is None:
            torch.manual_seed(seed)
            np.random.seed(seed)
        return trainer

    def prepare(self) -> None:
        """Create the folder and, for a fresh run, write ``config.json`` (after the checks, before any
        work; a resumed run's is rewritten once its checkpoint has loaded); remove the temporary files
        a killed write left (``.<name>.tmp<pid>.<suffix>``)."""
        self.run_dir.mkdir(parents=True, exist_ok=True)
        for stale in self.run_dir.glob(".*.tmp*"):
            if stale.is_file():
                stale.unlink(missing_ok=True)
        if self._stored_config is None:
            write_json(self.run_dir / "config.json", self.config)

    def discard_fresh(self) -> None:
        """Undo ``prepare`` of a run that never trained (its trainer could not be built): a
        corrected command must not find a configuration it would be refused against."""
        if (self.run_dir / "metrics.csv").exists() or any(self.run_dir.glob("resume*.pkl")):
            return
        (self.run_dir / "config.json").unlink(missing_ok=True)
        try:
            self.run_dir.rmdir()  # only if nothing else is in it
        except OSError:
            pass

    @property
    def identity(self) -> dict:
        """What ties a checkpoint to this run: the configuration (less what a rerun may change)."""
        return _identity(self.config, self.resumable_keys)

    def earlier_identities(self) -> list[dict]:
        """Identities this run's checkpoints had while one of today's resumable keys was not yet
        one (e.g. a study that made ``n_epochs`` resumable later): from the stored configuration,
        so a run written before still resumes — with the stored values of the keys, not the rerun's."""
        if self._stored_config is None:
            return []
        return [
            _identity(self._stored_config, tuple(k for k in self.resumable_keys if k != key))
            for key in self.resumable_keys
        ]

    def resume(self):
        """The trainer of the last intact checkpoint, with the global generators as they were then,
        or None; a damaged newest checkpoint falls back to the previous one (said on stdout)."""
        snapshot, passed_over = load_checkpoint(self.run_dir, self.identity, self.earlier_identities())
        if snapshot is not None:
            for reason in passed_over:
                print(f"passing over a damaged checkpoint: {reason}")
            set_global_rng_state(snapshot["rng"])
            self._resumed = snapshot
            write_metrics(self.run_dir, snapshot["rows"])  # heals a deleted, cut or damaged metrics.csv
            write_json(self.run_dir / "state.json", snapshot["state"])
            print(f"resuming {self.run_dir} after epoch {snapshot['epoch']}")
            return snapshot["trainer"]
        return self._resume_legacy()

    def _resume_legacy(self):
        """Folders of before the manifest: ``resume.pkl`` beside ``state.json``."""
        path = self.run_dir / RESUME_FILE
        state = read_json(self.run_dir / "state.json")
        if state is None or state["epoch"] == 0 or not path.exists():
            return None
        with path.open("rb") as f:
            snapshot = pickle.load(f)
        if snapshot["epoch"] != state["epoch"]:
            raise RuntimeError(f"{path} is of epoch {snapshot['epoch']}, state.json of {state['epoch']}")
        set_global_rng_state(snapshot["rng"])
        print(f"resuming {self.run_dir} after epoch {state['epoch']}")
        return snapshot["trainer"]

    def run(self, trainer: Trainer, log: Callable[[dict], str] | None = None) -> dict:
        """Epochs from the last checkpoint to ``n_epochs``; returns the last row."""
        resumed = getattr(self, "_resumed", None)
        if resumed is not None:
            state, rows = dict(resumed["state"]), list(resumed["rows"])
        else:
            state = read_json(self.run_dir / "state.json") or {"epoch": 0, "env_steps": 0, "wall_time": 0.0}
            rows = read_metrics(self.run_dir)[: state["epoch"]]
            if len(rows) < state["epoch"]:
                raise RuntimeError(
                    f"{self.run_dir / 'metrics.csv'} has {len(rows)} rows, the checkpoint of state.json "
                    f"is of epoch {state['epoch']}: a resume would leave a gap; restore metrics.csv"
                )
        writer = _tensorboard(self.run_dir, purge_step=state["env_steps"] if rows else None)
        row: dict = rows[-1] if rows else {}
        for epoch in range(state["epoch"] + 1, self.n_epochs + 1):
            start = time.perf_counter()
            train = trainer.train_epoch()
            state["env_steps"] += int(train.pop("env_steps"))
            evaluation = trainer.evaluate()
            state["wall_time"] += time.perf_counter() - start
            row = {"epoch": epoch, "env_steps": state["env_steps"], **train, **evaluation}
            row["wall_time"] = state["wall_time"]
            rows.append(row)
            write_metrics(self.run_dir, rows)
            for key, value in row.items():
                if np.isfinite(value):  # an undefined statistic (a gait period of no steps) stays in the CSV
                    writer.add_scalar(key, value, state["env_steps"])
            writer.flush()
            self._update_best(trainer, epoch, row)
            if epoch % self.checkpoint_every == 0 or epoch == self.n_epochs:
                self._checkpoint(trainer, epoch, state, rows)
            print(f"[{self.run_dir}] epoch {epoch}: " + (log(row) if log else _default_log(row)))
        writer.close()
        (self.run_dir / "done").write_text(time.strftime("%Y-%m-%d %H:%M:%S"))
        return row

    def _update_best(self, trainer: Trainer, epoch: int, row: dict) -> None:
        if self.best_metric not in row:
            raise KeyError(f"best_metric {self.best_metric!r} is not a metrics column: {sorted(row)}")
        value = row[self.best_metric]
        best = read_json(self.run_dir / "best.json")
        if (
            best is None
            or best.get("metric") != self.best_metric
            or (value > best["value"] if self.best_mode == "max" else value < best["value"])
        ):
            agent = self.run_dir / f"agent_best{trainer.agent_suffix}"
            trainer.save_agent(agent)
            record = {"epoch": epoch, "metric": self.best_metric, "value": value, **file_record(agent)}
            write_json(self.run_dir / "best.json", record)

    def _checkpoint(self, trainer: Trainer, epoch: int, state: dict, rows: list[dict]) -> None:
        """Agent file, resume file, manifest (the commit), then the readable ``state.json``."""
        agent = self.run_dir / f"agent_epoch_{epoch}{trainer.agent_suffix}"
        trainer.save_agent(agent)
        state["epoch"] = epoch
        summary = getattr(trainer, "checkpoint_summary", None)  # readable extras, e.g. training progress
        if summary is not None:
            state.update(summary())
        snapshot = {
            "epoch": epoch,
            "trainer": trainer,
            "rng": global_rng_state(),
            "state": dict(state),
            "rows": list(rows[:epoch]),
        }
        write_checkpoint(self.run_dir, epoch, self.identity, snapshot, agent)
        write_json(self.run_dir / "state.json", state)
        (self.run_dir / RESUME_FILE).unlink(missing_ok=True)  # a legacy run's file, now superseded


def _default_log(row: dict) -> str:
    return f"{row['env_steps']} steps, {row['wall_time']:.0f} s"


def global_rng_state() -> dict:
    return {"numpy": np.random.get_state(), "torch": torch.get_rng_state(), "python": random.getstate()}


def set_global_rng_state(state: dict) -> None:
    np.random.set_state(state["numpy"])
    torch.set_rng_state(state["torch"])
    random.setstate(state["python"])


# No count of a run goes past this: 10^10 steps at 10^6 steps/s (thousands of GPU worlds) are ~3 h
# per epoch; MAP's whole runs are 2-3·10^9 samples. A larger count is a typo (10**15), refused.
COUNT_LIMIT = 10**10


def check_counts(**counts: int) -> None:
    bad = {name: value for name, value in counts.items() if not (isinstance(value, int) and value >= 1)}
    if bad:
        raise OptionError(f"these options must be integers >= 1: {bad}")
    huge = {name: value for name, value in counts.items() if value > COUNT_LIMIT}
    if huge:
        raise OptionError(
            f"these counts are beyond any run ({COUNT_LIMIT:.0e} at most: at a million steps a second "
            f"that is ~3 hours per epoch): {huge}"
        )


def _identity(config: dict, resumable_keys: tuple[str, ...]) -> dict:
    fixed = {k: v for k, v in config.items() if k not in resumable_keys}
    return {"config_sha256": text_sha256(json.dumps(fixed, sort_keys=True, default=str))}


def check_same_configuration(run_dir: Path, config: dict, resumable_keys=RESUMABLE_KEYS) -> None:
    """A results folder belongs to one configuration: refuse a request that differs from the stored one."""
    stored = read_json(Path(run_dir) / "config.json")
    if stored is None:
        return
    requested = json.loads(json.dumps(config, default=str))
    differing = sorted(
        key
        for key in set(stored) | set(requested)
        if key not in resumable_keys and stored.get(key) != requested.get(key)
    )
    if differing:
        details = ", ".join(
            f"{k}: stored {stored.get(k)!r}, requested {requested.get(k)!r}" for k in differing
        )
        raise OptionError(
            f"{run_dir} holds a run of another configuration ({details}); use another results_dir"
        )


def _tensorboard(run_dir: Path, purge_step: int | None):
    from tensorboardX import SummaryWriter

    # on resume, events written after the checkpoint (by the killed run) are purged
    return SummaryWriter(logdir=str(run_dir / "tensorboard"), purge_step=purge_step)


def read_metrics(run_dir: str | Path) -> list[dict]:
    path = Path(run_dir) / "metrics.csv"
    if not path.exists():
        return []
    with path.open() as f:
        return [{k: _number(k, v) for k, v in row.items()} for row in csv.DictReader(f)]


def _number(column: str, text: str) -> int | float:
    """A cell as written: integers stay integers (counts), the rest are floats; an empty cell (a
    column that epochs before an upgrade did not log) is NaN."""
    if text == "":
        return float("nan")
    if column in INTEGER_COLUMNS:
        return int(float(text))
    try:
        return int(text)
    except ValueError:
        return float(text)


def read_last_metrics(run_dir: str | Path) -> dict:
    rows = read_metrics(run_dir)
    return rows[-1] if rows else {}


def write_metrics(run_dir: Path, rows: list[dict]) -> None:
    """All rows, every column any of them has (in order of first appearance): a run resumed by a
    version that logs more columns keeps its earlier rows, their new cells empty."""
    columns = list(dict.fromkeys(key for row in rows for key in row))
    with atomic_path(Path(run_dir) / "metrics.csv") as tmp, tmp.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns, restval="")
        writer.writeheader()
        writer.writerows(rows)


def write_json(path: Path, data: dict) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(data, indent=2, default=str))


def read_json(path: Path) -> dict | None:
    return json.loads(path.read_text()) if path.exists() else None

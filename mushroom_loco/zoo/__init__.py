"""The model zoo: trained policies shipped inside the package, so a walking robot is one call away.

Each entry is three files in ``zoo/policies/``: ``<name>.pt`` (a deployment file, the actor alone:
a ``BatchedPPO``'s with its observation normalizer and log σ, or a SAC-family agent's of the
off-policy study; ``torch.load(weights_only=True)``), ``<name>.json`` (the env
it runs in, how it was trained, the metrics it reached and the command that made them) and, for
envs that start from demonstrations, ``<name>_starts.npz`` (the start states: the first 45 % of the
expert trajectories it was trained from, a validated ``TrajectoryDataset``).

    from mushroom_loco.zoo import load_policy
    policy = load_policy("a1_straight")
    env = policy.make_env(n_worlds=8, seed=0)     # a BatchedLocoEnv of its task
    metrics = policy.evaluate(n_worlds=8)         # WalkingEvaluator / TrackingEvaluator numbers
    policy.evaluate(n_worlds=8, seed=1, start="rest", friction=0.4)  # from rest, env options

``start`` picks the episodes' starts: "walking" (the card's: demonstration start states where the
policy has them) or "rest" (the standing default pose). Any other keyword is an env option of
``LocoEnv.make`` (``goal=``, ``hooks=``, ``friction=``, ...). ``zoo/cards.py`` measures every card
from each start and every direction.

``mushroom-loco zoo`` lists the entries; ``mushroom-loco play a1_straight --video a1.mp4`` films one.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from mushroom_loco.registry import Registry, UnknownNameError

POLICY_DIR = Path(__file__).resolve().parent / "policies"
START_KINDS = ("walking", "rest")  # demonstration (or clip) start states; the standing default pose


class ZooError(UnknownNameError):
    """An unknown zoo policy, or one whose files are missing."""


@dataclass(frozen=True)
class ZooEntry:
    """What a shipped policy needs to run: its env and the files beside it (read from its JSON)."""

    name: str
    env_name: str
    env_options: dict = field(default_factory=dict)
    evaluator: str = "walking"  # walking (A1: R, gait) | tracking (Go2: velocity / height RMS)
    start_states: str | None = None  # file name in POLICY_DIR of the demonstrations' start states
    description: str = ""
    metrics: dict = field(default_factory=dict)
    metrics_by_start: dict = field(default_factory=dict)  # zoo/cards.py: from rest, per direction
    limitations: list = field(default_factory=list)  # plain requests the policy fails, measured
    training: dict = field(default_factory=dict)
    expert_gait: dict = field(default_factory=dict)  # the demonstrations' touchdowns per foot and duty factor

    @property
    def policy_path(self) -> Path:
        return POLICY_DIR / f"{self.name}.pt"


def _read_entries() -> Registry[ZooEntry]:
    registry: Registry[ZooEntry] = Registry("zoo policy", error=ZooError)
    for card in sorted(POLICY_DIR.glob("*.json")):
        data = json.loads(card.read_text())
        known = {f for f in ZooEntry.__dataclass_fields__}
        registry.register(card.stem, ZooEntry(**{k: v for k, v in data.items() if k in known}))
    return registry


ZOO = _read_entries()


class ZooPolicy:
    """A loaded zoo policy: the agent (deterministic by default) and its entry."""

    def __init__(self, entry: ZooEntry) -> None:
        from mushroom_loco.algorithms import load_agent_file

        if not entry.policy_path.is_file():
            raise ZooError(f"zoo policy {entry.name!r} has no weights at {entry.policy_path}")
        self.entry = entry
        self.agent = load_agent_file(entry.policy_path)
        self.agent.deterministic = True

    def env_options(self, start: str = "walking", **options) -> dict:
        """Keyword arguments of ``LocoEnv.make`` for the policy's env: the card's options, the start
        states of ``start`` ("walking": the card's demonstration starts where it has them; "rest":
        the standing default pose), then ``options`` (a caller's ``goal=``, ``friction=``, ...)."""
        if start not in START_KINDS:
            raise ValueError(f"start must be one of {', '.join(START_KINDS)}, got {start!r}")
        merged = dict(self.entry.env_options)
        if start == "walking" and self.entry.start_states:
            from mushroom_loco.datasets import load_dataset

            merged["dataset"] = load_dataset(POLICY_DIR / self.entry.start_states, robot=_robot(self.entry))
            merged["init_fraction"] = 1.0  # the file holds the start fraction only
        if start == "rest" and self.entry.env_name.startswith("UnitreeGo2"):
            merged["reference_state_init"] = False  # the clip's frame 0 from the default pose
        merged.update(options)
        return merged

    def make_env(
        self,
        n_worlds: int = 1,
        seed: int = 0,
        n_threads: int = 1,
        *,
        start: str = "walking",
        n_envs: int | None = None,
        **options,
    ):
        """A ``BatchedLocoEnv`` of the entry's task from ``start``, with env ``options`` on top
        (``n_envs``: the old name of N)."""
        from mushroom_loco.environments.core.batched import BatchedLocoEnv

        n_worlds = n_envs if n_envs is not None else n_worlds
        return BatchedLocoEnv(
            self.entry.env_name,
            n_worlds,
            seed=seed,
            n_threads=n_threads,
            **self.env_options(start, **options),
        )

    def evaluate(
        self,
        n_worlds: int = 8,
        n_steps: int = 1000,
        seed: int = 0,
        *,
        start: str = "walking",
        n_envs: int | None = None,
        **options,
    ) -> dict[str, float]:
        """The entry's metrics measured again, deterministic, ``n_worlds`` worlds × ``n_steps`` from
        ``start`` with env ``options``: ``WalkingEvaluator``'s (R, length, speed, touchdowns per foot),
        and for a "tracking" entry also ``TrackingEvaluator``'s velocity and height RMS (APEX's
        Table 2) on a second env. ``n_envs`` is the old name of ``n_worlds`` (older cards use it)."""
        n_worlds = n_envs if n_envs is not None else n_worlds
        from mushroom_loco.evaluation.walking import WalkingEvaluator

        make = dict(start=start, **options)
        metrics = WalkingEvaluator(self.make_env(n_worlds, seed, **make), n_steps)(self.agent)
        if self.entry.evaluator == "tracking":
            from mushroom_loco.evaluation.tracking import TrackingEvaluator

            tracking = TrackingEvaluator(self.make_env(n_worlds, seed, **make), n_steps)(self.agent)
            metrics.update({key: tracking[key] for key in ("vel_rms", "height_rms")})
        return metrics


def _robot(entry: ZooEntry):
    from mushroom_loco.robots import get_robot

    return get_robot(
        {"UnitreeA1": "a1", "UnitreeGo2": "go2", "UnitreeG1": "g1"}[entry.env_name.split(".")[0]]
    )


def load_policy(name: str) -> ZooPolicy:
    """The shipped policy ``name`` (see ``ZOO.names()``)."""
    return ZooPolicy(ZOO.get(name))


__all__ = ["POLICY_DIR", "START_KINDS", "ZOO", "ZooEntry", "ZooError", "ZooPolicy", "load_policy"]

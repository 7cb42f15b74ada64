"""Where a trained BatchedPPO policy comes from: a run folder, an agent file or a zoo name, each
resolved to the agent file and the env it was trained for (name and options)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path


@dataclass(frozen=True)
class PolicySource:
    """An agent file and its env (``env_options`` are ``LocoEnv.make``'s, as the run evaluated in)."""

    agent_path: Path
    env_name: str | None = None
    env_options: dict = field(default_factory=dict)
    label: str = ""


def _from_run_folder(folder: Path, agent_path: Path) -> PolicySource:
    from mushroom_loco.experiments.common.checkpoints import verify_agent_file
    from mushroom_loco.experiments.evaluation_envs import evaluation_env_options

    verify_agent_file(agent_path)
    config_path = folder / "config.json"
    if not config_path.is_file():
        return PolicySource(agent_path, label=agent_path.stem)
    try:
        config = json.loads(config_path.read_text())
    except json.JSONDecodeError as err:
        raise ValueError(f"{config_path} is not valid JSON ({err})") from None
    return PolicySource(
        agent_path,
        config.get("env_name"),
        evaluation_env_options(config),
        label=f"{folder.name}/{agent_path.stem}",
    )


def resolve_policy(source: str | Path) -> PolicySource:
    """A run folder (its ``agent_best.pt``), an agent ``.pt`` file (with ``config.json`` beside it if
    it lies in a run folder) or a model-zoo name."""
    path = Path(source)
    if path.is_dir():
        agent_path = path / "agent_best.pt"
        if not agent_path.is_file():
            epochs = sorted(path.glob("agent_epoch_*.pt"), key=lambda p: int(p.stem.rsplit("_", 1)[1]))
            if not epochs:
                raise FileNotFoundError(
                    f"{path} holds no agent_best.pt nor agent_epoch_*.pt: not a finished run folder"
                )
            agent_path = epochs[-1]
        return _from_run_folder(path, agent_path)
    if path.is_file():
        return _from_run_folder(path.parent, path)
    from mushroom_loco.zoo import ZOO

    if str(source) in ZOO.names():
        entry = ZOO.get(str(source))
        return PolicySource(entry.policy_path, entry.env_name, dict(entry.env_options), label=entry.name)
    raise FileNotFoundError(
        f"{source!r} is no run folder, agent file or zoo policy (zoo: {', '.join(ZOO.names())})"
    )

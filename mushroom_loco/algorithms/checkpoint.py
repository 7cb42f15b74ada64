"""Agent checkpoints: plain dicts of tensors and primitives, written atomically and read with
``torch.load(weights_only=True)`` so that loading a file never runs pickled code."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import torch
from mushroom_rl.core import MDPInfo
from mushroom_rl.utils.spaces import Box

from mushroom_loco.utils.files import write_bytes_atomically


class CheckpointError(ValueError):
    """A checkpoint that is missing, corrupt, or of another agent class."""


def save_checkpoint(path: str | Path, payload: dict) -> Path:
    """Serialized in memory first, so that a disk too full for it is refused before writing (the file
    named with the bytes it needs) and the previous file stays intact."""
    buffer = io.BytesIO()
    torch.save(payload, buffer)
    return write_bytes_atomically(path, buffer.getvalue())


def load_checkpoint(path: str | Path, expected_class: str | None = None) -> dict:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no checkpoint at {path}")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # torch raises several types for corrupt or unsafe files
        raise CheckpointError(
            f"{path} is not a readable agent checkpoint ({err.__class__.__name__}: {err})"
        ) from err
    if not isinstance(payload, dict) or "agent_class" not in payload:
        raise CheckpointError(f"{path} is not a mushroom_loco agent checkpoint (no 'agent_class')")
    if expected_class is not None and payload["agent_class"] != expected_class:
        raise CheckpointError(f"{path} holds a {payload['agent_class']} agent, not a {expected_class}")
    return payload


def mdp_info_state(info: MDPInfo) -> dict:
    return {
        "obs_low": torch.as_tensor(info.observation_space.low),
        "obs_high": torch.as_tensor(info.observation_space.high),
        "act_low": torch.as_tensor(info.action_space.low),
        "act_high": torch.as_tensor(info.action_space.high),
        "gamma": float(info.gamma),
        "horizon": int(info.horizon),
        "dt": float(info.dt),
    }


def mdp_info_from_state(state: dict) -> MDPInfo:
    return MDPInfo(
        Box(state["obs_low"].numpy(), state["obs_high"].numpy()),
        Box(state["act_low"].numpy(), state["act_high"].numpy()),
        state["gamma"],
        state["horizon"],
        dt=state["dt"],
    )


def rng_state(rng: np.random.Generator) -> dict:
    return rng.bit_generator.state


def rng_from_state(state: dict) -> np.random.Generator:
    rng = np.random.default_rng()
    rng.bit_generator.state = state
    return rng

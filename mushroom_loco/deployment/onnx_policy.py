"""A BatchedPPO policy as one ONNX file: observation normalizer and actor in one graph, the mean
action out, and the facts a deploy loop needs (env, sizes, control rate) in its metadata.

    from mushroom_loco.deployment.onnx_policy import export_onnx, OnnxPolicy
    export_onnx(agent, "go2_trot.onnx", metadata={"env_name": "UnitreeGo2.trot"})
    policy = OnnxPolicy("go2_trot.onnx")       # onnxruntime, no torch needed to act
    actions = policy(obs)                      # (N, obs_dim) float -> (N, act_dim)

``mushroom-loco export RUN --onnx`` writes one from a run folder, an agent file or a zoo name.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np

from mushroom_loco.utils.files import atomic_path

INPUT, OUTPUT = "obs", "action"
FORMAT = "mushroom_loco.onnx_policy/1"


class OnnxPolicyError(ValueError):
    """An ONNX policy file that is missing, unreadable, or not one of ours."""


def _deterministic_actor(agent):
    """The torch module an ONNX graph is traced from: obs ↦ μ(normalize(obs)), float32."""
    import torch.nn as nn

    class DeterministicActor(nn.Module):
        def __init__(self, model) -> None:
            super().__init__()
            self.normalizer, self.actor = model.obs_normalizer, model.actor

        def forward(self, obs):
            return self.actor(self.normalizer(obs))

    return DeterministicActor(agent.model).eval()


def export_onnx(agent, path: str | Path, metadata: dict | None = None) -> Path:
    """Write ``agent``'s deterministic policy (a ``BatchedPPO``) to ``path``, batch size free.

    The graph is checked with ``onnx.checker`` before it is renamed into place, so a file at
    ``path`` is always a whole, valid model. ``metadata`` (JSON-able) goes into the model's
    metadata properties beside the observation and action sizes."""
    import onnx
    import torch

    path = Path(path)
    module = _deterministic_actor(agent)
    example = torch.zeros((1, agent.obs_dim), dtype=torch.float32)
    properties = {"format": FORMAT, "obs_dim": agent.obs_dim, "act_dim": agent.act_dim, **(metadata or {})}
    with atomic_path(path) as tmp, warnings.catch_warnings():
        # the TorchScript exporter is deprecated but needs no onnxscript and traces an MLP exactly
        warnings.simplefilter("ignore", DeprecationWarning)
        torch.onnx.export(
            module,
            (example,),
            str(tmp),
            dynamo=False,
            input_names=[INPUT],
            output_names=[OUTPUT],
            dynamic_axes={INPUT: {0: "batch"}, OUTPUT: {0: "batch"}},
            opset_version=17,
        )
        model = onnx.load(str(tmp))
        for key, value in properties.items():
            entry = model.metadata_props.add()
            entry.key, entry.value = key, json.dumps(value)
        onnx.checker.check_model(model)
        onnx.save(model, str(tmp))
    return path


class OnnxPolicy:
    """An exported policy run by onnxruntime: ``policy(obs)`` gives the mean actions."""

    def __init__(self, path: str | Path) -> None:
        import onnx
        import onnxruntime as ort

        self.path = Path(path)
        if not self.path.is_file():
            raise FileNotFoundError(f"no ONNX policy at {self.path}")
        try:
            model = onnx.load(str(self.path))
            onnx.checker.check_model(model)
            self.session = ort.InferenceSession(model.SerializeToString(), providers=["CPUExecutionProvider"])
        except Exception as err:  # protobuf, checker and runtime each raise their own types
            raise OnnxPolicyError(
                f"{self.path} is not a readable ONNX model ({type(err).__name__}: {err})"
            ) from err
        self.metadata = {entry.key: json.loads(entry.value) for entry in model.metadata_props}
        if self.metadata.get("format") != FORMAT:
            raise OnnxPolicyError(
                f"{self.path} is an ONNX model but not a mushroom_loco policy (no {FORMAT!r})"
            )
        self.obs_dim, self.act_dim = int(self.metadata["obs_dim"]), int(self.metadata["act_dim"])

    deterministic = True  # the exported graph gives the mean action; evaluators set and restore this

    def draw_action(self, obs: np.ndarray) -> np.ndarray:
        """The evaluators' face of an agent (``TrackingEvaluator``, ``WalkingEvaluator``)."""
        return self(obs).astype(float)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = np.asarray(obs, dtype=np.float32)
        single = obs.ndim == 1
        batch = np.atleast_2d(obs)
        if batch.ndim != 2 or batch.shape[1] != self.obs_dim:
            raise ValueError(
                f"{self.path.name} expects observations of shape (N, {self.obs_dim}), got {obs.shape}"
            )
        if not np.all(np.isfinite(batch)):
            raise ValueError(f"{self.path.name}: the observation holds NaN or inf")
        (actions,) = self.session.run([OUTPUT], {INPUT: batch})
        return actions[0] if single else actions

"""One loader for every agent file the studies write, so that the viewer, the model zoo and the
exporters need not know which study made a file: the class is read from the file itself."""

from __future__ import annotations

from pathlib import Path

from mushroom_loco.algorithms.checkpoint import CheckpointError, load_checkpoint


def load_agent_file(path: str | Path):
    """The agent in ``path``: a ``BatchedPPO`` (``.pt``: the APEX, MAP and fast-imitation studies), a
    SAC-family agent (``.pt``: SAC, DAC, DACfO, VDAC, VDACfO of the off-policy study) or a GAIL-family
    agent (``.msh``: the thesis study). A file of any other kind is a ``CheckpointError``."""
    path = Path(path)
    if path.suffix == ".msh":
        from mushroom_loco.algorithms.gail import AdversarialImitation

        return AdversarialImitation.load(path)
    if path.suffix != ".pt":
        raise CheckpointError(
            f"{path}: expected an agent file, .pt (BatchedPPO, SAC family) or .msh (GAIL family)"
        )
    agent_class = load_checkpoint(path)["agent_class"]
    from mushroom_loco.algorithms.ppo import BatchedPPO
    from mushroom_loco.algorithms.sac import SAC, SAC_FAMILY

    if agent_class == BatchedPPO.__name__:
        return BatchedPPO.load(path)
    if agent_class in SAC_FAMILY:
        return SAC.load(path)
    raise CheckpointError(
        f"{path} holds a {agent_class} agent; this loader reads BatchedPPO and {SAC_FAMILY}"
    )

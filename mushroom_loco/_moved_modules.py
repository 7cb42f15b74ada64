"""Old module paths of the package, kept importable after the layout change (CHANGELOG 0.2).

Scripts and pickles (run folders' ``resume.pkl``, saved agents) name classes by their module; a
path listed here imports the module that holds that code now, lazily, the first time it is asked
for. New code imports the new paths.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys

MOVED_MODULES: dict[str, str] = {
    "mushroom_loco.cli.docstrings": "mushroom_loco.utils.docstrings",
    "mushroom_loco.cli.experiment_args": "mushroom_loco.experiments.common.command_line",
    "mushroom_loco.environments.a1_reference": "mushroom_loco.environments.tasks.a1_reference",
    "mushroom_loco.environments.base": "mushroom_loco.environments.core.single",
    "mushroom_loco.environments.commands": "mushroom_loco.environments.mdp.commands",
    "mushroom_loco.environments.contact_models": "mushroom_loco.environments.core.contact_models",
    "mushroom_loco.environments.control": "mushroom_loco.environments.mdp.control",
    "mushroom_loco.environments.foot_forces": "mushroom_loco.environments.mdp.foot_forces",
    "mushroom_loco.environments.goals": "mushroom_loco.environments.mdp.goals",
    "mushroom_loco.environments.hooks": "mushroom_loco.environments.mdp.hooks",
    "mushroom_loco.environments.humanoid_observation": (
        "mushroom_loco.environments.tasks.humanoid_observation"
    ),
    "mushroom_loco.environments.initial_state": "mushroom_loco.environments.mdp.initial_state",
    "mushroom_loco.environments.locomotion_rewards": "mushroom_loco.environments.mdp.locomotion_rewards",
    "mushroom_loco.environments.model": "mushroom_loco.environments.core.model",
    "mushroom_loco.environments.multi_gait": "mushroom_loco.environments.motion.multi_gait",
    "mushroom_loco.environments.observation": "mushroom_loco.environments.mdp.observation",
    "mushroom_loco.environments.perturbations": "mushroom_loco.environments.mdp.perturbations",
    "mushroom_loco.environments.randomization": "mushroom_loco.environments.mdp.randomization",
    "mushroom_loco.environments.reference": "mushroom_loco.environments.motion.reference",
    "mushroom_loco.environments.registry": "mushroom_loco.environments.core.registry",
    "mushroom_loco.environments.rendering": "mushroom_loco.environments.core.rendering",
    "mushroom_loco.environments.rewards": "mushroom_loco.environments.mdp.rewards",
    "mushroom_loco.environments.state": "mushroom_loco.kinematics.layout",
    "mushroom_loco.environments.steering": "mushroom_loco.environments.tasks.steering",
    "mushroom_loco.environments.termination": "mushroom_loco.environments.mdp.termination",
    "mushroom_loco.environments.tracking": "mushroom_loco.environments.motion.tracking",
    "mushroom_loco.environments.unitree_a1": "mushroom_loco.environments.tasks.unitree_a1",
    "mushroom_loco.environments.unitree_g1": "mushroom_loco.environments.tasks.unitree_g1",
    "mushroom_loco.environments.unitree_go2": "mushroom_loco.environments.tasks.unitree_go2",
    "mushroom_loco.environments.vector": "mushroom_loco.environments.core.batched",
    "mushroom_loco.environments.view": "mushroom_loco.kinematics.view",
    "mushroom_loco.expert_generation.backends.conventions": "mushroom_loco.kinematics.pybullet_conventions",
    "mushroom_loco.environments.wrist_forces": "mushroom_loco.environments.tasks.wrist_forces",
    "mushroom_loco.experiments.options": "mushroom_loco.experiments.common.options",
    "mushroom_loco.experiments.runner": "mushroom_loco.experiments.common.runner",
    "mushroom_loco.expert_generation.speed_ellipse": "mushroom_loco.environments.mdp.speed_ellipse",
    "mushroom_loco.robots.layout": "mushroom_loco.kinematics.layout",
}
"""Old module path → new module path."""


class _AliasLoader(importlib.abc.Loader):
    """Hands out the new module under the old name, keeping the module's own ``__spec__``."""

    def __init__(self, target: str) -> None:
        self.target = target
        self._original_spec = None

    def create_module(self, spec):
        module = importlib.import_module(self.target)
        self._original_spec = module.__spec__
        return module

    def exec_module(self, module) -> None:
        module.__spec__ = self._original_spec  # module_from_spec set the alias's spec


class _MovedModuleFinder(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        new = MOVED_MODULES.get(name)
        if new is None:
            return None
        return importlib.util.spec_from_loader(name, _AliasLoader(new))


def install() -> None:
    """Put the finder on ``sys.meta_path`` once (before the path finder: the old files are gone)."""
    if not any(isinstance(finder, _MovedModuleFinder) for finder in sys.meta_path):
        sys.meta_path.insert(0, _MovedModuleFinder())

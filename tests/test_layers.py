"""The package's layout stays true: no module imports a module of a higher layer (docs/architecture.md).

Imports anywhere in a module count (top-level and inside functions: a late import is still a
dependency); imports under ``if TYPE_CHECKING:`` do not (annotations only)."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "mushroom_loco"

# lowest first; a module belongs to the layer of its longest matching prefix
LAYERS = (
    (
        "mushroom_loco",
        "mushroom_loco._moved_modules",
        "mushroom_loco.rotations",
        "mushroom_loco.registry",
        "mushroom_loco.utils",
    ),
    ("mushroom_loco.robots",),
    ("mushroom_loco.kinematics",),
    ("mushroom_loco.datasets",),
    ("mushroom_loco.environments.mdp",),
    ("mushroom_loco.environments.motion",),
    ("mushroom_loco.environments.core",),
    ("mushroom_loco.environments.tasks", "mushroom_loco.environments"),
    ("mushroom_loco.expert_generation",),
    ("mushroom_loco.algorithms",),
    ("mushroom_loco.evaluation",),
    ("mushroom_loco.experiments.common",),
    ("mushroom_loco.experiments",),
    (
        "mushroom_loco.plotting",
        "mushroom_loco.zoo",
        "mushroom_loco.deployment",
        "mushroom_loco.viewer",
        "mushroom_loco.adapters",
    ),
    ("mushroom_loco.cli", "mushroom_loco.demo", "mushroom_loco.env_demo"),
)
PREFIXES = sorted(((p, rank) for rank, names in enumerate(LAYERS) for p in names), key=lambda x: -len(x[0]))


def layer_of(module: str) -> int:
    for prefix, rank in PREFIXES:
        if module == prefix or module.startswith(prefix + "."):
            return rank
    raise AssertionError(f"{module} is in no layer; add it to LAYERS (and docs/architecture.md)")


def module_name(path: Path, package: Path = PACKAGE) -> str:
    parts = path.relative_to(package.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _type_checking_blocks(tree: ast.Module) -> set[int]:
    skipped = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skipped |= {id(child) for stmt in node.body for child in ast.walk(stmt)}
    return skipped


def package_imports(path: Path) -> list[tuple[int, str]]:
    """(line, imported module) of every ``mushroom_loco`` import of a file, TYPE_CHECKING aside."""
    tree = ast.parse(path.read_text())
    skipped = _type_checking_blocks(tree)
    found = []
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module.startswith("mushroom_loco"):
                found += [(node.lineno, f"{node.module}.{a.name}") for a in node.names]
        elif isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names if a.name.startswith("mushroom_loco")]
    return found


def upward_imports(package: Path = PACKAGE) -> list[str]:
    """Every import of a module from a higher layer, as 'file:line: module -> imported'."""
    problems = []
    for path in sorted(package.rglob("*.py")):
        module = module_name(path, package)
        rank = layer_of(module)
        for line, imported in package_imports(path):
            # "from pkg import name" names a module or an attribute: judge by the deepest module
            target = imported
            while target not in MODULES and "." in target:
                target = target.rsplit(".", 1)[0]
            if layer_of(target) > rank:
                problems.append(f"{path.relative_to(package.parent)}:{line}: {module} -> {target}")
    return problems


MODULES = {module_name(p) for p in PACKAGE.rglob("*.py")}


def test_every_module_is_in_a_layer():
    for module in MODULES:
        layer_of(module)


def test_no_module_imports_upward_across_the_layers():
    assert upward_imports() == []


def test_the_check_finds_an_upward_import(tmp_path):
    fake = tmp_path / "mushroom_loco"
    (fake / "datasets").mkdir(parents=True)
    (fake / "datasets" / "__init__.py").write_text(
        "from mushroom_loco.environments.core.worlds import LocoWorlds\n"
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n    from mushroom_loco.experiments import apex\n"
    )
    problems = upward_imports(fake)
    assert len(problems) == 1 and "datasets -> mushroom_loco.environments.core.worlds" in problems[0]


@pytest.mark.parametrize("old", ["mushroom_loco.environments.control", "mushroom_loco.robots.layout"])
def test_old_module_paths_import_the_moved_modules(old):
    import importlib

    from mushroom_loco._moved_modules import MOVED_MODULES

    module = importlib.import_module(old)
    assert module is importlib.import_module(MOVED_MODULES[old])
    assert module.__spec__.name == MOVED_MODULES[old]

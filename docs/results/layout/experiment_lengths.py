import ast, sys
from pathlib import Path
root = Path(sys.argv[1]) / "mushroom_loco/experiments"
for name in ("imitation", "fast_imitation", "apex", "map_g1"):
    tree = ast.parse((root / f"{name}.py").read_text())
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and node.name == "experiment":
            body = node.body[1:] if isinstance(node.body[0], ast.Expr) else node.body
            print(f"{name}.experiment: {node.end_lineno - node.lineno + 1} lines, body {node.end_lineno - body[0].lineno + 1}")

"""Tree stats for the closing note: files per folder, longest functions, imports by package."""
import ast, sys, collections
from pathlib import Path
root = Path(sys.argv[1]) / "mushroom_loco"
per = collections.Counter(); lines = collections.Counter(); funcs = []
imports = []
for p in sorted(root.rglob("*.py")):
    rel = p.relative_to(root.parent)
    folder = str(rel.parent)
    per[folder] += 1
    text = p.read_text(); lines[folder] += text.count("\n")
    tree = ast.parse(text)
    mod = ".".join(rel.with_suffix("").parts)
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            funcs.append((node.end_lineno - node.lineno + 1, f"{rel}:{node.name}"))
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("mushroom_loco"):
            imports.append((mod, node.module))
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("mushroom_loco"): imports.append((mod, a.name))
print("files per folder (lines):")
for f in sorted(per): print(f"  {f}: {per[f]} ({lines[f]})")
print("longest functions:")
for n, name in sorted(funcs, reverse=True)[:8]: print(f"  {n} {name}")
# upward imports in the old sense
def top(m):
    parts = m.split(".")
    return parts[1] if len(parts) > 1 else ""
edges = collections.Counter((top(a), top(b)) for a, b in imports if top(a) != top(b))
print("cross-package import edges:", len(edges))
for (a, b), c in sorted(edges.items()): print(f"  {a} -> {b}: {c}")

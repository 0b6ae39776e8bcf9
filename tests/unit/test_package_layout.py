"""The package reads as the pipeline: each sub-package imports only those below it (its own
modules aside), so a reader can enter at the bottom, and scene loading needs no numba.

    geometry < config < core < io < physics < analysis < walls < openbc < prepare < run < remap < study < cli
"""

import ast
from pathlib import Path

import sphcore

ORDER = ["geometry", "config", "core", "io", "physics", "analysis", "walls", "openbc", "prepare", "gpu", "run", "remap", "study", "cli"]
ROOT = Path(sphcore.__file__).parent


def _package(module: str) -> str | None:
    """The layer of a dotted module name under sphcore (None for the package itself)."""
    parts = module.split(".")
    if parts[0] != "sphcore" or len(parts) == 1:
        return None
    return parts[1]


def _imports(path: Path):
    """Every sphcore module the file imports, at the top or inside a function."""
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module
            yield from (f"{node.module}.{a.name}" for a in node.names if node.module == "sphcore")


def upward_imports():
    bad = []
    for path in sorted(ROOT.rglob("*.py")):
        rel = path.relative_to(ROOT)
        own = rel.parts[0] if len(rel.parts) > 1 else rel.stem
        if own not in ORDER:
            continue  # __init__, __main__: the package's doors
        for module in _imports(path):
            layer = _package(module)
            if layer in ORDER and ORDER.index(layer) > ORDER.index(own):
                bad.append(f"{rel} imports {module}")
    return bad


def test_every_sub_package_imports_only_the_ones_below_it():
    assert upward_imports() == []


def test_every_module_lives_in_a_named_layer():
    strays = [p.name for p in ROOT.glob("*.py") if p.stem not in ORDER and p.stem not in ("__init__", "__main__")]
    dirs = [d.name for d in ROOT.iterdir() if d.is_dir() and (d / "__init__.py").exists() and d.name not in ORDER]
    assert strays == [] and dirs == []

"""The layer order: every module of the package imports only from its own layer or those below.

The order is :data:`LAYERS`; the README's Architecture section shows the same order on its
arrow line (``test_readme_states_the_layer_order``). Every import counts: at module level or
inside a function, absolute or relative, and ``importlib.import_module("sphverify....")`` calls
with a literal name; a public name taken from the package (``from sphverify import simulate``)
counts as an import of its defining module. The base modules may be imported from anywhere and import only base modules.
"""
from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

import sphverify

#: The layers, lowest first; the modules of one layer may import each other. The README's
#: arrow line lists the same names in the same order (`` ──► `` between layers, ``, ``
#: between the packages of one layer).
LAYERS = (
    ("errors", "_registry", "_validate", "_io", "_jit"),
    ("kernels",),
    ("fields",),
    ("walls",),
    ("operators",),
    ("scenes",),
    ("solver",),
    ("verification", "adapters"),
    ("experiments",),
    ("reports",),
    ("cli",),
)

PACKAGE = "sphverify"
ROOT = Path(sphverify.__file__).resolve().parent
README = Path(__file__).resolve().parents[1] / "README.md"


def _layer_of_part(part: str) -> int | None:
    for i, names in enumerate(LAYERS):
        if part in names:
            return i
    return None


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT.parent).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def _is_package(path: Path) -> bool:
    return path.name == "__init__.py"


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


MODULES = _modules()


def layer(module: str) -> int | None:
    """Layer index of a ``sphverify...`` module name (None: in no layer)."""
    parts = module.split(".")
    if parts == [PACKAGE]:      # the package's __init__ imports only `errors` when it runs
        return 0
    return _layer_of_part(parts[1])


def _resolve_relative(current: str, is_package: bool, level: int, name: str | None) -> str:
    base = current.split(".") if is_package else current.split(".")[:-1]
    if level > 1:
        base = base[:len(base) - (level - 1)]
    return ".".join(base + ([name] if name else []))


def _target(module: str, name: str) -> str:
    """``from module import name``: the submodule when `name` is one, else `module`.

    A public name of the package (``from sphverify import simulate``) is loaded lazily from
    its defining module (``sphverify._EXPORTS``): the import reaches that module's layer.
    """
    sub = f"{module}.{name}"
    if sub in MODULES:
        return sub
    if module == PACKAGE and name in sphverify._EXPORTS:
        return sphverify._EXPORTS[name]
    return module


def imports_of(module: str, path: Path) -> list[tuple[int, str]]:
    """(line, imported sphverify module) for every import in `path`, nested ones included."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            src = (_resolve_relative(module, _is_package(path), node.level, node.module) if node.level
                   else node.module or "")
            found += [(node.lineno, _target(src, a.name)) for a in node.names]
        elif (isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant)
              and isinstance(node.args[0].value, str)
              and (getattr(node.func, "attr", None) or getattr(node.func, "id", None)) == "import_module"):
            name = node.args[0].value
            if name.startswith("."):
                level = len(name) - len(name.lstrip("."))
                name = _resolve_relative(module, _is_package(path), level, name.lstrip(".") or None)
            found.append((node.lineno, name))
    return sorted({(line, name) for line, name in found if name == PACKAGE or name.startswith(PACKAGE + ".")})


def _label(i: int) -> str:
    return "/".join(LAYERS[i])


def test_every_module_belongs_to_a_layer():
    stray = sorted(m for m in MODULES if layer(m) is None)
    assert not stray, f"modules in no layer of LAYERS: {', '.join(stray)}"


def test_no_module_imports_from_a_layer_above_its_own():
    upward = []
    for module, path in MODULES.items():
        own = layer(module)
        if own is None:
            continue
        for line, target in imports_of(module, path):
            theirs = layer(target)
            if theirs is not None and theirs > own:
                upward.append(f"{path.relative_to(ROOT.parent)}:{line}: {module} ({_label(own)}) imports "
                              f"{target} ({_label(theirs)})")
    assert not upward, "imports against the layer order:\n" + "\n".join(upward)


def test_the_walker_sees_nested_relative_and_import_module_imports(tmp_path):
    src = tmp_path / "probe.py"
    src.write_text("import importlib\n"
                   "def f():\n"
                   "    from ..operators import continuous\n"
                   "    import sphverify.reports.store\n"
                   "    importlib.import_module('sphverify.cli')\n"
                   "from . import _base\n")
    found = sorted(name for _, name in imports_of("sphverify.walls.probe", src))
    assert found == ["sphverify.cli", "sphverify.operators.continuous", "sphverify.reports.store",
                     "sphverify.walls._base"]


def _readme_layers() -> tuple:
    text = README.read_text(encoding="utf-8")
    section = re.search(r"^## Architecture\n(.*?)(?=^## )", text, flags=re.S | re.M)
    assert section, "README.md has no '## Architecture' section"
    lines = [ln for ln in section.group(1).splitlines() if "──►" in ln]
    assert len(lines) == 1, f"the Architecture section must have one arrow line, found {len(lines)}"
    return tuple(tuple(n.strip().strip("`") for n in tier.split(",")) for tier in lines[0].split("──►"))


def test_readme_states_the_layer_order():
    assert _readme_layers() == LAYERS


@pytest.mark.parametrize("module, expected", [
    ("sphverify.errors", 0), ("sphverify._io", 0), ("sphverify.walls.takeda", 3),
    ("sphverify.solver.simulate", 6), ("sphverify.cli", 10), ("sphverify", 0)])
def test_layer_of_known_modules(module, expected):
    assert layer(module) == expected


def test_a_public_name_of_the_package_counts_as_its_defining_module(tmp_path):
    src = tmp_path / "probe.py"
    src.write_text("from sphverify import simulate, InputError\n")
    found = [name for _, name in imports_of("sphverify.walls.probe", src)]
    assert sorted(found) == sorted([sphverify._EXPORTS["simulate"], "sphverify"])

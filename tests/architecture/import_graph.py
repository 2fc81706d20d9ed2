"""The package's import graph, read from the source (no module is imported).

Every import counts: at module level, inside functions and classes, and module names given as
strings (what ``importlib.import_module`` loads by name); only imports under
``if TYPE_CHECKING:`` are left out, since they never run.
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass, field
from pathlib import Path

PACKAGE = "scara_tui"
ROOT = Path(__file__).resolve().parents[2] / PACKAGE
_MODULE_NAME = re.compile(rf"^{PACKAGE}(\.\w+)+$")


@dataclass
class Module:
    name: str
    path: Path
    lines: int
    imports: set[str] = field(default_factory=set)      # every scara_tui module it names
    externals: set[str] = field(default_factory=set)    # top-level names of other packages


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    skipped: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If):
            test = node.test
            name = test.id if isinstance(test, ast.Name) else test.attr if isinstance(test, ast.Attribute) else ""
            if name == "TYPE_CHECKING":
                for child in node.body:
                    skipped.update(id(n) for n in ast.walk(child))
    return skipped


def _resolve(importer: str, is_package: bool, level: int, module: str | None) -> str:
    if level == 0:
        return module or ""
    base = importer.split(".") if is_package else importer.split(".")[:-1]
    if level > 1:
        base = base[: -(level - 1)]
    return ".".join(base + ([module] if module else []))


def read_modules() -> dict[str, Module]:
    modules: dict[str, Module] = {}
    for path in sorted(ROOT.rglob("*.py")):
        name = module_name(path)
        source = path.read_text(encoding="utf-8")
        modules[name] = Module(name, path, len(source.splitlines()))
    for module in modules.values():
        tree = ast.parse(module.path.read_text(encoding="utf-8"))
        skipped = _type_checking_nodes(tree)
        is_package = module.path.name == "__init__.py"
        for node in ast.walk(tree):
            if id(node) in skipped:
                continue
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = _resolve(module.name, is_package, node.level, node.module)
                submodules = [f"{base}.{alias.name}" for alias in node.names if f"{base}.{alias.name}" in modules]
                # "from pkg import sub" names the module sub; "from pkg import name" names pkg
                targets = submodules + ([base] if len(submodules) < len(node.names) else [])
            elif isinstance(node, ast.Constant) and isinstance(node.value, str) and _MODULE_NAME.match(node.value):
                targets = [node.value]
            for target in targets:
                if target.split(".")[0] != PACKAGE:
                    module.externals.add(target.split(".")[0])
                    continue
                # "from pkg import name" names a module only when name is one
                while target and target not in modules:
                    target = target.rpartition(".")[0]
                if target and target != module.name:
                    module.imports.add(target)
    # importing a.b.c runs a/__init__ and a/b/__init__ too
    for module in modules.values():
        for target in list(module.imports):
            parent = target.rpartition(".")[0]
            while parent and parent != PACKAGE:
                if parent != module.name and not module.name.startswith(parent + "."):
                    module.imports.add(parent)
                parent = parent.rpartition(".")[0]
    return modules


def cycles(modules: dict[str, Module]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(modules[v].imports):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    import sys

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10_000))
    try:
        for v in sorted(modules):
            if v not in index:
                visit(v)
    finally:
        sys.setrecursionlimit(limit)
    return found


def layer_of(name: str) -> str:
    """The first package below scara_tui (``engine``, ``tui`` ...), or ``""`` at the root."""
    parts = name.split(".")
    return parts[1] if len(parts) > 2 or (len(parts) == 2 and (ROOT / parts[1]).is_dir()) else ""

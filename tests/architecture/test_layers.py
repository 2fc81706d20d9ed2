"""The layout shows the architecture: layers that import only downward, no import cycle, nothing
loose at the package root, no module too long to read, and Textual only in the TUI."""

from __future__ import annotations

import pytest
from import_graph import PACKAGE, ROOT, cycles, layer_of, read_modules

#: Layers from the bottom up; a module may import its own layer and the layers below it.
#: ``data`` holds the bundled files only (read with importlib.resources).
LAYERS = ("data", "core", "engine", "language", "graphics", "teaching", "workspace", "runs", "tui", "cli")
#: Layers side by side that must not know each other.
PEERS = {("language", "graphics"), ("graphics", "language"), ("graphics", "teaching")}
#: What may sit at the package root besides the layer folders.
ROOT_MODULES = {PACKAGE, f"{PACKAGE}.__main__"}
MAX_LINES = 500
UI_LIBRARIES = {"textual", "rich", "textual_plotext"}

MODULES = read_modules()


def test_the_import_graph_has_no_cycle():
    found = cycles(MODULES)
    assert not found, "import cycles (function-level and by-name imports count):\n" + "\n".join(
        " <-> ".join(component) for component in found)


def test_every_folder_is_a_known_layer_and_nothing_is_loose_at_the_root():
    loose = sorted(name for name in MODULES if layer_of(name) == "" and name not in ROOT_MODULES)
    assert not loose, f"modules at the package root: {loose}; put each in its layer's folder"
    unknown = sorted({layer_of(name) for name in MODULES} - set(LAYERS) - {""})
    assert not unknown, f"folders that are no layer: {unknown}; add them to LAYERS in their place"


def test_imports_point_down_the_layers():
    upward = []
    for module in MODULES.values():
        here = layer_of(module.name)
        for target in sorted(module.imports):
            there = layer_of(target)
            if not here or not there or here == there:
                continue
            if LAYERS.index(there) > LAYERS.index(here) or (here, there) in PEERS:
                upward.append(f"{module.name} -> {target}")
    assert not upward, "imports that point up (or across) the layers:\n" + "\n".join(upward)


def test_the_root_only_starts_the_command_line():
    for name in ROOT_MODULES:
        layers = {layer_of(t) for t in MODULES[name].imports}
        assert layers <= {"cli", ""}, f"{name} imports {sorted(MODULES[name].imports)}"


@pytest.mark.parametrize("layer", [layer for layer in LAYERS if layer not in ("tui", "cli", "data")])
def test_only_the_tui_uses_textual_and_rich(layer):
    using = sorted(f"{m.name}: {sorted(m.externals & UI_LIBRARIES)}" for m in MODULES.values()
                   if layer_of(m.name) == layer and m.externals & UI_LIBRARIES)
    assert not using, f"{layer} must stay free of Textual and Rich: {using}"


def test_the_engine_needs_only_numpy_numba_and_yaml():
    allowed = {"numpy", "numba", "yaml"}
    third_party = set()
    import sys

    for module in MODULES.values():
        if layer_of(module.name) in ("engine", "core"):
            third_party |= {e for e in module.externals if e not in sys.stdlib_module_names}
    assert third_party <= allowed, f"engine/core import {sorted(third_party - allowed)}"


def test_no_module_is_longer_than_it_can_be_read():
    long = sorted(f"{m.path.relative_to(ROOT.parent)}: {m.lines} lines" for m in MODULES.values()
                  if m.lines > MAX_LINES)
    assert not long, f"modules over {MAX_LINES} lines:\n" + "\n".join(long)


def test_the_graph_reader_sees_function_level_and_by_name_imports():
    # the entry point loads its commands by name and the application inside main()
    main = MODULES[f"{PACKAGE}.cli.main"]
    assert f"{PACKAGE}.tui.app" in main.imports
    assert {f"{PACKAGE}.cli.run", f"{PACKAGE}.cli.check", f"{PACKAGE}.cli.render"} <= main.imports

"""The TUI package's layout rules: no module over 500 lines, one screen per file, and no
screen touching Textual's private API (that is scara_tui/tui/textual_private.py's job)."""

from __future__ import annotations

import ast
from pathlib import Path

import scara_tui.tui as tui

ROOT = Path(tui.__file__).parent
MAX_LINES = 500


def modules() -> list[Path]:
    return sorted(ROOT.rglob("*.py"))


def test_no_module_is_over_500_lines():
    long = {str(p.relative_to(ROOT)): n for p in modules()
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_LINES}
    assert not long, f"split these along their responsibilities: {long}"


def test_one_mode_screen_per_file():
    for path in modules():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        screens = [node.name for node in tree.body if isinstance(node, ast.ClassDef)
                   and any(getattr(base, "id", "") == "ScaraScreen" or "ScaraScreen" in ast.unparse(base)
                           for base in node.bases) and node.name != "ScaraScreen"]
        assert len(screens) <= 1, f"{path.relative_to(ROOT)} holds several screens: {screens}"


def test_no_getattr_hooks_between_screens():
    for path in modules():
        text = path.read_text(encoding="utf-8")
        for needle in ("getattr(self.app,", "getattr(self.app.screen", "getattr(screen,",
                       "call_from_thread(", "mode_available("):
            assert needle not in text, f"{path.relative_to(ROOT)} uses {needle}"

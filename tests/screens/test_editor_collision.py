"""EDIT's F8 at 80x24 checks a program's plan against the workcell: a colliding motion is marked
at its line like any other error, with the bodies and the hint; the fix checks clean."""

from __future__ import annotations

import shutil

from screen_support import make_app, screen_text, wait_for

from scara_tui.tui.screens.editor import EditorScreen
from scara_tui.tui.widgets.diagnostics_list import DiagnosticsList
from scara_tui.workspace.folder import demo_folder

COLLIDES = """SPEED 80
BESIDE = PICK + XY(0, -110, -38, 0)
GO BESIDE
GO PICK
HOME
"""


def _workspace(tmp_path, program: str):
    folder = tmp_path / "ws"
    folder.mkdir()
    shutil.copy(demo_folder() / "points.yaml", folder / "points.yaml")
    (folder / "demo.prg").write_text(program, encoding="utf-8")
    return folder


async def _check(pilot) -> EditorScreen:
    await pilot.press("f7")
    await wait_for(pilot, lambda: isinstance(pilot.app.screen, EditorScreen), "EDIT")
    editor = pilot.app.screen
    await pilot.press("f8")
    await pilot.app.workers.wait_for_complete()
    await wait_for(pilot, lambda: not editor.checking and editor.checked_text is not None, "the check")
    return editor


async def test_f8_marks_the_colliding_motion_at_its_line(tmp_path):
    app = make_app(_workspace(tmp_path, COLLIDES))
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await _check(pilot)
        errors = [d for d in editor.diagnostics if d.severity == "error"]
        assert errors and {d.line for d in errors} == {4}               # one per pair of bodies
        assert all(d.message.startswith("collision") for d in errors)
        assert any("tool" in d.message and "feeder" in d.message for d in errors)
        assert all(d.column == 1 and d.length == len("GO") for d in errors)
        assert any(d.hint and "JUMP" in d.hint for d in errors)
        assert {m.line for m in editor.text_area.marks if m.severity == "error"} == {4}
        assert app.screen.query_one(DiagnosticsList).display
        assert editor.text_area.cursor_location[0] == 3            # jumped to it
        assert "collision" in screen_text(app)


async def test_f8_of_the_fix_finds_no_collision(tmp_path):
    app = make_app(_workspace(tmp_path, COLLIDES.replace("GO PICK", "JUMP PICK LIMZ AUTO")))
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await _check(pilot)
        assert not [d for d in editor.diagnostics if d.severity == "error"]

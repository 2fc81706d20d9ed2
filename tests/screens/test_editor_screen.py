"""EDIT: open, type, save atomically, check with marks and a problem list, find, ask before
losing changes, recovery offer after a crash."""

from __future__ import annotations

import errno
import json

import pytest
from screen_support import DEMO_PROGRAM, make_app, make_workspace, screen_text, wait_for

from scara_tui.tui.screens.dialogs import ConfirmScreen
from scara_tui.tui.screens.editor import EditorScreen
from scara_tui.tui.screens.save_changes import SaveChangesScreen
from scara_tui.tui.widgets.diagnostics_list import DiagnosticsList
from scara_tui.workspace.recovery import RecoveryStore


@pytest.fixture
def workspace(tmp_path):
    return make_workspace(tmp_path / "ws")


async def settle(pilot):
    """Let the check worker finish and its result reach the screen."""
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()
    await pilot.pause()


async def open_editor(pilot):
    await pilot.pause()
    await pilot.press("f7")
    await pilot.pause()
    screen = pilot.app.screen
    assert isinstance(screen, EditorScreen)
    return screen


async def test_editor_opens_the_session_program_with_line_numbers(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        assert editor.text_area.text == DEMO_PROGRAM
        assert editor.text_area.has_focus
        shown = screen_text(app)
        assert " 1  ' pick and place" in shown
        assert "demo.prg" in shown and "saved" in shown


async def test_typing_marks_dirty_and_ctrl_s_saves_the_file(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press("ctrl+end")
        await pilot.press(*"DELAY 1", "enter")
        await pilot.pause()
        assert editor.dirty
        assert editor.unsaved_changes() == ["demo.prg (EDIT)"]
        assert "modified" in screen_text(app)
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert not editor.dirty
        assert (workspace / "demo.prg").read_text() == DEMO_PROGRAM + "DELAY 1\n"
        # the atomic write leaves no temporary file behind
        assert sorted(p.name for p in workspace.iterdir() if p.name.startswith(".")) == []


async def test_undo_and_redo(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press(*"XYZ")
        await pilot.pause()
        assert editor.text_area.text.startswith("XYZ")
        await pilot.press("ctrl+z")
        await pilot.pause()
        assert editor.text_area.text == DEMO_PROGRAM
        assert not editor.dirty
        await pilot.press("ctrl+y")
        assert editor.text_area.text.startswith("XYZ")


async def test_check_marks_errors_lists_them_and_jumps(workspace):
    program = "SPEED 50\nMOVEE P1\nHOME\nGO XY(1, 2\n"
    (workspace / "demo.prg").write_text(program)
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press("f8")
        await settle(pilot)
        lines = sorted({d.line for d in editor.diagnostics})
        assert lines == [2, 4]
        problems = app.screen.query_one(DiagnosticsList)
        assert problems.display and problems.option_count == 2
        # the check jumped to the first problem
        assert editor.text_area.cursor_location[0] == 1
        marks = {m.line for m in editor.text_area.marks}
        assert marks == {2, 4}
        shown = screen_text(app)
        assert "MOVEE" in shown and "did you mean MOVE" in shown
        await pilot.press("ctrl+n")
        assert editor.text_area.cursor_location[0] == 3
        await pilot.press("ctrl+n")          # cycles
        assert editor.text_area.cursor_location[0] == 1
        # choosing from the list jumps too
        problems.focus()
        problems.highlighted = 1
        await pilot.press("enter")
        await pilot.pause()
        assert editor.text_area.cursor_location[0] == 3
        assert editor.text_area.has_focus


async def test_at_80x24_the_problem_list_stays_small_and_the_cursor_line_in_view(workspace):
    program = "".join("MOVE P1\n" if i % 2 else f'PRINT "line {i}"\n' for i in range(20))
    (workspace / "demo.prg").write_text(program)
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        area = editor.text_area
        await pilot.press("ctrl+end", "enter", *"MOVE hold1", "enter", *"MOVV P2")
        long_errors = "".join(f"\nMOVV{'X' * 60}{n} P2" for n in range(8))   # 8 long problems
        for check in range(2):
            await pilot.press("f8")
            await settle(pilot)
            row = area.cursor_location[0]
            top = area.scroll_offset.y
            assert top <= row < top + area.size.height, (check, row, top)   # cursor line shown
            problems = app.screen.query_one(DiagnosticsList)
            assert problems.display and problems.size.height <= 6
            assert area.size.height >= 10
            status = str(app.screen.query_one("#edit-status").render())
            assert f"Ln {row + 1}" in status and "did you mean MOVE" in status
            if check == 0:
                area.insert(long_errors, area.document.end)
        assert len(editor.diagnostics) >= 9
        assert problems.size.height <= 6 and area.size.height >= 10
        # each problem wrapped whole, never cut (the list scrolls; tests/screens/test_fit_80x24.py)
        shown = screen_text(app).splitlines()
        problem_lines = [line for line in shown if "MOVVX" in line]
        assert problem_lines and not any("…" in line for line in problem_lines), problem_lines


async def test_check_of_a_clean_program_hides_the_list(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press("f8")
        await settle(pilot)
        assert editor.diagnostics == ()
        assert not app.screen.query_one(DiagnosticsList).display
        assert "no problems" in screen_text(app)


async def test_find_selects_matches_and_wraps(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press("ctrl+f")
        await pilot.press(*"home", "enter")      # HOME on line 5 (case-insensitive)
        await pilot.pause()
        assert editor.text_area.selected_text == "HOME"
        assert editor.text_area.selection.start == (4, 0)
        await pilot.press("escape")
        assert editor.text_area.has_focus
        (editor.text_area.selection.start)
        await pilot.press("ctrl+g")               # only one match: wraps back to it
        assert editor.text_area.selection.start == (4, 0)
        assert not editor.find_next("no such text")


async def test_function_keys_still_switch_modes_from_the_text(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        assert editor.text_area.has_focus
        await pilot.press("f1")
        await pilot.pause()
        assert app.current_mode == "menu"
        await pilot.press("f7")
        await pilot.pause()
        assert app.current_mode == "edit"
        await pilot.press("f6")
        await pilot.pause()
        assert app.current_mode == "files"


async def test_quit_with_unsaved_changes_asks(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await open_editor(pilot)
        await pilot.press("x")
        await pilot.press("f10")
        await pilot.pause()
        assert isinstance(app.screen, ConfirmScreen)
        assert "demo.prg" in app.screen.question
        await pilot.press("n")
        await pilot.pause()
        assert isinstance(app.screen, EditorScreen)


async def test_opening_another_file_with_unsaved_changes_asks(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press(*"ZZ")
        editor.open_file(workspace / "other.prg")
        await pilot.pause()
        assert isinstance(app.screen, SaveChangesScreen)
        await pilot.press("c")                      # cancel: keep editing demo.prg
        await pilot.pause()
        assert editor.relative == "demo.prg" and editor.dirty
        assert app.session.program == workspace / "demo.prg"
        editor.open_file(workspace / "other.prg")
        await pilot.pause()
        await pilot.press("s")                      # save, then open
        await pilot.pause()
        assert (workspace / "demo.prg").read_text().startswith("ZZ")
        assert editor.relative == "other.prg" and editor.text_area.text == "HOME\n"
        assert app.session.program == workspace / "other.prg"
        await pilot.press(*"QQ")
        editor.open_file(workspace / "demo.prg")
        await pilot.pause()
        await pilot.press("d")                      # discard
        await pilot.pause()
        assert (workspace / "other.prg").read_text() == "HOME\n"
        assert editor.relative == "demo.prg"


async def test_switching_the_session_program_elsewhere_reopens_on_resume(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press("f1")
        app.session.program = workspace / "other.prg"
        await pilot.press("f7")
        await pilot.pause()
        assert editor.relative == "other.prg"


async def test_a_failed_save_keeps_the_text_and_says_why(workspace, monkeypatch):
    import scara_tui.tui.screens.editor as editor_module

    def full_disk(path, text):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(editor_module, "atomic_write_text", full_disk)
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press(*"NEW")
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert editor.dirty
        assert (workspace / "demo.prg").read_text() == DEMO_PROGRAM
        messages = [n.message for n in app._notifications]  # noqa: SLF001
        assert any("the disk is full" in m for m in messages)
        # ... and the recovery file was written instead
        assert RecoveryStore(workspace).load("demo.prg").text.startswith("NEW")


async def test_save_refuses_to_overwrite_an_outside_change_silently(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press(*"MINE ")
        (workspace / "demo.prg").write_text("THEIRS\n")
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert isinstance(app.screen, ConfirmScreen)
        await pilot.press("n")
        await pilot.pause()
        assert (workspace / "demo.prg").read_text() == "THEIRS\n"
        await pilot.press("ctrl+s")
        await pilot.pause()
        await pilot.press("y")
        await pilot.pause()
        assert (workspace / "demo.prg").read_text().startswith("MINE ")


async def test_autosave_writes_recovery_and_a_new_session_offers_it(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press(*"UNSAVED ")
        editor._autosave()                             # what the timer does every 2 s
        record = json.loads(RecoveryStore(workspace).path_for("demo.prg").read_text())
        assert record["text"] == "UNSAVED " + DEMO_PROGRAM
        # simulate a crash: the app goes away without saving
    assert (workspace / "demo.prg").read_text() == DEMO_PROGRAM

    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        await pilot.press("f7")
        await pilot.pause()
        assert isinstance(app.screen, ConfirmScreen)
        assert "recovered" in app.screen.question and "demo.prg" in app.screen.question
        await pilot.press("y")
        await pilot.pause()
        editor = app.screen
        assert isinstance(editor, EditorScreen)
        assert editor.text_area.text == "UNSAVED " + DEMO_PROGRAM
        assert editor.dirty
        await pilot.press("ctrl+z")                    # back to the file's text
        assert editor.text_area.text == DEMO_PROGRAM
        await pilot.press("ctrl+y")
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert (workspace / "demo.prg").read_text() == "UNSAVED " + DEMO_PROGRAM
        assert RecoveryStore(workspace).load("demo.prg") is None


async def test_declining_the_recovery_removes_it(workspace):
    RecoveryStore(workspace).save("demo.prg", "LOST WORK\n", None)
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        await pilot.press("f7")
        await pilot.pause()
        assert isinstance(app.screen, ConfirmScreen)
        await pilot.press("n")
        await pilot.pause()
        assert app.screen.text_area.text == DEMO_PROGRAM
        assert RecoveryStore(workspace).load("demo.prg") is None


async def test_a_recovery_equal_to_the_file_is_dropped_silently(workspace):
    RecoveryStore(workspace).save("demo.prg", DEMO_PROGRAM, None)
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await open_editor(pilot)
        assert RecoveryStore(workspace).load("demo.prg") is None


async def test_yaml_files_are_checked_by_their_loader(workspace):
    (workspace / "points.yaml").write_text("format: scara-points/1\npoints:\n  P1: {x: 1, y: oops}\n")
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        editor.open_file(workspace / "points.yaml")
        await pilot.pause()
        assert editor.relative == "points.yaml"
        await pilot.press("f8")
        await settle(pilot)
        assert len(editor.diagnostics) == 1
        assert editor.diagnostics[0].line == 3


async def test_check_also_plans_the_program_undefined_points_are_errors(workspace):
    (workspace / "demo.prg").write_text("SPEED 50\nMOVE P1\nMOVE NOWHERE\n")
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press("f8")
        await settle(pilot)
        assert [d.line for d in editor.diagnostics] == [3]
        assert "NOWHERE" in editor.diagnostics[0].message


async def test_run_refuses_a_program_with_errors(workspace):
    (workspace / "demo.prg").write_text("MOVEE P1\n")
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press("f9")
        await settle(pilot)
        assert app.current_mode == "edit"
        assert [d.line for d in editor.diagnostics] == [1]


async def test_run_saves_and_runs_on_the_program_screen(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await open_editor(pilot)
        await pilot.press("ctrl+end", *"DELAY 0.1", "enter")
        await pilot.press("f9")
        await settle(pilot)
        assert (workspace / "demo.prg").read_text().endswith("DELAY 0.1\n")
        assert app.current_mode == "program"
        await wait_for(pilot, lambda: bool(app.session.runs), "the run to be stored")
        assert app.session.runs[-1].program == workspace / "demo.prg"


async def test_leaving_edit_with_unsaved_changes_asks(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press(*"ABC")
        await pilot.press("f4")
        await pilot.pause()
        assert isinstance(app.screen, SaveChangesScreen)
        await pilot.press("c")                          # stay
        await pilot.pause()
        assert app.current_mode == "edit" and editor.dirty
        await pilot.press("f1")
        await pilot.pause()
        await pilot.press("l")                          # leave unsaved: kept in the editor
        await pilot.pause()
        assert app.current_mode == "menu" and editor.dirty
        assert RecoveryStore(workspace).load("demo.prg").text.startswith("ABC")
        await pilot.press("f7")
        await pilot.pause()
        await pilot.press("f1")
        await pilot.pause()
        await pilot.press("s")                          # save and leave
        await pilot.pause()
        assert app.current_mode == "menu" and not editor.dirty
        assert (workspace / "demo.prg").read_text().startswith("ABC")


async def test_save_as_writes_a_new_file_and_keeps_the_old_one(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        editor = await open_editor(pilot)
        await pilot.press(*"NEW ")
        editor.action_save_as()
        await pilot.pause()
        field = app.screen.query_one("#answer")
        field.value = "copy.prg"
        await pilot.press("enter")
        await pilot.pause()
        assert (workspace / "copy.prg").read_text() == "NEW " + DEMO_PROGRAM
        assert (workspace / "demo.prg").read_text() == DEMO_PROGRAM
        assert editor.relative == "copy.prg" and not editor.dirty
        assert app.session.program == workspace / "copy.prg"
        await pilot.press("ctrl+z")                     # the history survived the new name
        assert editor.text_area.text == DEMO_PROGRAM

"""FILES: the file manager as a user drives it."""

from __future__ import annotations

import pytest
from screen_support import make_app, make_workspace, screen_text, wait_for

from scara_tui.tui.screens.dialogs import ConfirmScreen, PromptScreen
from scara_tui.tui.screens.editor import EditorScreen
from scara_tui.tui.screens.file_viewer import FileViewerScreen
from scara_tui.tui.screens.files import FilesScreen


@pytest.fixture
def workspace(tmp_path):
    return make_workspace(tmp_path / "ws")


async def open_files(pilot) -> FilesScreen:
    await pilot.pause()
    await pilot.press("f6")
    await pilot.pause()
    screen = pilot.app.screen
    assert isinstance(screen, FilesScreen)
    return screen


async def select(pilot, files: FilesScreen, name: str) -> None:
    row = [e.name for e in files.entries].index(name)
    files.table.move_cursor(row=row)
    await pilot.pause()
    assert files.selected.name == name


async def answer(pilot, text: str) -> None:
    assert isinstance(pilot.app.screen, PromptScreen)
    field = pilot.app.screen.query_one("#answer")
    field.value = ""
    await pilot.press(*text, "enter")
    await pilot.pause()


async def test_lists_the_workspace_and_previews_the_selection(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        files = await open_files(pilot)
        assert [e.name for e in files.entries] == ["results", "demo.prg", "other.prg", "points.yaml"]
        await select(pilot, files, "points.yaml")
        shown = screen_text(app)
        assert "* demo.prg" in shown              # the session's program is marked
        assert "scara-points/1" in shown          # preview of the selection


async def test_new_file_then_open_it_in_the_editor(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        files = await open_files(pilot)
        await pilot.press("n")
        await answer(pilot, "pick")
        assert (workspace / "pick.prg").exists()
        assert files.selected.name == "pick.prg"
        await pilot.press("enter")
        await pilot.pause()
        assert isinstance(app.screen, EditorScreen)
        assert app.screen.relative == "pick.prg"
        assert app.session.program == workspace / "pick.prg"


async def test_copy_rename_and_delete_with_confirmation(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        files = await open_files(pilot)
        await select(pilot, files, "other.prg")
        await pilot.press("c")
        await answer(pilot, "other2.prg")
        assert (workspace / "other2.prg").read_text() == "HOME\n"
        await pilot.press("r")
        await answer(pilot, "third.prg")
        assert (workspace / "third.prg").exists() and not (workspace / "other2.prg").exists()
        await pilot.press("d")
        await pilot.pause()
        assert isinstance(app.screen, ConfirmScreen)
        assert "third.prg" in app.screen.question
        await pilot.press("n")                     # keep it
        await pilot.pause()
        assert (workspace / "third.prg").exists()
        await pilot.press("d")
        await pilot.pause()
        await pilot.press("y")
        await pilot.pause()
        assert not (workspace / "third.prg").exists()
        assert "third.prg" not in [e.name for e in files.entries]


async def test_copy_as_a_bare_name_stays_a_runnable_program(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        files = await open_files(pilot)
        await select(pilot, files, "demo.prg")
        await pilot.press("c")
        await answer(pilot, "demo")
        assert not (workspace / "demo").exists()   # demo -> demo.prg, which exists: refused
        assert files.selected.name == "demo.prg"
        await pilot.press("c")
        await answer(pilot, "copy1")
        assert (workspace / "copy1.prg").read_text() == (workspace / "demo.prg").read_text()
        assert files.selected.name == "copy1.prg" and files.selected.kind == "program"


async def test_errors_are_shown_in_plain_words_and_nothing_changes(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        files = await open_files(pilot)
        await select(pilot, files, "other.prg")
        await pilot.press("r")
        await answer(pilot, "../outside.prg")
        assert not (workspace.parent / "outside.prg").exists()
        await pilot.press("r")
        await answer(pilot, "demo.prg")
        assert (workspace / "other.prg").read_text() == "HOME\n"
        messages = [n.message for n in app._notifications]  # noqa: SLF001
        assert any("without folders" in m for m in messages)
        assert any("already exists" in m for m in messages)


async def test_folders_are_entered_and_left(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        files = await open_files(pilot)
        await select(pilot, files, "results")
        await pilot.press("enter")
        await pilot.pause()
        assert files.folder == "results"
        assert [e.name for e in files.entries] == ["run1.csv"]
        assert "ws/results/" in screen_text(app)
        await pilot.press("backspace")
        await pilot.pause()
        assert files.folder == "" and files.selected.name == "results"


async def test_show_opens_a_read_only_viewer(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        files = await open_files(pilot)
        await select(pilot, files, "points.yaml")
        await pilot.press("s")
        await pilot.pause()
        assert isinstance(app.screen, FileViewerScreen)
        assert "P1:" in screen_text(app)
        await pilot.press("x")                      # read only: typing changes nothing
        await pilot.press("escape")
        await pilot.pause()
        assert isinstance(app.screen, FilesScreen)
        assert (workspace / "points.yaml").read_text().startswith("format")


async def test_renaming_the_open_program_moves_the_editor_and_session(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        await pilot.press("f7")
        await pilot.pause()
        editor = app.screen
        await pilot.press(*"EDITED ")
        await pilot.press("f6")
        await pilot.pause()
        await pilot.press("l")                      # leave EDIT with the changes unsaved
        files = await open_files(pilot)
        await select(pilot, files, "demo.prg")
        await pilot.press("r")
        await answer(pilot, "renamed.prg")
        assert app.session.program == workspace / "renamed.prg"
        assert editor.relative == "renamed.prg" and editor.dirty
        await pilot.press("f7")
        await pilot.pause()
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert (workspace / "renamed.prg").read_text().startswith("EDITED ")
        assert not (workspace / "demo.prg").exists()


async def test_deleting_the_open_program_keeps_the_editor_text_as_unsaved(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        await pilot.press("f7")
        await pilot.pause()
        editor = app.screen
        files = await open_files(pilot)
        await select(pilot, files, "demo.prg")
        await pilot.press("d")
        await pilot.pause()
        await pilot.press("y")
        await pilot.pause()
        assert editor.dirty                         # its text now exists only in the editor
        assert editor.unsaved_changes()


async def test_run_starts_the_program_on_the_program_screen(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        files = await open_files(pilot)
        app.session.program = workspace / "other.prg"
        await select(pilot, files, "points.yaml")
        await pilot.press("x")                      # not a program
        await pilot.pause()
        assert app.current_mode == "files"
        await select(pilot, files, "demo.prg")
        await pilot.press("x")
        await pilot.pause()
        assert app.current_mode == "program"
        assert app.session.program == workspace / "demo.prg"
        await wait_for(pilot, lambda: bool(app.session.runs), "the run to be stored")
        assert app.session.runs[-1].program == workspace / "demo.prg"


async def test_files_with_recovered_work_are_marked(workspace):
    from scara_tui.workspace.recovery import RecoveryStore

    RecoveryStore(workspace).save("other.prg", "HOME\nDELAY 1\n", None)
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await open_files(pilot)
        shown = screen_text(app)
        assert "! other.prg" in shown and "unsaved work recovered" in shown

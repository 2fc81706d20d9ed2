"""FILES rename keeps the suffix, as copy and new do: ``cell_b`` for ``cell_a.prg`` becomes
``cell_b.prg`` (issue 15); a name with a suffix of its own is taken as typed, folders too."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from screen_support import make_app, make_workspace, wait_for

from scara_tui.workspace.files import classify, copy_file, list_folder, rename_file
from scara_tui.workspace.folder import Workspace


@pytest.fixture
def workspace(tmp_path):
    return Workspace(make_workspace(tmp_path / "ws"))


def test_rename_without_a_suffix_keeps_the_program_suffix(workspace):
    path = rename_file(workspace, "demo.prg", "cell_b")
    assert path.name == "cell_b.prg"
    assert path.read_text().startswith("' pick and place")
    assert not (workspace.folder / "demo.prg").exists()
    assert {e.name: e.kind for e in list_folder(workspace)}["cell_b.prg"] == "program"


def test_rename_keeps_the_whole_suffix_and_takes_a_typed_one_as_is(workspace):
    (workspace.folder / "fara.robot.yaml").write_text("format: x\n")
    assert rename_file(workspace, "fara.robot.yaml", "mine").name == "mine.robot.yaml"
    assert rename_file(workspace, "other.prg", "notes.txt").name == "notes.txt"
    assert rename_file(workspace, "results", "archive").name == "archive"      # a folder: as typed


@settings(max_examples=30, deadline=None)
@given(stem=st.from_regex(r"[A-Za-z][A-Za-z0-9_-]{0,11}", fullmatch=True))
def test_rename_and_copy_give_the_same_name_for_the_same_answer(tmp_path_factory, stem):
    workspace = Workspace(make_workspace(tmp_path_factory.mktemp("ws")))
    if stem in ("demo", "other", "points"):
        return
    copied = copy_file(workspace, "demo.prg", stem)
    copied.unlink()
    renamed = rename_file(workspace, "demo.prg", stem)
    assert renamed.name == copied.name == f"{stem}.prg"
    assert classify(renamed.name) == classify("demo.prg")


async def test_files_screen_rename_to_a_bare_name_shows_the_program(tmp_path):
    folder = make_workspace(tmp_path / "ws")
    app = make_app(folder)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("f6")
        await wait_for(pilot, lambda: type(app.screen).__name__ == "FilesScreen", "FILES")
        screen = app.screen
        screen.table.move_cursor(row=[e.name for e in screen.entries].index("demo.prg"))
        await wait_for(pilot, lambda: screen.selected is not None and screen.selected.name == "demo.prg",
                       "demo.prg selected")
        await pilot.press("r")
        await wait_for(pilot, lambda: type(app.screen).__name__ == "PromptScreen", "the rename prompt")
        assert "suffix is kept" in str(app.screen.query_one("Label").render())
        await pilot.press("ctrl+u", *"cell_b", "enter")
        await wait_for(pilot, lambda: (folder / "cell_b.prg").exists(), "cell_b.prg")
        assert not (folder / "cell_b").exists()

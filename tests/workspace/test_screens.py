"""The hostile workspaces as the screens meet them: TEACH saving, FILES listing and previewing."""

from __future__ import annotations

import os
import shutil

from screen_support import make_app, make_workspace, wait_for

from scara_tui.engine.control import ControllerConfig
from scara_tui.runs.runner import Runner
from scara_tui.tui.app import ScaraApp
from scara_tui.tui.screens.dialogs import ConfirmScreen, PromptScreen
from scara_tui.tui.screens.evaluate import EvaluateScreen
from scara_tui.tui.screens.files import FilesScreen
from scara_tui.tui.screens.teach import TeachScreen
from scara_tui.tui.session import Session
from scara_tui.workspace.folder import Workspace, demo_folder

SECRET = "format: scara-points/1\npoints: {}\n# someone else's file\n"


async def test_teach_never_writes_a_points_file_linked_outside(tmp_path):
    folder = make_workspace(tmp_path / "ws")
    outside = tmp_path / "elsewhere.yaml"
    outside.write_text(SECRET)
    (folder / "points.yaml").unlink()
    os.symlink(outside, folder / "points.yaml")
    app = make_app(folder)
    async with app.run_test(size=(100, 30)) as pilot:
        await pilot.pause()
        await pilot.press("f3")
        await wait_for(pilot, lambda: isinstance(app.screen, TeachScreen), "TEACH")
        screen = app.screen
        assert screen.load_problem and "outside the workspace" in screen.load_problem
        await pilot.press("p")
        await wait_for(pilot, lambda: isinstance(app.screen, PromptScreen), "the name prompt")
        await pilot.press("enter")
        await wait_for(pilot, lambda: screen.points.book.names() == ["P1"], "P1 recorded")
        await pilot.press("ctrl+s")
        await wait_for(pilot, lambda: isinstance(app.screen, ConfirmScreen), "the replace question")
        await pilot.press("y")
        await wait_for(pilot, lambda: app.screen is screen, "back in TEACH")
        message = str(screen.query_one("#teach-message").render())
        assert "outside the workspace" in message
        assert screen.points.book.modified
    assert outside.read_text() == SECRET


async def test_files_lists_and_previews_a_fifo_and_a_symlink_loop(tmp_path, fifo_at):
    folder = make_workspace(tmp_path / "ws")
    feeder = fifo_at(folder / "pipe.prg")
    os.symlink("loop.prg", folder / "loop.prg")
    app = make_app(folder)
    async with app.run_test(size=(100, 30)) as pilot:
        await pilot.pause()
        await pilot.press("f6")
        await wait_for(pilot, lambda: isinstance(app.screen, FilesScreen), "FILES")
        files = app.screen
        names = [e.name for e in files.entries]
        assert {"pipe.prg", "loop.prg"} <= set(names)
        box = files.query_one("#files-preview")
        for name, expected in (("pipe.prg", "not a regular file"), ("loop.prg", "loop")):
            files.table.move_cursor(row=names.index(name))
            await wait_for(pilot, lambda shown=expected: shown in str(box.render()), f"the preview of {name}")
    assert feeder.opened == 0, "the FIFO was opened for reading"


async def test_evaluate_never_exports_into_a_results_folder_linked_outside(tmp_path):
    target = tmp_path / "ws"
    shutil.copytree(demo_folder(), target)
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    os.symlink(outside, target / "results")
    workspace = Workspace(target)
    outcome = Runner(workspace).run_program(target / "demo.prg", workspace.robot.home(), ControllerConfig())
    session = Session(workspace)
    session.add_run(outcome.record("demo.prg #1"))
    app = ScaraApp(session)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        await pilot.press("f5")
        await wait_for(pilot, lambda: isinstance(app.screen, EvaluateScreen), "EVALUATE")
        screen = app.screen
        await pilot.press("x")
        await wait_for(pilot, lambda: screen.exported or any(
            "outside the workspace" in n.message for n in app._notifications),
            "the export or its refusal")
    assert list(outside.iterdir()) == []

"""One convention for Esc, Home and End (issue 15): Esc backs out of what the screen is in (a
folder in FILES; a zoom, a comparison, another view in EVALUATE) one step at a time, and never
leaves the screen; Home and End go to the first and the last entry of FILES' list."""

from __future__ import annotations

import pytest
from screen_support import make_app, make_workspace, open_mode, wait_for

from scara_tui.engine.control import ControllerConfig
from scara_tui.runs.runner import Runner
from scara_tui.tui.app import ScaraApp
from scara_tui.tui.session import Session
from scara_tui.workspace.folder import Workspace


# ------------------------------------------------------------------ FILES
@pytest.fixture
def files_workspace(tmp_path):
    folder = make_workspace(tmp_path / "ws")
    (folder / "cells").mkdir()
    for name in ("a.prg", "b.prg", "c.prg"):
        (folder / "cells" / name).write_text("HOME\n")
    return folder


async def test_files_home_and_end_go_to_the_first_and_last_entry(files_workspace):
    app = make_app(files_workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        files = await open_mode(app, pilot, "f6", "FilesScreen")
        names = [e.name for e in files.entries]
        assert len(names) >= 4
        await pilot.press("end")
        await wait_for(pilot, lambda: files.selected.name == names[-1], "the last entry")
        await pilot.press("home")
        await wait_for(pilot, lambda: files.selected.name == names[0], "the first entry")
        await pilot.press("down", "down", "end", "up")
        await wait_for(pilot, lambda: files.selected.name == names[-2], "one above the last")


async def test_files_escape_goes_up_a_folder_and_stays_in_files_at_the_top(files_workspace):
    app = make_app(files_workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        files = await open_mode(app, pilot, "f6", "FilesScreen")
        files.table.move_cursor(row=[e.name for e in files.entries].index("cells"))
        await pilot.press("enter")
        await wait_for(pilot, lambda: files.folder == "cells", "inside cells/")
        await pilot.press("escape")
        await wait_for(pilot, lambda: files.folder == "", "back at the top")
        assert files.selected.name == "cells"                     # where it came from
        await pilot.press("escape")
        await pilot.pause()
        assert app.screen is files and files.folder == ""


# ------------------------------------------------------------------ EVALUATE
@pytest.fixture
def runs_workspace(tmp_path):
    folder = make_workspace(tmp_path / "ws", program="GO P1\n")
    workspace = Workspace(folder)
    runner = Runner(workspace)
    runs = []
    for number, config in enumerate((ControllerConfig(), ControllerConfig(bandwidth=20.0)), 1):
        outcome = runner.run_program(folder / "demo.prg", workspace.robot.home(), config)
        runs.append(outcome.record(f"demo.prg #{number}"))
    return workspace, runs


async def test_evaluate_escape_backs_out_of_zoom_then_comparison_then_the_view(runs_workspace):
    workspace, runs = runs_workspace
    session = Session(workspace)
    for run in runs:
        session.add_run(run)
    app = ScaraApp(session)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_mode(app, pilot, "f5", "EvaluateScreen")
        await wait_for(pilot, lambda: screen.run is not None and screen.window is not None, "a run shown")
        other = next(i for i in range(len(runs)) if i != screen.run_index)
        screen.set_compare(other)
        await pilot.press("s")                                    # the summary, ...
        await pilot.press("w", "plus")                            # ... the world plots, zoomed in
        await wait_for(pilot, lambda: screen.view == "world" and not screen.window.is_full, "zoomed in")
        await pilot.press("escape")
        await wait_for(pilot, lambda: screen.window.is_full, "the whole time again")
        assert screen.compare is not None and screen.view == "world"
        await pilot.press("escape")
        await wait_for(pilot, lambda: screen.compare is None, "the comparison closed")
        assert screen.view == "world"
        await pilot.press("escape")
        await wait_for(pilot, lambda: screen.view == "joints", "back to the joint plots")
        await pilot.press("a")
        await wait_for(pilot, lambda: screen.layout_mode == "joints", "all joints")
        await pilot.press("escape")
        await wait_for(pilot, lambda: screen.layout_mode == "single", "one plot again")
        await pilot.press("escape")                               # nothing left: stays
        await pilot.pause()
        assert app.screen is screen and screen.view == "joints" and screen.run is not None

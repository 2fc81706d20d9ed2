"""At 80 x 24 nothing that matters is cut: EDIT's problem and its hint, PROGRAM's refusal and
its hint, FILES' long names, every row of EVALUATE's summary and the controller dialog's error
wrap (or fold) on screen; and F12 shows each screen's long texts and its recent messages in
full in a scrolling panel, one key away."""

from __future__ import annotations

import re
import shutil

import pytest
from screen_support import screen_text, wait_for

from scara_tui.engine.control import ControllerConfig
from scara_tui.runs.evaluation_view import run_view, summary_rows
from scara_tui.runs.runner import Runner
from scara_tui.tui.app import ScaraApp
from scara_tui.tui.screens.files import LIST_WIDTH
from scara_tui.tui.screens.message_panel import MessagePanel
from scara_tui.tui.session import Session
from scara_tui.workspace.folder import Workspace, demo_folder

SIZE = (80, 24)
#: In the dead zone: the refusal's message and hint take more than six lines at 80 columns.
DEAD_ZONE = "MOVE XY(100, 0, 150, 0)"
OUT_OF_REACH = "GO XY(2000, 0, 150, 0)"
LONG_NAMES = [f"cell1_5_payload_unknown_{s}.prg" for s in "abcd"]


@pytest.fixture
def workspace(tmp_path):
    folder = tmp_path / "ws"
    shutil.copytree(demo_folder(), folder)
    return Workspace(folder)


def words(text: str) -> str:
    """``text`` with every run of white space (line breaks included) made one space, borders
    (box drawing, blocks) taken for white space."""
    return " ".join(re.sub("[\u2500-\u259f]", " ", text).split())


def on_screen(app, text: str) -> bool:
    """``text`` is shown whole, wrapped over lines as it may be."""
    return words(text) in words(screen_text(app))


async def full_text_panel(pilot) -> MessagePanel:
    await pilot.press("f12")
    await wait_for(pilot, lambda: isinstance(pilot.app.screen, MessagePanel), "the F12 panel")
    return pilot.app.screen


async def close_panel(pilot, screen_type) -> None:
    await pilot.press("escape")
    await wait_for(pilot, lambda: isinstance(pilot.app.screen, screen_type), "the panel closed")


def problem_text(diagnostic) -> str:
    return diagnostic.message + (f" {diagnostic.hint}" if diagnostic.hint else "")


async def test_edit_shows_a_long_problem_and_its_hint_whole(workspace):
    from scara_tui.tui.screens.editor import EditorScreen
    from scara_tui.tui.widgets.diagnostics_list import DiagnosticsList

    (workspace.folder / "far.prg").write_text(f"SPEED 50\n{OUT_OF_REACH}\n")
    app = ScaraApp(Session(workspace))
    async with app.run_test(size=SIZE) as pilot:
        app.set_program(workspace.folder / "far.prg")
        await pilot.press("f7")
        await wait_for(pilot, lambda: isinstance(app.screen, EditorScreen), "EDIT")
        await pilot.press("f8")
        problems = app.screen.query_one(DiagnosticsList)
        await wait_for(pilot, lambda: problems.diagnostics, "the check's problems")
        [problem] = problems.diagnostics
        assert len(problem_text(problem)) > 2 * SIZE[0]          # too long for one line
        await wait_for(pilot, lambda: on_screen(app, problem.message), "the whole message on screen")
        assert on_screen(app, problem.hint)
        panel = await full_text_panel(pilot)
        assert words(problem.message) in words(panel.text()) and words(problem.hint) in words(panel.text())
        await close_panel(pilot, EditorScreen)


async def test_program_shows_a_refusal_and_its_hint_whole(workspace):
    from scara_tui.tui.screens.program import ProgramScreen

    app = ScaraApp(Session(workspace))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("f4")
        await wait_for(pilot, lambda: isinstance(app.screen, ProgramScreen), "PROGRAM")
        await pilot.press("colon")
        await pilot.press(*[c if c != " " else "space" for c in DEAD_ZONE], "enter")
        box = app.screen.query_one("#program-diagnostic")
        await wait_for(pilot, lambda: box.has_class("-shown") and app.screen.query_one("#program-log").entries,
                       "the refusal")
        shown = str(box.content)
        hint = shown[shown.rindex("("):]                          # the advice, at the end
        assert len(shown.splitlines()) + len(shown) // SIZE[0] > 6  # more than the old six lines
        await wait_for(pilot, lambda: on_screen(app, hint), "the refusal's hint on screen")
        panel = await full_text_panel(pilot)
        assert words(hint) in words(panel.text())
        await close_panel(pilot, ProgramScreen)


async def test_files_names_fold_instead_of_being_cut(workspace):
    from scara_tui.tui.screens.files import FilesScreen

    for name in LONG_NAMES:
        (workspace.folder / name).write_text("HOME\n")
    app = ScaraApp(Session(workspace))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("f6")
        await wait_for(pilot, lambda: isinstance(app.screen, FilesScreen) and app.screen.entries, "FILES")
        screen = app.screen
        table = screen.table
        name_width = table.columns["name"].width
        assert len(LONG_NAMES[0]) > name_width                      # longer than its column ...
        await pilot.pause()
        column = "".join(line[1:1 + name_width + 1].strip() for line in screen_text(app).splitlines()[3:])
        for name in LONG_NAMES:                                     # ... yet every name reads whole
            assert name in column, name
        assert LIST_WIDTH == screen.query_one("#files-left").size.width
        row = next(i for i, e in enumerate(screen.entries) if e.name == LONG_NAMES[2])
        table.move_cursor(row=row)
        await pilot.pause()
        panel = await full_text_panel(pilot)
        assert LONG_NAMES[2] in panel.text()
        await close_panel(pilot, FilesScreen)


async def test_every_summary_row_of_a_run_is_on_screen(workspace):
    from scara_tui.tui.screens.evaluate import EvaluateScreen

    outcome = Runner(workspace).run_program(workspace.folder / "demo.prg", workspace.robot.home(), ControllerConfig())
    record = outcome.record("demo.prg #1")
    session = Session(workspace)
    session.add_run(record)
    app = ScaraApp(session)
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("f5")
        await wait_for(pilot, lambda: isinstance(app.screen, EvaluateScreen), "EVALUATE")
        await pilot.press("s")
        rows = summary_rows(run_view(record))
        await wait_for(pilot, lambda: "cycle time" in screen_text(app), "the summary")
        shown = screen_text(app)
        named = ["cycle time", "d3 peak effort", "θ4 peak effort", "violations", "started from"]  # the issue's
        missing = [label for label in named if label not in shown]
        assert not missing, f"summary rows off the screen at 80x24: {missing}\n{shown}"
        table = app.screen.query_one("#eval-summary-table")
        table.focus()
        await pilot.press(*["pagedown"] * 3)                        # the rest scrolls into view
        await wait_for(pilot, lambda: rows[-1].label in screen_text(app), "the summary's last row")
        panel = await full_text_panel(pilot)
        for row in rows:
            assert f"{row.label}: {row.text}" in panel.text()
        await close_panel(pilot, EvaluateScreen)


async def test_the_controller_dialogs_error_wraps_whole(workspace):
    from scara_tui.tui.screens.controller_settings import ControllerSettingsScreen

    app = ScaraApp(Session(workspace))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("f4")
        await pilot.pause()
        await pilot.press("c")
        await wait_for(pilot, lambda: isinstance(app.screen, ControllerSettingsScreen), "the controller dialog")
        app.screen.query_one("#num-bandwidth").value = "fifty radians per second, as the seed's Fig. 8 has it"
        await pilot.press("ctrl+s")
        error = app.screen.query_one("#settings-error")
        await wait_for(pilot, lambda: str(error.content), "the error")
        assert len(str(error.content)) > 56                         # wider than the dialog
        await wait_for(pilot, lambda: on_screen(app, str(error.content)), "the whole error on screen")


async def test_f12_keeps_a_screens_messages_after_their_toast_is_gone(workspace):
    from scara_tui.tui.screens.evaluate import EvaluateScreen

    app = ScaraApp(Session(workspace))
    async with app.run_test(size=SIZE) as pilot:
        await pilot.press("f5")
        await wait_for(pilot, lambda: isinstance(app.screen, EvaluateScreen), "EVALUATE")
        long = "a message far longer than a toast's box can hold, " * 4
        app.screen.notify(long, timeout=0.01)
        await wait_for(pilot, lambda: not app._notifications, "the toast gone")  # noqa: SLF001
        panel = await full_text_panel(pilot)
        assert words(long) in words(panel.text())
        await close_panel(pilot, EvaluateScreen)

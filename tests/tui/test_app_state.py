"""The app's shared state the screens watch (reactive ``ascii_mode`` and ``program``), the base
screen's hooks, and "run this program" as a message the app handles."""

from __future__ import annotations

from pathlib import Path

from screen_support import wait_for

from scara_tui.tui.app import SCREEN_CLASSES, ScaraApp
from scara_tui.tui.messages import RunProgram
from scara_tui.tui.screens.base import ScaraScreen
from scara_tui.tui.session import Session
from scara_tui.tui.widgets.listing import ProgramListing
from scara_tui.workspace.folder import Workspace


def make_app(folder: Path) -> ScaraApp:
    (folder / "demo.prg").write_text("HOME\n", encoding="utf-8")
    (folder / "other.prg").write_text("GO XY(300, 100, 150, 0)\nHOME\n", encoding="utf-8")
    return ScaraApp(Session(Workspace(folder)))


def test_every_mode_screen_is_a_scara_screen():
    assert set(SCREEN_CLASSES) == {"menu", "view", "teach", "program", "evaluate", "files", "edit"}
    assert all(issubclass(cls, ScaraScreen) for cls in SCREEN_CLASSES.values())


async def test_the_session_is_typed_and_shared(tmp_path):
    app = make_app(tmp_path)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        assert app.screen.session is app.session


async def test_ascii_mode_is_reactive_and_every_screen_follows(tmp_path):
    app = make_app(tmp_path)
    async with app.run_test(size=(80, 24)) as pilot:
        for key in ("f2", "f3", "f4", "f5"):        # mount VIEW, TEACH, PROGRAM, EVALUATE
            await pilot.press(key)
            await pilot.pause()
        await pilot.press("ctrl+t")
        await pilot.pause()
        assert app.ascii_mode and app.session.ascii_mode
        screens = {type(s).__name__: s for s in app.scara_screens()}
        program = screens["ProgramScreen"]
        assert program.query_one(ProgramListing).ascii_mode      # not shown, yet redrawn
        assert screens["TeachScreen"].query_one("#teach-view").ascii_mode
        assert screens["ViewScreen"].query_one("#view-main").ascii_mode
        await pilot.press("ctrl+t")
        await pilot.pause()
        assert not app.ascii_mode and not app.session.ascii_mode
        assert not program.query_one(ProgramListing).ascii_mode


async def test_the_current_program_is_reactive(tmp_path):
    app = make_app(tmp_path)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("f4")
        await pilot.pause()
        program = app.screen
        listing = program.query_one(ProgramListing)
        assert listing.border_title == "demo.prg"
        await pilot.press("f1")
        await pilot.pause()
        app.set_program(tmp_path / "other.prg")     # PROGRAM is not shown, yet follows
        assert app.session.program == tmp_path / "other.prg"
        assert "other.prg" in app.sub_title
        assert listing.border_title == "other.prg"
        assert "other.prg" in str(app.screen.query_one("#menu-info").render())


async def test_run_program_is_a_request_the_app_handles(tmp_path):
    app = make_app(tmp_path)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("f6")
        await pilot.pause()
        app.screen.post_message(RunProgram(tmp_path / "other.prg"))    # bubbles to the app
        await wait_for(pilot, lambda: len(app.session.runs) == 1, "the requested run")
        assert app.current_mode == "program"
        assert app.session.program == tmp_path / "other.prg"
        assert app.session.runs[0].program == tmp_path / "other.prg"


async def test_base_screen_hooks_default_to_nothing(tmp_path):
    app = make_app(tmp_path)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        menu = app.screen
        assert isinstance(menu, ScaraScreen)
        assert menu.unsaved_changes() == [] and list(menu.palette_commands()) == []
        assert app.unsaved_changes() == []

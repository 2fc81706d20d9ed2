"""PROGRAM runs programs only: a points file opened in EDIT, then F4 and r, is refused with a
clear message instead of filling the log with parse errors."""

from __future__ import annotations

from screen_support import make_app, make_workspace, open_mode, wait_for

from scara_tui.tui.widgets.log_pane import LogPane


async def test_a_points_file_opened_in_edit_is_not_run(tmp_path):
    folder = make_workspace(tmp_path / "ws")
    app = make_app(folder)
    async with app.run_test(size=(80, 24)) as pilot:
        await open_mode(app, pilot, "f7", "EditorScreen")
        app.screen.open_file(folder / "points.yaml")
        await pilot.pause()
        assert app.session.program == folder / "points.yaml"
        screen = await open_mode(app, pilot, "f4", "ProgramScreen")
        runs_before = len(app.session.runs)
        await pilot.press("r")
        await pilot.pause()
        await app.workers.wait_for_complete()
        await pilot.pause()
        assert not screen.running and len(app.session.runs) == runs_before
        errors = screen.query_one(LogPane).texts("error")
        assert len(errors) == 1, errors                                  # one refusal, no parse errors
        assert "points.yaml is not a program" in errors[0] and ".prg" in errors[0]
        notes = [n.message for n in app._notifications]               # noqa: SLF001
        assert any("points.yaml is not a program" in n for n in notes)


async def test_a_program_still_runs_after_the_refusal(tmp_path):
    folder = make_workspace(tmp_path / "ws")
    app = make_app(folder)
    async with app.run_test(size=(80, 24)) as pilot:
        app.set_program(folder / "points.yaml")
        await open_mode(app, pilot, "f4", "ProgramScreen")
        await pilot.press("r")
        await pilot.pause()
        assert not app.session.runs
        app.set_program(folder / "demo.prg")
        await pilot.press("r")
        await wait_for(pilot, lambda: len(app.session.runs) == 1 and not app.screen.running, "the run")
        assert app.session.runs[0].program == folder / "demo.prg"
        await app.workers.wait_for_complete()

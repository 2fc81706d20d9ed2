"""The screens' messages (scara_tui/tui/messages.py): progress coalescing, and workers that
never touch the DOM from their thread."""

from __future__ import annotations

import dataclasses
import threading
from pathlib import Path

from screen_support import wait_for
from textual.app import App, ComposeResult
from textual.dom import DOMNode
from textual.widget import Widget

from scara_tui.engine.control import ControllerConfig
from scara_tui.language.points import Point, save_points
from scara_tui.tui import messages
from scara_tui.tui.app import ScaraApp
from scara_tui.tui.messages import RunCancelled, RunFinished, RunProgram, RunProgress
from scara_tui.tui.session import Session
from scara_tui.workspace.folder import Workspace


def make_app(folder: Path) -> ScaraApp:
    (folder / "demo.prg").write_text("SPEED 60\nGO P1\nMOVE P2\nHOME\n", encoding="utf-8")
    save_points(folder / "points.yaml", {"P1": Point(350.0, 0.0, 150.0, 0.0, "right"),
                                         "P2": Point(300.0, 200.0, 150.0, 45.0, "right")})
    return ScaraApp(Session(Workspace(folder)))


def test_every_message_is_a_dataclass_named_for_its_handler():
    names = [name for name in messages.__all__]
    assert names == sorted(names)
    for name in names:
        cls = getattr(messages, name)
        assert dataclasses.is_dataclass(cls), name
        assert cls.handler_name == "on_" + "".join(
            f"_{c.lower()}" if c.isupper() else c for c in name).lstrip("_")
    assert RunProgram.bubble, "a request must bubble from the screen to the app"
    assert not RunProgress.bubble and not RunFinished.bubble, "a worker's result stays on its screen"


def test_a_newer_progress_of_the_same_run_replaces_an_older_one():
    old = RunProgress(3, 0.2)
    assert old.can_replace(RunProgress(3, 0.3))
    assert not old.can_replace(RunProgress(4, 0.3)), "another run's progress is kept"
    assert not old.can_replace(RunCancelled(3)), "only a progress replaces a progress"


class _Progress(Widget):
    def __init__(self) -> None:
        super().__init__()
        self.seen: list[float] = []

    def on_run_progress(self, message: RunProgress) -> None:
        self.seen.append(message.fraction)


class _ProgressApp(App):
    def compose(self) -> ComposeResult:
        yield _Progress()


async def test_queued_progress_is_coalesced_to_the_latest():
    app = _ProgressApp()
    async with app.run_test() as pilot:
        widget = app.query_one(_Progress)
        for step in range(1, 101):          # all queued before the widget handles one
            widget.post_message(RunProgress(1, step / 100))
        widget.post_message(RunProgress(2, 0.5))
        await pilot.pause()
        assert widget.seen == [1.0, 0.5]


async def test_progress_posted_from_a_thread_reaches_the_screen(tmp_path):
    app = _ProgressApp()
    async with app.run_test() as pilot:
        widget = app.query_one(_Progress)
        thread = threading.Thread(target=lambda: [widget.post_message(RunProgress(1, f / 10))
                                                  for f in range(1, 11)])
        thread.start()
        thread.join()
        await wait_for(pilot, lambda: widget.seen and widget.seen[-1] == 1.0, "the last progress")
        assert widget.seen == sorted(widget.seen)


async def test_workers_never_query_the_dom_from_their_thread(tmp_path, monkeypatch):
    """PROGRAM's run and command, EDIT's check and EVALUATE's comparison run in threads: every
    DOM query happens on the app's thread."""
    main = threading.main_thread()
    off_thread: list[str] = []
    real_query_one, real_query = DOMNode.query_one, DOMNode.query

    def query_one(self, *args, **kwargs):
        if threading.current_thread() is not main:
            off_thread.append(f"query_one{args} in {threading.current_thread().name}")
        return real_query_one(self, *args, **kwargs)

    def query(self, *args, **kwargs):
        if threading.current_thread() is not main:
            off_thread.append(f"query{args} in {threading.current_thread().name}")
        return real_query(self, *args, **kwargs)

    monkeypatch.setattr(DOMNode, "query_one", query_one)
    monkeypatch.setattr(DOMNode, "query", query)
    app = make_app(tmp_path)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("f4")
        await wait_for(pilot, lambda: type(app.screen).__name__ == "ProgramScreen", "PROGRAM")
        program = app.screen
        await pilot.press("r")
        await wait_for(pilot, lambda: len(app.session.runs) == 1 and not program.running, "the run")
        await pilot.press("colon", *"GO P1", "enter")
        await wait_for(pilot, lambda: len(app.session.runs) == 2 and not program.running, "the command")

        await pilot.press("f5")
        await wait_for(pilot, lambda: type(app.screen).__name__ == "EvaluateScreen", "EVALUATE")
        evaluate = app.screen
        evaluate.run_index = 0
        evaluate.compare_with_controller(dataclasses.replace(ControllerConfig(), payload_known=False))
        await wait_for(pilot, lambda: len(app.session.runs) == 3 and not evaluate.running,
                       "the comparison run")
        assert evaluate.compare_index == 2

        await pilot.press("f7")
        await wait_for(pilot, lambda: type(app.screen).__name__ == "EditorScreen", "EDIT")
        editor = app.screen
        await pilot.press("f8")
        await wait_for(pilot, lambda: editor.checked_text is not None and not editor.checking, "the check")
    assert off_thread == [], off_thread[:5]

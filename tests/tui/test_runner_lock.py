"""PROGRAM's Runner is used from two threads (the run/command worker and the UI's Tab
completion): its interpreter is only ever used under ``Runner.lock``, and completion during a
run's simulation answers at once (the lock is not held while simulating)."""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np
from screen_support import wait_for

from scara_tui.engine.control import ControllerConfig
from scara_tui.language.points import Point, save_points
from scara_tui.runs import runner as program_run
from scara_tui.tui.app import ScaraApp
from scara_tui.tui.session import Session
from scara_tui.tui.widgets.command_line import CommandLine
from scara_tui.workspace.folder import Workspace

POINTS = {"P1": Point(350.0, 0.0, 150.0, 0.0, "right"), "P2": Point(300.0, 200.0, 150.0, 45.0, "right")}
#: Bounded pumps of the app while waiting on a state (never on the clock).


def make_workspace(folder: Path) -> Workspace:
    (folder / "demo.prg").write_text("SPEED 60\nGO P1\nMOVE P2\nHOME\n", encoding="utf-8")
    save_points(folder / "points.yaml", POINTS)
    return Workspace(folder)


class TrackingLock:
    """A re-entrant lock that knows which thread holds it."""

    def __init__(self) -> None:
        self._lock = threading.RLock()
        self.owner: int | None = None
        self.depth = 0

    def __enter__(self) -> TrackingLock:
        self._lock.acquire()
        self.owner = threading.get_ident()
        self.depth += 1
        return self

    def __exit__(self, *exc: object) -> None:
        self.depth -= 1
        if self.depth == 0:
            self.owner = None
        self._lock.release()


class Watched:
    """Stands in for the interpreter: every attribute use is checked to hold ``lock``."""

    def __init__(self, target: object, lock: TrackingLock, misuse: list[str]) -> None:
        object.__setattr__(self, "_target", target)
        object.__setattr__(self, "_lock", lock)
        object.__setattr__(self, "_misuse", misuse)

    def _check(self, name: str) -> None:
        lock = object.__getattribute__(self, "_lock")
        if lock.owner != threading.get_ident():
            object.__getattribute__(self, "_misuse").append(f"{name} in {threading.current_thread().name}")

    def __getattr__(self, name: str) -> object:
        self._check(name)
        return getattr(object.__getattribute__(self, "_target"), name)

    def __setattr__(self, name: str, value: object) -> None:
        self._check(name)
        setattr(object.__getattribute__(self, "_target"), name, value)


def watched_runner(folder: Path) -> tuple[program_run.Runner, list[str]]:
    runner = program_run.Runner(make_workspace(folder))
    misuse: list[str] = []
    lock = TrackingLock()
    runner.lock = lock  # type: ignore[assignment]
    runner.interpreter = Watched(runner.interpreter, lock, misuse)  # type: ignore[assignment]
    return runner, misuse


def test_every_use_of_the_interpreter_holds_the_lock(tmp_path):
    runner, misuse = watched_runner(tmp_path)
    q0 = runner.workspace.robot.home()
    runner.run_program(tmp_path / "demo.prg", q0, ControllerConfig())
    runner.execute("SPEED 20", q0, ControllerConfig())
    runner.execute("P9 = P1", q0, ControllerConfig())
    assert "P9" in runner.completion_words("GO ")
    assert runner.point_names()[:2] == ["P1", "P2"]
    assert runner.settings["SPEED"] == 20.0
    save_points(tmp_path / "points.yaml", {**POINTS, "P3": POINTS["P1"]})
    runner.refresh_points()
    assert misuse == [], f"the interpreter was used without Runner.lock: {misuse[:5]}"


def test_a_worker_and_the_ui_thread_never_use_the_interpreter_at_once(tmp_path):
    runner, misuse = watched_runner(tmp_path)
    q0 = runner.workspace.robot.home()
    errors: list[BaseException] = []
    done = threading.Event()

    def worker() -> None:                    # what PROGRAM's command worker does, many times
        try:
            for index in range(30):
                runner.execute(f"SPEED {10 + index % 50}", q0, ControllerConfig())
                runner.execute(f"V{index} = {index}", q0, ControllerConfig())
        except BaseException as exc:  # noqa: BLE001 - reported by the test
            errors.append(exc)
        finally:
            done.set()

    thread = threading.Thread(target=worker, name="worker")
    thread.start()
    answers = 0
    while not done.is_set() or answers == 0:   # what Tab completion does on the UI thread
        runner.completion_words("")
        runner.completion_words("GO ")
        answers += 1
    thread.join()
    assert not errors, errors
    assert misuse == [], f"the interpreter was used without Runner.lock: {misuse[:5]}"
    assert "V29" in runner.completion_words("GO ")


async def test_tab_completes_point_names_while_a_run_simulates(tmp_path, monkeypatch):
    """During a run (planned, now simulating in the worker) Tab still completes at once."""
    simulating = threading.Event()
    release = threading.Event()
    real = program_run.simulate_plan

    def gated(plan, controller, **kwargs):
        simulating.set()
        release.wait(60)
        return real(plan, controller, **kwargs)

    monkeypatch.setattr(program_run, "simulate_plan", gated)
    app = ScaraApp(Session(make_workspace(tmp_path)))
    try:
        async with app.run_test(size=(80, 24)) as pilot:
            await pilot.press("f4")
            await pilot.pause()
            screen = app.screen
            assert type(screen).__name__ == "ProgramScreen"
            await pilot.press("r")
            await wait_for(pilot, simulating.is_set, "the run to simulate")
            assert screen.running
            await pilot.press("colon", *"GO P", "tab")
            command_line = screen.query_one(CommandLine)
            assert command_line.value == "GO P"               # two points: a hint, no choice
            hint = str(screen.query_one("#program-hint").render())
            assert "P1" in hint and "P2" in hint, hint
            await pilot.press("1")
            assert command_line.value == "GO P1"
            release.set()
            await app.workers.wait_for_complete()
            await wait_for(pilot, lambda: not screen.running, "the run to finish")
            assert len(app.session.runs) == 1
            assert np.allclose(app.session.q, app.session.robot.home())
    finally:
        release.set()

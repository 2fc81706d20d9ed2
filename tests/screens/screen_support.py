"""Shared helpers for the screen tests (not a test module)."""

from __future__ import annotations

from contextlib import asynccontextmanager
from pathlib import Path

from scara_tui.tui.app import ScaraApp
from scara_tui.tui.screens.teach import TeachScreen
from scara_tui.tui.session import Session
from scara_tui.tui.widgets.command_line import CommandLine
from scara_tui.workspace.folder import Workspace

DEMO_PROGRAM = """' pick and place
SPEED 50
MOVE P1
GO XY(300, 100, 150, 0)
HOME
"""

POINTS = """format: scara-points/1
points:
  P1: {x: 350.0, y: 0.0, z: 200.0, roll: 0.0, hand: right}
"""


def make_workspace(folder: Path, program: str = DEMO_PROGRAM) -> Path:
    """A small workspace: demo.prg, other.prg, points.yaml and a results folder."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "demo.prg").write_text(program, encoding="utf-8")
    (folder / "other.prg").write_text("HOME\n", encoding="utf-8")
    (folder / "points.yaml").write_text(POINTS, encoding="utf-8")
    (folder / "results").mkdir(exist_ok=True)
    (folder / "results" / "run1.csv").write_text("t_s,x_mm\n0,1\n", encoding="utf-8")
    return folder


def make_app(folder: Path) -> ScaraApp:
    return ScaraApp(Session(Workspace(folder)))


def screen_text(app) -> str:
    """Everything the app's current screen shows, as plain text lines."""
    strips = app.screen._compositor.render_strips()  # noqa: SLF001
    return "\n".join(strip.text for strip in strips)


#: How many times :func:`wait_for` pumps the app before giving up. Each pump is one
#: ``pilot.pause()`` (all pending messages handled, then at least one 20 ms idle slice), so
#: the bound is generous (>= 30 s when idle, longer on a busy machine) and counts work done,
#: not seconds on the clock: a loaded machine makes each pump slower, never the test fail.
MAX_PUMPS = 1500


async def wait_for(pilot, predicate, what: str = "the condition", max_pumps: int = MAX_PUMPS) -> None:
    """Pump the app (``pilot.pause()``) until ``predicate()`` holds; fail saying ``what`` if it
    still does not after ``max_pumps`` pumps."""
    for _ in range(max_pumps):
        if predicate():
            return
        await pilot.pause()
    if not predicate():
        raise AssertionError(f"waited {max_pumps} pumps of the app for {what}")


async def wait_until(pilot, predicate, max_pumps: int = MAX_PUMPS) -> bool:
    """Like :func:`wait_for`, but returns whether ``predicate()`` came true (for ``assert``)."""
    for _ in range(max_pumps):
        if predicate():
            return True
        await pilot.pause()
    return bool(predicate())


async def open_mode(app, pilot, key: str, name: str):
    """Press ``key`` and wait until the screen whose class is called ``name`` shows; returns it."""
    await pilot.pause()
    await pilot.press(key)
    await wait_for(pilot, lambda: type(app.screen).__name__ == name, name)
    await pilot.pause()
    return app.screen


async def open_teach(app, pilot) -> TeachScreen:
    """F3, then wait for TEACH; returns the screen."""
    await pilot.pause()
    await pilot.press("f3")
    await wait_for(pilot, lambda: isinstance(app.screen, TeachScreen), "TEACH")
    return app.screen


@asynccontextmanager
async def teach_with_p1(folder: Path, size: tuple[int, int] = (80, 24)):
    """An app on ``folder`` with TEACH open and the pose recorded as P1 (p, Enter);
    yields ``(app, pilot, screen)``."""
    app = make_app(folder)
    async with app.run_test(size=size) as pilot:
        screen = await open_teach(app, pilot)
        await pilot.press("p", "enter")
        await pilot.pause()
        yield app, pilot, screen


async def type_at_command_line(pilot, text: str) -> None:
    """Type ``text`` and Enter at the screen's command line (``:`` first unless it has focus),
    then wait for the workers it started."""
    command = pilot.app.screen.query_one(CommandLine)
    if not command.has_focus:
        await pilot.press("colon")
    await pilot.press(*list(text), "enter")
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()


class ManualClock:
    """A wall clock that moves only when told: pass it where code takes a ``clock``.

    ``clock()`` is the time now (s); ``clock.advance(seconds)`` moves it on.
    """

    def __init__(self, start: float = 1000.0) -> None:
        self.now = float(start)

    def __call__(self) -> float:
        return self.now

    def advance(self, seconds: float) -> float:
        self.now += float(seconds)
        return self.now


def drive_playback_clock(screen, clock, monkeypatch) -> None:
    """Make the PROGRAM screen's animation run on ``clock`` (a :class:`ManualClock`): the
    playback moves only when the test advances it, however busy the machine is.

    The screen hands its ``clock`` attribute to every Playback it makes; a screen without
    one still reads ``time.monotonic()`` in its own module, which is then replaced there
    (only there: Textual's timers keep the real clock).
    """
    if hasattr(screen, "clock"):
        screen.clock = clock
        return
    import types

    from scara_tui.tui.screens import program

    monkeypatch.setattr(program, "time", types.SimpleNamespace(monotonic=clock))

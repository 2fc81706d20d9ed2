"""DISPLAY does what docs/language.md says: in a program, playback pauses at each marker (space
plays on); typed at the command line it replays the motion so far, every time, and never logs
the one-line "DISPLAY before any motion has nothing to show"."""

from __future__ import annotations

from contextlib import asynccontextmanager

import numpy as np
from hypothesis import example, given
from hypothesis import strategies as st
from screen_support import (
    DEMO_PROGRAM,
    ManualClock,
    make_app,
    make_workspace,
    open_mode,
    type_at_command_line,
    wait_for,
)

from scara_tui.runs.playback import Marker, Playback
from scara_tui.tui.widgets.log_pane import LogPane

PROGRAM = """SPEED 80
GO P1
DISPLAY
GO XY(300, 100, 150, 0)
DISPLAY
HOME
"""


@given(times=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=6, unique=True),
       steps=st.lists(st.floats(0.001, 0.25), min_size=1, max_size=200),
       print_at=st.sampled_from([0.0, 0.5, 1.0]))
@example(times=[0.0], steps=[0.25], print_at=0.0)          # a PRINT with a DISPLAY at the start
def test_playback_stops_at_each_display_once_and_reports_every_marker_once(times, steps, print_at):
    markers = [Marker(t, "display", f"d{k}") for k, t in enumerate(times)] + [Marker(print_at, "print", "p")]
    pb = Playback(np.linspace(0.0, 1.0, 1001), markers=markers, stop_at=("display",))
    seen: list[Marker] = []
    stops: list[float] = []
    pb.play()
    for wall in steps * 20:
        if not pb.playing:
            if pb.at_end:
                break
            stops.append(pb.time)
            assert pb.stopped_at is not None and pb.stopped_at.time == pb.time
            pb.play()
        seen.extend(pb.tick(wall))
    else:
        return                                      # did not reach the end: nothing to conclude
    assert sorted(m.text for m in seen) == sorted(m.text for m in markers)     # each once
    expected = sorted(t for t in times if t < 1.0)
    assert stops == expected                        # paused at every DISPLAY (the end stops anyway)


def test_without_stop_kinds_playback_does_not_pause():
    pb = Playback(np.linspace(0.0, 1.0, 101), markers=[Marker(0.3, "display", "d")])
    pb.play()
    assert [m.text for m in pb.tick(0.25) + pb.tick(0.25)] == ["d"] and pb.playing


@asynccontextmanager
async def program_on_a_manual_clock(tmp_path, program: str = DEMO_PROGRAM):
    """An app on a new workspace with ``program``, PROGRAM open, its playback on a
    :class:`ManualClock`; yields ``(app, pilot, screen, clock)``."""
    app = make_app(make_workspace(tmp_path / "ws", program))
    clock = ManualClock()
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_mode(app, pilot, "f4", "ProgramScreen")
        screen.clock = clock
        yield app, pilot, screen, clock


async def test_a_program_pauses_at_each_display_and_space_plays_on(tmp_path):
    async with program_on_a_manual_clock(tmp_path, PROGRAM) as (_, pilot, screen, clock):
        await pilot.press("r")
        await wait_for(pilot, lambda: screen.playback is not None and not screen.running, "the run")
        pb = screen.playback
        marks = [m.time for m in pb.markers if m.kind == "display"]
        assert len(marks) == 2 and pb.start < marks[0] < marks[1] < pb.end
        for when in marks:
            while pb.playing:
                clock.advance(0.2)
                await pilot.pause()
            assert pb.time == when and pb.stopped_at is not None          # stopped at the marker
            assert "DISPLAY line" in str(screen.query_one("#program-status").render())
            await pilot.press("space")
            assert pb.playing
        while pb.playing:
            clock.advance(0.2)
            await pilot.pause()
        assert pb.at_end
        displays = screen.query_one(LogPane).texts("display")
        assert len(displays) == 2


async def test_display_on_the_command_line_replays_every_time_without_the_bogus_warning(tmp_path):
    async with program_on_a_manual_clock(tmp_path) as (_, pilot, screen, _):
        log = screen.query_one(LogPane)
        await type_at_command_line(pilot, "DISPLAY")
        assert not any("before any motion" in t for t in log.texts())
        assert any("nothing has moved yet" in t for t in log.texts("info"))
        await type_at_command_line(pilot, "GO P1")
        await wait_for(pilot, lambda: screen.playback is not None, "the motion")
        pb = screen.playback
        for _ in range(3):                                              # every time
            pb.to_end()
            await type_at_command_line(pilot, "DISPLAY")
            assert screen.playback is pb and pb.playing and pb.time == pb.start
        assert not any("before any motion" in t for t in log.texts())
        assert sum("the motion so far" in t for t in log.texts("info")) == 3


async def test_display_replays_the_sessions_last_run_when_this_screen_has_shown_none(tmp_path):
    folder = make_workspace(tmp_path / "ws")
    app = make_app(folder)
    async with app.run_test(size=(80, 24)) as pilot:
        await open_mode(app, pilot, "f4", "ProgramScreen")
        await pilot.press("r")
        await wait_for(pilot, lambda: len(app.session.runs) == 1 and not app.screen.running, "the run")
        await app.workers.wait_for_complete()
    again = make_app(folder)                                            # restarted: runs restored
    async with again.run_test(size=(80, 24)) as pilot:
        await wait_for(pilot, lambda: len(again.session.runs) == 1, "the restored run")
        await open_mode(again, pilot, "f4", "ProgramScreen")
        screen = again.screen
        assert screen.playback is None
        await type_at_command_line(pilot, "DISPLAY")
        assert screen.playback is not None and screen.playback.playing
        assert screen.playback.duration == again.session.runs[-1].result.t[-1] - again.session.runs[-1].result.t[0]

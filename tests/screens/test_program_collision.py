"""PROGRAM at 80x24 with a program that collides in the bundled cell: the run stops before it is
simulated, the timeline marks the contact, the stage shows the robot at the contact with the
two bodies highlighted; a clear program afterwards clears both."""

from __future__ import annotations

import dataclasses
import shutil

import numpy as np
from screen_support import wait_for

from scara_tui.graphics import Layer
from scara_tui.tui.app import ScaraApp
from scara_tui.tui.session import Session
from scara_tui.tui.widgets.listing import ProgramListing
from scara_tui.tui.widgets.program_stage import ProgramStage
from scara_tui.tui.widgets.timeline import CONTACT_MARKS, Timeline
from scara_tui.workspace.folder import Workspace, demo_folder

COLLIDES = """SPEED 80
BESIDE = PICK + XY(0, -110, -38, 0)
GO BESIDE
GO PICK
HOME
"""
CLEAR = """SPEED 80
BESIDE = PICK + XY(0, -110, -38, 0)
GO BESIDE
JUMP PICK LIMZ AUTO
HOME
"""


def _app(tmp_path, ascii_mode=False) -> ScaraApp:
    folder = tmp_path / "ws"
    folder.mkdir()
    shutil.copy(demo_folder() / "points.yaml", folder / "points.yaml")
    (folder / "demo.prg").write_text(COLLIDES, encoding="utf-8")
    (folder / "clear.prg").write_text(CLEAR, encoding="utf-8")
    return ScaraApp(Session(Workspace(folder), ascii_mode=ascii_mode))


async def _run(pilot, screen) -> None:
    await pilot.press("r")
    await pilot.app.workers.wait_for_complete()
    await wait_for(pilot, lambda: not screen.running, "the run to end")


async def test_a_colliding_program_marks_the_contact_and_highlights_the_bodies(tmp_path):
    app = _app(tmp_path)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("f4")
        await wait_for(pilot, lambda: type(app.screen).__name__ == "ProgramScreen", "PROGRAM")
        screen = app.screen
        await _run(pilot, screen)
        assert not app.session.runs                                  # stopped before simulating
        timeline = screen.query_one(Timeline)
        assert timeline.contacts and all(0.0 < c < 1.0 for c in timeline.contacts)
        assert timeline.fraction == timeline.contacts[0]
        assert CONTACT_MARKS[0] in timeline.render().plain
        stage = screen.query_one(ProgramStage)
        assert stage.view.scene.highlight == {"tool", "feeder"}
        assert Layer.HIGHLIGHT in stage.view.frame.layers
        # the robot is shown where the contact is deepest: its tool is inside the feeder's cylinder
        tool = app.session.robot.fk(stage.q)[:3]
        assert np.hypot(tool[0] - 0.35, tool[1] - 0.30) < 0.06 + 0.02 and tool[2] < 0.16
        assert screen.query_one(ProgramListing).current == 4          # GO PICK
        # the fix (JUMP ... LIMZ AUTO) clears: a run to play, no contact marks, no highlight
        app.session.program = app.session.workspace.folder / "clear.prg"
        await _run(pilot, screen)
        assert len(app.session.runs) == 1 and screen.playback is not None
        assert timeline.contacts == ()
        await pilot.press("space")
        for _ in range(5):
            await pilot.press("right")
            assert stage.view.scene.highlight == frozenset()


async def test_the_contact_is_told_apart_in_ascii(tmp_path):
    app = _app(tmp_path, ascii_mode=True)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("f4")
        await wait_for(pilot, lambda: type(app.screen).__name__ == "ProgramScreen", "PROGRAM")
        screen = app.screen
        await _run(pilot, screen)
        assert CONTACT_MARKS[1] in screen.query_one(Timeline).render().plain
        frame = screen.query_one(ProgramStage).view.frame
        highlighted = frame.layers == Layer.HIGHLIGHT
        assert highlighted.any() and set(frame.codes[highlighted].tolist()) == {ord("#")}


async def test_playback_highlights_the_bodies_while_a_simulated_contact_lasts(tmp_path):
    from test_collision_views import PROGRAM, plate_across

    from scara_tui.runs.clearance import RunClearance, check_plan, check_simulated, collision_world

    app = _app(tmp_path)
    (app.session.workspace.folder / "moves.prg").write_text(PROGRAM, encoding="utf-8")
    app.session.program = app.session.workspace.folder / "moves.prg"
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("f4")
        await wait_for(pilot, lambda: type(app.screen).__name__ == "ProgramScreen", "PROGRAM")
        screen = app.screen
        await _run(pilot, screen)
        outcome = screen.outcome
        assert outcome is not None and not outcome.clearance.simulated.contacts
        # the same run checked in a cell with a plate across its path: a contact of the arm
        cell, when = plate_across(outcome)
        world = collision_world(outcome.plan.robot, cell)
        clearance = RunClearance(cell.name, cell.margin, check_plan(outcome.plan, world, cell),
                                 check_simulated(outcome.result, outcome.plan, world, cell))
        screen.show_record(dataclasses.replace(app.session.runs[-1], clearance=clearance), play=False)
        timeline = screen.query_one(Timeline)
        assert timeline.contacts and CONTACT_MARKS[0] in timeline.render().plain
        stage = screen.query_one(ProgramStage)
        screen.seek(0.0)
        assert stage.view.scene.highlight == frozenset()
        screen.seek(when)
        assert "plate" in stage.view.scene.highlight and "tool" in stage.view.scene.highlight
        await pilot.pause()
        assert Layer.HIGHLIGHT in stage.view.frame.layers
        screen.seek(float(outcome.result.t[-1]))
        assert stage.view.scene.highlight == frozenset()

"""TEACH at 80x24 against the bundled cell: a jog down from pick stops on the feeder and says so,
the touching bodies are highlighted and the readout shows the clearance; recording inside a
body is refused with the reason."""

from __future__ import annotations

import numpy as np
from screen_support import make_app, wait_for

from scara_tui.language.points import load_points
from scara_tui.teaching import q_for_point
from scara_tui.tui.screens.dialogs import PromptScreen
from scara_tui.tui.screens.teach import TeachScreen
from scara_tui.tui.widgets.readout import PoseReadout
from scara_tui.tui.widgets.view3d import WireframeView
from scara_tui.workspace.folder import demo_folder


async def _teach_at(app, pilot, q) -> TeachScreen:
    await pilot.press("f3")
    await wait_for(pilot, lambda: isinstance(app.screen, TeachScreen), "TEACH")
    screen = app.screen
    app.session.set_q(q)
    screen.refresh_robot()
    await pilot.pause()
    return screen


def _message(screen: TeachScreen) -> str:
    return str(screen.query_one("#teach-message").render())


def _highlight(screen: TeachScreen) -> frozenset[str]:
    return screen.query_one("#teach-view", WireframeView).scene.highlight


async def test_jog_down_from_pick_stops_on_the_feeder_and_highlights_it(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        robot = app.session.robot
        pick = q_for_point(robot, load_points(demo_folder() / "points.yaml")["pick"], robot.home())
        screen = await _teach_at(app, pilot, pick)
        assert _highlight(screen) == frozenset()
        assert "tool-feeder" in screen.query_one(PoseReadout).render().plain     # 18 mm above it
        await pilot.press("m", "5", "d")                          # world mode, 50 mm, Z−
        await wait_for(pilot, lambda: "feeder" in _message(screen), "the contact message")
        assert "Z− stopped after 18.0 mm: tool touches feeder" in _message(screen)
        assert abs(robot.fk(app.session.q)[2] - 0.16) < 1e-6                  # the feeder's top
        assert _highlight(screen) == {"tool", "feeder"}
        readout = screen.query_one(PoseReadout).render().plain
        assert "clear" in readout and "0.0 mm tool-feeder" in readout
        await pilot.press("d")
        await wait_for(pilot, lambda: "cannot move" in _message(screen), "the refusal to go on")
        # touching is not inside: the pose may be recorded
        await pilot.press("p")
        await wait_for(pilot, lambda: isinstance(app.screen, PromptScreen), "the name prompt")
        await pilot.press("escape")
        await pilot.press("e")                                    # Z+ 50 mm: clear again
        await wait_for(pilot, lambda: not _highlight(screen), "the highlight to go")


async def test_recording_inside_the_feeder_is_refused_with_the_reason(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        robot = app.session.robot
        inside = robot.ik(np.array([0.35, 0.30, 0.13, 0.0]), "right", robot.home())   # 30 mm into the feeder
        screen = await _teach_at(app, pilot, inside)
        assert "INSIDE" in screen.query_one(PoseReadout).render().plain
        assert _highlight(screen) == {"tool", "feeder"}
        await pilot.press("p")
        await wait_for(pilot, lambda: "not recorded" in _message(screen), "the refusal")
        assert not isinstance(app.screen, PromptScreen)
        assert "tool is 30.0 mm inside feeder" in _message(screen)
        assert not screen.points.book.modified

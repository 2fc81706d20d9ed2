"""VIEW at 80x24: the robot's pose inside a workcell object highlights both bodies (``#`` in
ASCII) and says so; a clear pose highlights nothing."""

from __future__ import annotations

import numpy as np
import pytest
from screen_support import make_app, wait_for

from scara_tui.graphics import Layer
from scara_tui.tui.screens.view import ViewScreen
from scara_tui.tui.widgets.view3d import WireframeView


@pytest.mark.parametrize("ascii_mode", [False, True])
async def test_a_pose_inside_the_feeder_is_highlighted_in_view(workspace, ascii_mode):
    app = make_app(workspace)
    app.session.ascii_mode = ascii_mode
    async with app.run_test(size=(80, 24)) as pilot:
        robot = app.session.robot
        app.session.set_q(robot.ik(np.array([0.35, 0.30, 0.13, 0.0]), "right", robot.home()))   # 30 mm in
        await pilot.press("f2")
        await wait_for(pilot, lambda: isinstance(app.screen, ViewScreen), "VIEW")
        view = app.screen.query_one("#view-main", WireframeView)
        await wait_for(pilot, lambda: view.frame is not None, "the first frame")
        assert view.scene.highlight == {"tool", "feeder"}
        assert "tool is 30.0 mm inside feeder" in str(app.screen.query_one("#view-message").render())
        highlighted = view.frame.layers == Layer.HIGHLIGHT
        assert highlighted.any()
        if ascii_mode:
            assert set(view.frame.codes[highlighted].tolist()) == {ord("#")}
        # back home (clear): nothing highlighted when VIEW shows it again
        app.session.set_q(robot.home())
        app.screen.refresh_robot()
        assert view.scene.highlight == frozenset()

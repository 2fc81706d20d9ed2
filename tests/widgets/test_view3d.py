"""The WireframeView widget driven by a Pilot: size, keys, mouse, Braille/ASCII, partial redraws."""

from __future__ import annotations

import math

import numpy as np
import pytest
from textual import events
from textual.app import App, ComposeResult

from scara_tui.graphics import Camera, CameraError, Layer, Renderer, fit_camera, preset
from scara_tui.tui.widgets.view3d import WireframeView


class ViewApp(App):
    def __init__(self, **options) -> None:
        super().__init__()
        self.options = options
        self.cameras: list[Camera] = []

    def compose(self) -> ComposeResult:
        yield WireframeView(id="view", **self.options)

    def on_wireframe_view_camera_changed(self, message: WireframeView.CameraChanged) -> None:
        self.cameras.append(message.camera)


async def test_draws_the_scene_at_its_size_and_follows_resizes(robot):
    app = ViewApp(robot=robot)
    async with app.run_test(size=(60, 20)) as pilot:
        await pilot.pause()
        view = app.query_one(WireframeView)
        assert view.frame is not None and view.frame.codes.shape == (20, 60)
        expected = Renderer().render_scene(view.scene, view.camera, 60, 20).text()
        assert view.text() == expected
        await pilot.resize_terminal(90, 30)
        await pilot.pause()
        assert view.frame.codes.shape == (30, 90)
        assert Layer.ROBOT in view.frame.layers


async def test_keys_move_the_camera_and_post_messages(robot):
    app = ViewApp(robot=robot)
    async with app.run_test(size=(60, 20)) as pilot:
        view = app.query_one(WireframeView)
        view.focus()
        start = view.camera
        await pilot.press("right")
        assert view.camera.theta == pytest.approx(start.theta + math.radians(5))
        await pilot.press("up", "up")
        assert view.camera.phi == pytest.approx(start.phi + math.radians(10))
        await pilot.press("plus")
        assert view.camera.D == pytest.approx(start.D * 1.15)
        await pilot.press("pageup")
        assert view.camera.rho == pytest.approx(start.rho * 1.15)
        await pilot.press("2")
        assert view.camera.projection == "orthographic" and view.camera.phi == pytest.approx(math.pi / 2)
        await pilot.press("0")
        assert view.camera == start
        await pilot.pause()
        # the first message is the fit at the first layout, then one per move
        assert len(app.cameras) == 8 and app.cameras[0] == start and app.cameras[-1] == start


async def test_mouse_drag_orbits_and_wheel_zooms(robot):
    app = ViewApp(robot=robot)
    async with app.run_test(size=(60, 20)) as pilot:
        view = app.query_one(WireframeView)
        start = view.camera
        await pilot.mouse_down(WireframeView, offset=(30, 10))
        await pilot.hover(WireframeView, offset=(34, 11))
        await pilot.mouse_up(WireframeView, offset=(34, 11))
        assert view.camera.theta == pytest.approx(start.theta - math.radians(12))
        assert view.camera.phi == pytest.approx(start.phi + math.radians(5))
        d = view.camera.D
        # the Pilot has no wheel helper: send the wheel events the way its clicks are sent
        await pilot._post_mouse_events([events.MouseScrollUp], WireframeView, offset=(30, 10))
        assert view.camera.D == pytest.approx(d * 1.15)
        await pilot._post_mouse_events([events.MouseScrollDown], WireframeView, offset=(30, 10))
        assert view.camera.D == pytest.approx(d)


async def test_ascii_switch_and_programmatic_api(robot):
    app = ViewApp(robot=robot, ascii_mode=True)
    async with app.run_test(size=(60, 20)) as pilot:
        await pilot.pause()
        view = app.query_one(WireframeView)
        assert max(map(ord, view.text())) < 128
        view.set_ascii(False)
        await pilot.pause()
        assert any(0x2800 <= ord(c) <= 0x28FF for c in view.text())
        view.ascii_mode = True
        await pilot.pause()
        assert view.ascii_mode and max(map(ord, view.text())) < 128
        view.set_preset("top")
        view.set_trace(np.array([[0.3, -0.2, 0.2], [0.4, 0.2, 0.2]]), np.array([[0.3, -0.2, 0.2], [0.45, 0.2, 0.2]]))
        view.set_vias([("P7", (0.4, 0.2, 0.2))])
        view.set_highlight("link1")
        view.set_overlays(workspace=True)
        await pilot.pause()
        layers = set(np.unique(view.frame.layers).tolist())
        assert {Layer.TRACE_DESIRED, Layer.TRACE_ACTUAL, Layer.VIA, Layer.HIGHLIGHT, Layer.WORKSPACE} <= layers
        assert "P7" in view.text()
        with pytest.raises(CameraError):
            view.set_camera("top")  # type: ignore[arg-type]


async def test_a_small_motion_refreshes_only_the_changed_cells(robot):
    app = ViewApp(robot=robot)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        view = app.query_one(WireframeView)
        drawn, cells = view.frames_drawn, view.cells_refreshed
        view.set_configuration(robot.home())            # no change: nothing redrawn
        await pilot.pause()
        assert view.frames_drawn == drawn
        before = view.frame
        view.q = robot.home() + np.array([0.0, 0.0, 0.0, 0.6])   # only the tool turns
        await pilot.pause()
        assert view.frames_drawn == drawn + 1
        changed = int(np.count_nonzero((before.codes != view.frame.codes) | (before.layers != view.frame.layers)))
        refreshed = view.cells_refreshed - cells
        assert 0 < changed <= refreshed < 80 * 24 // 10
        # several changes before the next idle make one frame
        view.orbit(0.1)
        view.orbit(0.1)
        view.set_configuration(robot.home())
        await pilot.pause()
        assert view.frames_drawn == drawn + 2


def _extent(frame, layers):
    rows, cols = np.nonzero(np.isin(frame.layers, layers))
    return rows.min(), rows.max(), cols.min(), cols.max()


@pytest.mark.parametrize("size", [(72, 18), (44, 17), (30, 20)])
async def test_the_view_fits_the_workspace_at_its_size(robot, size):
    app = ViewApp(robot=robot)
    async with app.run_test(size=size) as pilot:
        await pilot.pause()
        view = app.query_one(WireframeView)
        cols, rows = size
        drawn = [Layer.ROBOT, Layer.TOOL, Layer.WORKCELL, Layer.GRID, Layer.AXIS_X, Layer.AXIS_Y]
        top, bottom, left, right = _extent(view.frame, drawn)
        # the workspace spans most of the limiting side and stays inside the frame
        assert max((bottom - top + 1) / rows, (right - left + 1) / cols) >= 0.75
        assert top >= 0 and left >= 0 and bottom < rows and right < cols
        assert app.cameras and app.cameras[0] == view.camera


async def test_resizes_refit_until_the_user_zooms_and_presets_always_fit(robot):
    app = ViewApp(robot=robot)
    async with app.run_test(size=(72, 18)) as pilot:
        await pilot.pause()
        view = app.query_one(WireframeView)
        wide = view.camera
        await pilot.resize_terminal(40, 30)
        await pilot.pause()
        tall = view.camera
        assert tall != wide and tall == fit_camera(wide, view.scene.bounds(), Renderer().viewport(40, 30))
        view.focus()
        await pilot.press("plus")
        zoomed = view.camera
        await pilot.resize_terminal(72, 18)
        await pilot.pause()
        assert view.camera == zoomed                     # a zoom the user chose is kept
        await pilot.press("2")
        top = view.camera
        assert top.projection == "orthographic" and top.D != zoomed.D
        await pilot.press("0")                           # reset: the start direction, fitted
        assert view.camera == wide


async def test_fit_false_keeps_the_given_camera(robot):
    given = Camera(rho=1.0, D=1.0)
    app = ViewApp(robot=robot, camera=given, fit=False)
    async with app.run_test(size=(60, 20)) as pilot:
        await pilot.pause()
        view = app.query_one(WireframeView)
        assert view.camera == given and app.cameras == []
        view.focus()
        await pilot.press("right", "0")
        assert view.camera == given


async def test_default_robot_and_no_workcell():
    app = ViewApp(workcell=None, camera=preset("front"))
    async with app.run_test(size=(40, 12)) as pilot:
        await pilot.pause()
        view = app.query_one(WireframeView)
        assert view.scene.workcell is None and Layer.WORKCELL not in view.frame.layers
        assert view.camera.projection == "orthographic"


async def test_focus_restyles_the_cached_lines(robot):
    class FocusApp(ViewApp):
        CSS = "WireframeView:focus { background: darkblue; }"

    app = FocusApp(robot=robot)
    async with app.run_test(size=(40, 12)) as pilot:
        await pilot.pause()
        view = app.query_one(WireframeView)
        view.blur()
        await pilot.pause()
        before = view.render_line(0)
        view.focus()
        await pilot.pause()
        await pilot.pause()
        after = view.render_line(0)
        assert after.text == before.text
        assert [s.style.bgcolor for s in after] != [s.style.bgcolor for s in before]

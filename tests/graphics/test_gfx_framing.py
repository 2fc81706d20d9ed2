"""Framing: fit_camera puts the workspace in the middle of the view, filling its limiting side."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.engine.workcell import load_workcell
from scara_tui.graphics import Camera, Layer, Renderer, Scene, Viewport, fit_camera, preset
from scara_tui.graphics.framing import DEFAULT_FILL, robot_height, workspace_bounds
from scara_tui.graphics.projection import eye_to_screen, to_eye


def _picture(points, cam, vp):
    xy = eye_to_screen(to_eye(points, cam), cam, vp)
    return xy[:, 0].min(), xy[:, 0].max(), xy[:, 1].min(), xy[:, 1].max()


@settings(max_examples=60, deadline=None)
@given(theta=st.floats(-math.pi, math.pi), phi=st.floats(-1.4, math.pi / 2),
       cols=st.integers(8, 240), rows=st.integers(4, 80), ortho=st.booleans(), fill=st.floats(0.3, 1.0))
def test_the_fitted_picture_fills_its_limiting_side_and_is_centred(robot, theta, phi, cols, rows, ortho, fill):
    points = workspace_bounds(robot, load_workcell())
    cam = Camera(theta=theta, phi=phi, projection="orthographic" if ortho else "perspective")
    vp = Viewport.for_cells(cols, rows, "braille")
    fitted = fit_camera(cam, points, vp, fill=fill)
    assert (fitted.theta, fitted.phi, fitted.projection) == (cam.theta, cam.phi, cam.projection)
    x0, x1, y0, y1 = _picture(points, fitted, vp)
    # inside the viewport, centred (to a fraction of a dot), filling `fill` of one side
    assert x0 >= -1e-6 and y0 >= -1e-6 and x1 <= vp.width + 1e-6 and y1 <= vp.height + 1e-6
    assert abs((x0 + x1) / 2 - vp.width / 2) < 0.02 * vp.width + 0.5
    assert abs((y0 + y1) / 2 - vp.height / 2) < 0.02 * vp.height + 0.5
    used = max((x1 - x0) / vp.width, (y1 - y0) / vp.height)
    assert used == pytest.approx(fill, abs=0.04)


def test_bounds_cover_the_reach_circle_the_robot_top_and_the_workcell(robot):
    cell = load_workcell()
    points = workspace_bounds(robot, cell)
    radii = np.hypot(points[:, 0], points[:, 1])
    assert radii.max() >= robot.reach - 1e-12
    assert points[:, 2].max() == pytest.approx(max(robot_height(robot), max(o.top for o in cell.objects)))
    for obj in cell.objects:
        lo, hi = obj.aabb()
        assert np.all(points.min(axis=0) <= lo + 1e-12) and np.all(points.max(axis=0) >= hi - 1e-12)
    assert robot_height(robot) > robot.base_height


@pytest.mark.parametrize("view", ["persp", "top", "front", "side"])
@pytest.mark.parametrize("size", [(72, 18), (44, 17), (120, 30)])
def test_the_robot_workspace_fills_the_frame_of_every_preset(robot, view, size):
    scene = Scene(robot, load_workcell())
    renderer = Renderer()
    cols, rows = size
    cam = fit_camera(preset(view), scene.bounds(), renderer.viewport(cols, rows))
    frame = renderer.render_scene(scene, cam, cols, rows)
    r, c = np.nonzero(frame.layers)
    assert max((np.ptp(r) + 1) / rows, (np.ptp(c) + 1) / cols) >= 0.8
    assert Layer.ROBOT in frame.layers and Layer.TOOL in frame.layers


def test_a_degenerate_input_leaves_the_camera_alone():
    cam = Camera()
    assert fit_camera(cam, np.empty((0, 3)), Viewport.for_cells(40, 10)) == cam
    assert fit_camera(cam, [[np.nan, 0, 0]], Viewport.for_cells(40, 10)) == cam
    assert fit_camera(cam, [[0, 0, 0]], Viewport.for_cells(0, 10)) == cam
    assert DEFAULT_FILL < 1.0

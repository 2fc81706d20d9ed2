"""Every clipping case: near plane, screen rectangle, and extreme cameras end to end."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.graphics import Camera, Geometry, Renderer, Viewport, project_geometry
from scara_tui.graphics.clipping import EDGE, clip_near, clip_rectangle
from scara_tui.graphics.projection import project_segments

NEAR = 0.01


def _seg(p0, p1):
    return np.array([[p0, p1]], dtype=float)


# ------------------------------------------------------------------ near plane
def test_near_both_in_front_is_unchanged():
    seg = _seg((0.1, 0.2, 1.0), (-0.3, 0.1, 2.0))
    out, keep = clip_near(seg, NEAR)
    assert keep.tolist() == [True]
    np.testing.assert_array_equal(out, seg)


def test_near_both_behind_is_dropped():
    out, keep = clip_near(_seg((0, 0, -1.0), (1, 1, 0.005)), NEAR)
    assert keep.tolist() == [False] and out.shape == (0, 2, 3)


@pytest.mark.parametrize("flip", [False, True])
def test_near_one_behind_is_cut_at_the_plane_on_the_same_line(flip):
    p_front, p_back = np.array([1.0, 2.0, 3.0]), np.array([-1.0, 0.0, -1.0])
    seg = _seg(p_back, p_front) if flip else _seg(p_front, p_back)
    out, keep = clip_near(seg, NEAR)
    assert keep.tolist() == [True]
    kept_end = out[0, 1] if flip else out[0, 0]
    cut_end = out[0, 0] if flip else out[0, 1]
    np.testing.assert_array_equal(kept_end, p_front)
    assert cut_end[2] == pytest.approx(NEAR)
    # the cut point lies on the original segment: t = (3 - 0.01) / 4
    t = (3.0 - NEAR) / 4.0
    np.testing.assert_allclose(cut_end, p_front + t * (p_back - p_front))


def test_near_touching_the_plane_counts_as_in_front_and_nan_is_dropped():
    out, keep = clip_near(np.array([[(0, 0, NEAR), (0, 1, NEAR)], [(0, 0, 1), (np.nan, 0, 1)]]), NEAR)
    assert keep.tolist() == [True, False]
    np.testing.assert_array_equal(out[0], [(0, 0, NEAR), (0, 1, NEAR)])


# ------------------------------------------------------------------ screen rectangle
W, H = 100.0, 50.0


def _clip(*segments):
    xy = np.array(segments, dtype=float).reshape(-1, 4)
    return clip_rectangle(xy, np.arange(len(xy)), W, H)


def test_rect_inside_is_unchanged():
    out, idx = _clip((10, 10, 90, 40))
    np.testing.assert_array_equal(out, [[10, 10, 90, 40]])
    assert idx.tolist() == [0]


@pytest.mark.parametrize("seg", [
    (-20, 10, -1, 40),      # left
    (101, 10, 150, 40),     # right
    (10, -30, 90, -0.5),    # above
    (10, 51, 90, 80),       # below
    (-10, 5, 5, -10),       # passes outside the top-left corner
    (90, 60, 120, 40),      # outside the bottom-right corner
])
def test_rect_wholly_outside_is_dropped(seg):
    out, idx = _clip(seg)
    assert out.shape == (0, 4) and idx.size == 0


def test_rect_one_end_outside_is_shortened_to_the_border():
    out, _ = _clip((50, 25, 150, 25))
    np.testing.assert_allclose(out, [[50, 25, W - EDGE, 25]])
    out, _ = _clip((50, 25, 50, -75))
    np.testing.assert_allclose(out, [[50, 25, 50, 0]])


def test_rect_both_ends_outside_keeps_the_middle():
    out, _ = _clip((-50, -25, 150, 75))   # the diagonal through the centre
    x0, y0, x1, y1 = out[0]
    assert (x0, y0) == pytest.approx((0, 0)) and (x1, y1) == pytest.approx((W - EDGE, H - EDGE / 2), abs=1e-5)


def test_rect_degenerate_points_and_nan():
    out, idx = _clip((5, 5, 5, 5), (-5, 5, -5, 5), (np.nan, 1, 2, 3), (np.inf, 1, 2, 3))
    assert idx.tolist() == [0]
    np.testing.assert_array_equal(out, [[5, 5, 5, 5]])


def test_rect_huge_coordinates_are_clipped_not_wrapped():
    out, _ = _clip((50, 25, 1e15, 25 + 1e-3), (-1e300, 10, 1e300, 10))
    assert out.shape == (2, 4)
    assert np.all(out[:, 0::2] >= 0) and np.all(out[:, 0::2] < W)
    assert out[1, 1] == out[1, 3] == 10


coords = st.floats(-300, 300, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(coords, coords, coords, coords)
def test_rect_clipping_keeps_exactly_the_inside_part(x0, y0, x1, y1):
    out, _ = _clip((x0, y0, x1, y1))
    p0, p1 = np.array([x0, y0]), np.array([x1, y1])
    ts = np.linspace(0, 1, 201)
    pts = p0 + ts[:, None] * (p1 - p0)
    inside = (pts[:, 0] >= 0) & (pts[:, 0] <= W - EDGE) & (pts[:, 1] >= 0) & (pts[:, 1] <= H - EDGE)
    if out.shape[0] == 0:
        assert not inside.any()
        return
    c0, c1 = out[0, :2], out[0, 2:]
    assert np.all(out[0, 0::2] >= 0) and np.all(out[0, 0::2] < W)
    assert np.all(out[0, 1::2] >= 0) and np.all(out[0, 1::2] < H)
    d = p1 - p0
    length = float(np.hypot(*d))
    if length < 1e-9:
        return
    # both clipped ends lie on the original line, and every inside sample lies between them
    for c in (c0, c1):
        assert abs(d[0] * (c[1] - y0) - d[1] * (c[0] - x0)) / length < 1e-6
    t0, t1 = sorted([float(np.dot(c0 - p0, d) / length**2), float(np.dot(c1 - p0, d) / length**2)])
    assert -1e-9 <= t0 <= t1 <= 1 + 1e-9
    assert np.all((ts[inside] >= t0 - 1e-6) & (ts[inside] <= t1 + 1e-6))


# ------------------------------------------------------------------ end to end
def test_segment_through_the_eye_is_cut_not_wrapped():
    cam = Camera(theta=0.0, phi=0.0, rho=1.0, D=1.0, target=(0, 0, 0))
    vp = Viewport(100, 100, 1.0, 1.0)
    # From in front of the eye (x = 0.5) to behind it (x = 3): left part only, never mirrored.
    screen, idx = project_segments(_seg((0.5, 0.2, 0.0), (3.0, 0.2, 0.0)), cam, vp)
    assert idx.tolist() == [0]
    # Both ends to the right of the centre line (+y is right): a wrapped line would cross it.
    assert np.all(screen[:, 0::2] >= 50.0)
    # wholly behind: nothing
    screen, idx = project_segments(_seg((1.5, 0.2, 0.0), (3.0, -0.2, 0.0)), cam, vp)
    assert idx.size == 0


def test_project_geometry_agrees_with_the_reference_pipeline():
    rng = np.random.default_rng(3)
    pts = rng.uniform(-1.5, 1.5, (400, 3))
    g = Geometry.from_edges(pts, np.arange(400).reshape(-1, 2), 5)
    for cam in (Camera(rho=1.0, D=2.0, target=(0, 0, 0)), Camera(rho=0.3), Camera().with_(projection="orthographic")):
        vp = Viewport.for_cells(60, 20)
        fast, layers = project_geometry(g, cam, vp)
        ref, _ = project_segments(g.segments, cam, vp)
        assert set(layers.tolist()) <= {5}
        np.testing.assert_allclose(np.sort(fast, axis=0), np.sort(ref, axis=0), atol=1e-9)


@pytest.mark.parametrize("cam", [
    Camera(rho=1e-6),                                   # the eye inside the robot
    Camera(rho=1e-3, D=200.0),
    Camera(rho=1e6),                                    # everything in one dot
    Camera(rho=1e6, projection="orthographic"),
    Camera(D=1e-9),
    Camera(D=1e9),
    Camera(phi=math.pi / 2), Camera(phi=-math.pi / 2),
    Camera(phi=math.pi / 2, projection="orthographic"),
    Camera(target=(1e6, 0, 0)),
])
@pytest.mark.parametrize("mode", ["braille", "ascii"])
def test_extreme_cameras_draw_what_they_can_without_failing(cam, mode, robot):
    from scara_tui.engine.workcell import load_workcell
    from scara_tui.graphics import default_scene
    scene = default_scene(robot, load_workcell(), trace_points=500)
    frame = Renderer().render_scene(scene, cam, 40, 12, mode)
    assert frame.codes.shape == (12, 40)
    assert all(len(line) == 40 for line in frame.lines())


def test_dot_count_is_bounded_by_the_screen_whatever_the_zoom():
    from scara_tui.graphics.raster import line_dots
    cam = Camera(rho=0.02, D=1e6, target=(0, 0, 0))
    vp = Viewport.for_cells(40, 12)
    g = Geometry.from_edges([(-5, -5, -5), (5, 5, 5), (0, 5, -5), (0, -5, 5)], [[0, 1], [2, 3]], 1)
    screen, _ = project_geometry(g, cam, vp)
    ix, _, _ = line_dots(screen)
    assert ix.size <= len(screen) * (vp.width + vp.height + 2)

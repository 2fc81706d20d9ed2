"""Camera validation and the seed's viewing transform / perspective, against hand-computed points."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.core.errors import ScaraError
from scara_tui.graphics import Camera, CameraError, Viewport, preset, seed_matrix, view_matrix
from scara_tui.graphics.projection import eye_to_screen, project_points, to_eye

angles = st.floats(-math.pi, math.pi, allow_nan=False)
elevations = st.floats(-math.pi / 2, math.pi / 2, allow_nan=False)
distances = st.floats(0.05, 50.0, allow_nan=False)


# ------------------------------------------------------------------ camera validation
@pytest.mark.parametrize("kwargs, words", [
    ({"D": 0.0}, "D (screen distance"),
    ({"D": -2.0}, "greater than 0"),
    ({"D": float("nan")}, "finite"),
    ({"rho": 0.0}, "ρ (eye distance)"),
    ({"rho": -1.0}, "greater than 0 mm"),
    ({"rho": float("inf")}, "finite"),
    ({"phi": math.radians(91)}, "-90°..90°"),
    ({"theta": float("nan")}, "θ (azimuth)"),
    ({"theta": "north"}, "must be a number"),
    ({"projection": "fisheye"}, "perspective, orthographic"),
    ({"target": (0, 0)}, "target"),
    ({"target": (0, float("nan"), 0)}, "target"),
])
def test_camera_rejects_bad_parameters_with_a_clear_message(kwargs, words):
    with pytest.raises(CameraError) as info:
        Camera(**kwargs)
    assert words in str(info.value)
    assert isinstance(info.value, ScaraError)


def test_camera_wraps_theta_and_accepts_the_poles():
    assert Camera(theta=3 * math.pi + 0.1).theta == pytest.approx(-math.pi + 0.1)
    for phi in (math.pi / 2, -math.pi / 2):
        assert Camera(phi=phi).phi == phi


def test_from_human_converts_degrees_and_millimetres():
    cam = Camera.from_human(theta_deg=30, phi_deg=45, rho_mm=1500, D=3)
    assert (cam.theta, cam.phi, cam.rho, cam.D) == pytest.approx((math.pi / 6, math.pi / 4, 1.5, 3.0))
    human = cam.human()
    assert human["theta_deg"] == pytest.approx(30) and human["rho_mm"] == pytest.approx(1500)
    assert "θ 30.0°" in cam.describe() and "ρ 1500 mm" in cam.describe()


def test_interactive_moves_clamp_instead_of_failing():
    cam = Camera(phi=math.radians(80))
    assert cam.elevate(math.radians(30)).phi == pytest.approx(math.pi / 2)
    assert cam.elevate(-math.radians(400)).phi == pytest.approx(-math.pi / 2)
    assert cam.dolly(1e-9).rho == pytest.approx(0.05)
    assert cam.zoom(1e9).D == pytest.approx(200.0)
    assert cam.orbit(2 * math.pi).theta == pytest.approx(cam.theta)
    with pytest.raises(CameraError):
        cam.zoom(0.0)
    with pytest.raises(CameraError):
        cam.dolly(-2)


def test_presets_and_unknown_view():
    top = preset("top")
    assert top.projection == "orthographic" and top.phi == pytest.approx(math.pi / 2)
    assert preset("persp").projection == "perspective"
    base = Camera(rho=3.0, D=5.0)
    assert preset("front", base).rho == 3.0 and preset("front", base).D == 5.0
    with pytest.raises(CameraError, match="unknown view 'iso'"):
        preset("iso")


# ------------------------------------------------------------------ the viewing transform
@settings(max_examples=100, deadline=None)
@given(angles, elevations, distances)
def test_view_matrix_is_a_right_handed_rigid_motion_putting_the_eye_at_the_origin(theta, phi, rho):
    cam = Camera(theta=theta, phi=phi, rho=rho, target=(0.1, -0.2, 0.3))
    a = view_matrix(cam)
    r = a[:3, :3]
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0)
    np.testing.assert_allclose(a[:3, :3] @ cam.eye + a[:3, 3], 0.0, atol=1e-9)
    # the target lies straight ahead at distance ρ
    np.testing.assert_allclose(to_eye(cam.target, cam), [0.0, 0.0, rho], atol=1e-9)
    # screen "right" is horizontal and screen "down" has no upward component: z stays up
    assert r[0, 2] == 0.0
    assert r[1, 2] <= 1e-12


@settings(max_examples=100, deadline=None)
@given(angles, elevations, distances)
def test_seed_eq2_as_printed_is_our_matrix_with_phi_read_as_polar_angle(theta, phi, rho):
    cam = Camera(theta=theta, phi=phi, rho=rho, target=(0.0, 0.0, 0.0))
    np.testing.assert_allclose(seed_matrix(theta, math.pi / 2 - phi, rho), view_matrix(cam), atol=1e-12)


def test_hand_computed_points_side_view():
    # θ = 0, φ = 0: the eye on +x at ρ = 2, looking towards -x; screen right = +y, down = -z.
    cam = Camera(theta=0.0, phi=0.0, rho=2.0, D=1.0, target=(0.0, 0.0, 0.0))
    np.testing.assert_allclose(to_eye([0.0, 0.5, 0.0], cam), [0.5, 0.0, 2.0], atol=1e-12)
    np.testing.assert_allclose(to_eye([0.0, 0.0, 0.5], cam), [0.0, -0.5, 2.0], atol=1e-12)
    np.testing.assert_allclose(to_eye([1.0, 0.0, 0.0], cam), [0.0, 0.0, 1.0], atol=1e-12)
    # Viewport 100 x 60 square dots of width 1: focal unit = 30, f = D·30 = 30.
    vp = Viewport(100, 60, 1.0, 1.0)
    sx, sy = eye_to_screen(to_eye([0.0, 0.5, 0.0], cam), cam, vp)
    assert (sx, sy) == pytest.approx((30 * 0.5 / 2.0 + 50.0, 30.0))
    sx, sy = eye_to_screen(to_eye([0.0, 0.0, 0.5], cam), cam, vp)
    assert (sx, sy) == pytest.approx((50.0, 30 - 30 * 0.5 / 2.0))   # up on the screen
    # A point nearer the eye (x = 1, Ze = 1) at the same height appears twice as high.
    _, sy_near = eye_to_screen(to_eye([1.0, 0.0, 0.5], cam), cam, vp)
    assert 30 - sy_near == pytest.approx(2 * 7.5)


def test_hand_computed_points_top_and_front_views():
    vp = Viewport(100, 100, 1.0, 1.0)
    top = preset("top", Camera(rho=2.0, D=2.0, target=(0.0, 0.0, 0.0)))
    (x_px, y_px), _ = project_points([[0.5, 0.0, 0.0], [0.0, 0.5, 0.0]], top, vp)
    scale = 2.0 * 50 / 2.0  # D · focal unit / ρ, dots per metre
    assert x_px == pytest.approx([50 + 0.5 * scale, 50.0])     # +x to the right
    assert y_px == pytest.approx([50.0, 50 - 0.5 * scale])     # +y up
    front = preset("front", Camera(rho=2.0, D=2.0, target=(0.0, 0.0, 0.0)))
    (x_px, y_px), _ = project_points([[0.5, 7.0, 0.0], [0.0, -3.0, 0.5]], front, vp)
    assert x_px == pytest.approx([50 + 0.5 * scale, 50.0])     # depth (y) does not matter
    assert y_px == pytest.approx([50.0, 50 - 0.5 * scale])     # +z up


def test_theta_orbits_counter_clockwise_and_rho_moves_away():
    cam = Camera(theta=0.0, phi=0.0, rho=2.0, target=(0, 0, 0))
    np.testing.assert_allclose(cam.eye, [2, 0, 0], atol=1e-12)
    np.testing.assert_allclose(cam.orbit(math.pi / 2).eye, [0, 2, 0], atol=1e-12)
    np.testing.assert_allclose(cam.elevate(math.pi / 2).eye, [0, 0, 2], atol=1e-12)
    assert np.linalg.norm(cam.dolly(2.0).eye) == pytest.approx(4.0)


def test_d_zooms_linearly_and_orthographic_matches_perspective_at_the_target():
    vp = Viewport(200, 100, 0.5, 0.5)
    point = [[0.0, 0.1, 0.05]]
    cams = [Camera(theta=0, phi=0, rho=2.0, D=d, target=(0, 0, 0)) for d in (1.0, 3.0)]
    offsets = [project_points(point, c, vp)[0][0] - [100, 50] for c in cams]
    np.testing.assert_allclose(offsets[1], 3 * offsets[0])
    ortho = cams[1].with_(projection="orthographic")
    np.testing.assert_allclose(project_points(point, ortho, vp)[0][0], project_points(point, cams[1], vp)[0][0])


@pytest.mark.parametrize("mode, aspect", [("braille", 2.0), ("ascii", 2.0), ("braille", 2.4), ("ascii", 1.7)])
def test_a_circle_seen_from_above_is_round_on_the_terminal(mode, aspect):
    vp = Viewport.for_cells(120, 40, mode, aspect)
    cam = preset("top", Camera(rho=2.0, D=2.0, target=(0, 0, 0)))
    a = np.linspace(0, 2 * np.pi, 401)  # includes the four extremes
    xy, ok = project_points(np.column_stack([0.5 * np.cos(a), 0.5 * np.sin(a), 0 * a]), cam, vp)
    assert ok.all()
    width = np.ptp(xy[:, 0]) * vp.dot_width     # in cell widths, i.e. physical units
    height = np.ptp(xy[:, 1]) * vp.dot_height
    assert width == pytest.approx(height, rel=1e-9)


def test_projection_is_centred_in_any_viewport():
    cam = Camera()
    for cols, rows in ((80, 24), (200, 60), (7, 3)):
        vp = Viewport.for_cells(cols, rows)
        xy, ok = project_points([cam.target], cam, vp)
        np.testing.assert_allclose(xy[0], [vp.width / 2, vp.height / 2], atol=1e-9)
        assert ok[0]

"""VIEW: camera keys and typed numbers, validation, presets, four views, overlay toggles."""

from __future__ import annotations

import math

import numpy as np
import pytest
from screen_support import make_app
from textual import events

from scara_tui.graphics import PRESETS, Camera
from scara_tui.tui.screens.view import ViewScreen, parse_camera
from scara_tui.tui.widgets.view3d import WireframeView


async def open_view(app, pilot) -> ViewScreen:
    await pilot.pause()
    await pilot.press("f2")
    await pilot.pause()
    assert isinstance(app.screen, ViewScreen)
    return app.screen


def fields(screen: ViewScreen) -> dict[str, float]:
    return {key: float(text) for key, text in screen.field_texts().items()}


def message(screen: ViewScreen) -> str:
    return str(screen.query_one("#view-message").render())


async def test_keys_move_the_camera_and_the_numbers_follow(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        view = screen.active_view
        assert app.focused is view
        start = fields(screen)
        assert start["theta"] == pytest.approx(math.degrees(view.camera.theta), abs=0.05)
        await pilot.press("right", "right")
        await pilot.pause()
        assert fields(screen)["theta"] == pytest.approx(start["theta"] + 10.0, abs=0.05)
        await pilot.press("up")
        await pilot.pause()
        assert fields(screen)["phi"] == pytest.approx(start["phi"] + 5.0, abs=0.05)
        # The fields show rounded numbers (D to 0.01, ρ to 1 mm): scale the camera's own values,
        # not the rounded ones, and compare the fields with the camera at their precision.
        before = view.camera
        await pilot.press("plus")
        await pilot.pause()
        assert view.camera.D == pytest.approx(before.D * 1.15)
        assert fields(screen)["D"] == pytest.approx(view.camera.D, abs=0.005 + 1e-9)
        await pilot.press("pageup")
        await pilot.pause()
        assert view.camera.rho == pytest.approx(before.rho * 1.15)
        assert fields(screen)["rho"] == pytest.approx(view.camera.rho * 1000, abs=0.5 + 1e-9)


async def test_mouse_drag_orbits_and_wheel_zooms(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        view = screen.active_view
        theta = view.camera.theta
        await pilot.mouse_down(view, offset=(30, 8))
        await pilot.hover(view, offset=(34, 8))
        await pilot.mouse_up(view, offset=(34, 8))
        await pilot.pause()
        assert view.camera.theta != pytest.approx(theta)
        assert fields(screen)["theta"] == pytest.approx(math.degrees(view.camera.theta), abs=0.05)


async def test_typed_numbers_are_applied(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        view = screen.active_view
        await pilot.press("e", *"30", "tab", *"40", "tab", *"1500", "tab", *"2", "enter")
        await pilot.pause()
        cam = view.camera
        assert math.degrees(cam.theta) == pytest.approx(30.0)
        assert math.degrees(cam.phi) == pytest.approx(40.0)
        assert cam.rho == pytest.approx(1.5)
        assert cam.D == pytest.approx(2.0)
        assert app.focused is view                   # Enter hands the keys back to the view
        assert "θ 30.0°" in message(screen)


@pytest.mark.parametrize("field_tabs, text, expected", [
    (0, "abc", "θ: 'abc' is not a number"),
    (1, "120", "φ (elevation) must lie within -90°..90°"),
    (2, "-5", "ρ (eye distance) must be greater than 0"),
    (3, "0", "D (screen distance, zoom) must be greater than 0"),
])
async def test_bad_typed_values_are_refused_with_a_message(workspace, field_tabs, text, expected):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        view = screen.active_view
        before = view.camera
        await pilot.press("e", *["tab"] * field_tabs, *text, "enter")
        await pilot.pause()
        assert view.camera == before
        assert expected in message(screen) and "Not applied" in message(screen)
        key = ("theta", "phi", "rho", "D")[field_tabs]
        assert screen.query_one(f"#cam-{key}").has_class("-bad")
        await pilot.press("escape")                  # Esc puts the camera's numbers back
        await pilot.pause()
        assert app.focused is view
        assert fields(screen)["theta"] == pytest.approx(math.degrees(before.theta), abs=0.05)


def test_parse_camera_reads_degrees_and_millimetres():
    cam = parse_camera({"theta": "90", "phi": "-30", "rho": "1000", "D": "1.5"}, Camera())
    assert cam.theta == pytest.approx(math.pi / 2) and cam.phi == pytest.approx(-math.pi / 6)
    assert cam.rho == pytest.approx(1.0) and cam.D == 1.5


async def test_presets_set_the_classic_views(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        view = screen.active_view
        await pilot.press("t")
        await pilot.pause()
        assert fields(screen)["phi"] == pytest.approx(90.0) and view.camera.projection == "orthographic"
        assert "orthographic" in str(screen.query_one("#view-projection").render())
        await pilot.press("f")
        await pilot.pause()
        assert fields(screen)["phi"] == pytest.approx(0.0) and fields(screen)["theta"] == pytest.approx(-90.0)
        await pilot.press("s")
        await pilot.pause()
        assert fields(screen)["theta"] == pytest.approx(0.0)
        await pilot.press("p")
        await pilot.pause()
        assert view.camera.projection == "perspective"


async def test_four_views(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        await pilot.press("v")
        await pilot.pause()
        quad = [screen.query_one(f"#view-{n}", WireframeView) for n in ("top", "front", "side", "persp")]
        assert all(v.display for v in quad) and not screen.query_one("#view-main").display
        names = ("top", "front", "side", "persp")
        assert [v.camera.phi for v in quad] == pytest.approx([PRESETS[n]["phi"] for n in names])
        assert [v.camera.projection for v in quad] == [PRESETS[n]["projection"] for n in names]
        assert all(v.size.width > 20 and v.size.height >= 5 for v in quad)
        assert all(v.text().strip() for v in quad)   # each one draws the robot
        assert screen.active_view.id == "view-persp" and app.focused is quad[3]
        quad[0].focus()                              # the numbers follow the chosen view
        await pilot.pause()
        assert fields(screen)["phi"] == pytest.approx(math.degrees(PRESETS["top"]["phi"]))
        await pilot.press("left")
        await pilot.pause()
        assert fields(screen)["theta"] == pytest.approx(math.degrees(PRESETS["top"]["theta"]) - 5.0)
        await pilot.press("v")
        await pilot.pause()
        assert screen.query_one("#view-main").display and not screen.query_one("#view-quad").display


@pytest.mark.parametrize("key, flag", [("g", "grid"), ("c", "workcell"), ("w", "workspace"),
                                       ("j", "joint_axes"), ("r", "trace")])
async def test_overlay_toggles(workspace, key, flag):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        view = screen.active_view
        before = getattr(view.scene.overlays, flag)
        frame_before = view.text()
        await pilot.press(key)
        await pilot.pause()
        assert getattr(view.scene.overlays, flag) is (not before)
        assert screen.query_one(f"#toggle-{flag}").has_class("-on") is (not before)
        if flag != "trace":                          # no run yet: the trace is empty
            assert view.text() != frame_before
        await pilot.press(key)
        await pilot.pause()
        assert getattr(view.scene.overlays, flag) is before


async def test_the_robot_is_drawn_at_the_session_joints(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        np.testing.assert_allclose(screen.active_view.q, app.session.q)
        await pilot.press("f3", "q", "q", "w")       # jog in TEACH
        await pilot.pause()
        await pilot.press("f2")
        await pilot.pause()
        np.testing.assert_allclose(screen.active_view.q, app.session.q)
        assert all(np.allclose(v.q, app.session.q) for v in screen.views)


def test_view_snapshot_80x24(workspace, snap_compare):
    assert snap_compare(make_app(workspace), press=["f2", "_"], terminal_size=(80, 24))


def test_four_view_snapshot_80x24(workspace, snap_compare):
    assert snap_compare(make_app(workspace), press=["f2", "_", "v", "_"], terminal_size=(80, 24))


async def test_trace_shows_the_last_run(workspace):
    from types import SimpleNamespace

    from scara_tui.runs.record import RunRecord

    app = make_app(workspace)
    s = np.linspace(0.0, 2 * math.pi, 200)
    path = np.column_stack([0.40 + 0.1 * np.cos(s), 0.1 * np.sin(s), np.full_like(s, 0.15), np.zeros_like(s)])
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        view = screen.active_view
        without = view.text()
        app.session.add_run(RunRecord("circle", None, SimpleNamespace(x_d=path, x=path + 0.002), None))
        await pilot.press("f1", "f2")                # coming back picks up the new run
        await pilot.pause()
        with_trace = view.text()
        assert with_trace != without
        await pilot.press("r")                       # trace off
        await pilot.pause()
        assert view.text() == without


async def test_ascii_mode_reaches_every_view_and_the_toggles(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        await pilot.press("ctrl+t")
        await pilot.pause()
        assert all(v.ascii_mode for v in screen.views)
        assert all(ord(ch) < 128 for ch in screen.active_view.text())
        label = str(screen.query_one("#toggle-grid").label)
        assert label.startswith("[x] grid")


async def test_view_follows_resizes(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        await pilot.resize_terminal(120, 40)
        await pilot.pause()
        view = screen.active_view
        assert view.region.width == 120 and view.region.height == 40 - 5
        assert len(view.text().splitlines()) == 35
        assert screen.query_one("#cam-D").region.bottom <= 40


async def test_keys_typed_in_a_burst_after_e_reach_the_field(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        view = screen.active_view
        for key in ("e", "ctrl+u", "3", "0", "enter"):      # all at once, as over SSH
            event = events.Key(key, key if len(key) == 1 else None)
            event.set_sender(app)
            app.post_message(event)
        for _ in range(3):
            await pilot.pause()
        assert math.degrees(view.camera.theta) == pytest.approx(30.0)
        assert app.focused is view


async def test_tab_cycles_the_four_views_and_never_types_into_the_fields(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        await pilot.press("v")
        await pilot.pause()
        seen = []
        for _ in range(4):
            await pilot.press("tab")
            await pilot.pause()
            seen.append(app.focused.id)
            assert isinstance(app.focused, WireframeView)
        assert sorted(seen) == sorted(f"view-{n}" for n in ("top", "front", "side", "persp"))
        await pilot.press("shift+tab")
        await pilot.pause()
        assert app.focused.id == seen[-2]
        before = screen.field_texts()
        await pilot.press("g")                       # a toggle key acts, it is not typed anywhere
        await pilot.pause()
        assert screen.field_texts() == before


async def test_escape_always_puts_the_camera_numbers_back(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_view(app, pilot)
        view = screen.active_view
        await pilot.press("e", "ctrl+u", "tab", "ctrl+u", "enter")   # θ and φ emptied: refused
        await pilot.pause()
        await pilot.press("tab", "escape")
        await pilot.pause()
        assert app.focused is view
        shown = fields(screen)
        assert shown["theta"] == pytest.approx(math.degrees(view.camera.theta), abs=0.05)
        assert shown["phi"] == pytest.approx(math.degrees(view.camera.phi), abs=0.05)

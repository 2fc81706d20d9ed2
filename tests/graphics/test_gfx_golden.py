"""Golden frames at fixed cameras for both rasterizers, and picture invariants.

The expected frames live in ``tests/graphics/golden/``. They were generated once with
``python tests/graphics/make_golden.py`` (or ``UPDATE_GOLDEN=1 pytest tests/graphics/test_gfx_golden.py``)
after checking them by eye; regenerate only after an intended change to the drawing, and look
at the diff.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import numpy as np
import pytest

from scara_tui.cli import render as render_command
from scara_tui.engine.workcell import load_workcell
from scara_tui.graphics import Camera, Geometry, Layer, Renderer, default_scene, preset
from scara_tui.graphics.shapes import circle

GOLDEN = Path(__file__).parent / "golden"
UPDATE = os.environ.get("UPDATE_GOLDEN") == "1"

#: name -> command-line arguments of ``scara-tui render`` (colour off).
CASES = {
    "home_persp": [],
    "pose_top": ["--view", "top", "--pose", "400,-250,150,30"],
    "joints_front": ["--view", "front", "--q=-40,100,180,0"],
    "joints_side_workspace": ["--view", "side", "--q", "20,-70,60,90", "--workspace"],
    "eye_inside_highlight": ["--rho", "250", "--phi", "10", "--theta", "-30", "--highlight", "link2"],
    "wide_120x30": ["--size", "120x30", "--theta", "135", "--phi", "40", "--D", "3", "--joint-axes"],
}


def _args(extra: list[str], ascii_mode: bool) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    render_command.configure(parser)
    return parser.parse_args([*extra, "--no-color"] + (["--ascii"] if ascii_mode else []))


def _check(name: str, text: str) -> None:
    path = GOLDEN / f"{name}.txt"
    if UPDATE:
        GOLDEN.mkdir(exist_ok=True)
        path.write_text(text + "\n", encoding="utf-8")
    assert path.is_file(), f"missing golden frame {path}; generate it with tests/graphics/make_golden.py"
    expected = path.read_text(encoding="utf-8").rstrip("\n")
    assert text == expected, f"frame {name} differs from {path}"


@pytest.mark.parametrize("mode", ["braille", "ascii"])
@pytest.mark.parametrize("case", sorted(CASES))
def test_golden_frames_of_the_render_command(case, mode):
    text = render_command.render_text(_args(CASES[case], mode == "ascii"))
    cols, rows = render_command.parse_size(_args(CASES[case], False).size)
    lines = text.split("\n")
    assert len(lines) == rows and all(len(line) == cols for line in lines)
    _check(f"{case}_{mode}", text)


@pytest.mark.parametrize("mode", ["braille", "ascii"])
def test_golden_frame_with_traces(robot, mode):
    scene = default_scene(robot, load_workcell(), trace_points=800)
    scene.set_vias([("P1", (0.54, 0.0, 0.2)), ("P2", (0.30, 0.0, 0.2))])
    frame = Renderer().render_scene(scene, Camera(theta=-0.5, phi=0.9, D=3.2), 80, 24, mode)
    assert Layer.TRACE_DESIRED in frame.layers and Layer.TRACE_ACTUAL in frame.layers
    _check(f"traces_{mode}", frame.text())


# ------------------------------------------------------------------ invariants
def test_a_horizontal_world_line_stays_on_one_row_at_zero_elevation():
    for theta in (-2.0, -0.3, 0.0, 0.7, 2.5):
        cam = Camera(theta=theta, phi=0.0, rho=2.0, D=2.0, target=(0, 0, 0.3))
        # a line at the eye's height, across the view (perpendicular to the line of sight)
        right = np.array([-np.sin(theta), np.cos(theta), 0.0])
        g = Geometry.from_edges([0.3 * right + (0, 0, 0.3), -0.3 * right + (0, 0, 0.3)], [[0, 1]], Layer.ROBOT)
        for mode in ("braille", "ascii"):
            frame = Renderer().render(g, cam, 60, 21, mode)
            rows = np.flatnonzero(frame.layers.any(axis=1))
            assert rows.tolist() == [10], (theta, mode)
        # a line of constant height along the line of sight too (still horizontal at φ = 0)
        ahead = np.array([np.cos(theta), np.sin(theta), 0.0])
        g = Geometry.from_edges([0.5 * ahead + (0, 0, 0.3), -0.5 * ahead + (0, 0, 0.3) + 0.2 * right], [[0, 1]], 1)
        frame = Renderer().render(g, cam, 60, 21, "braille")
        assert np.flatnonzero(frame.layers.any(axis=1)).tolist() == [10]


@pytest.mark.parametrize("aspect", [2.0, 2.25])
def test_top_view_of_a_circle_is_as_wide_as_tall(aspect):
    cam = preset("top", Camera(rho=2.0, D=2.0, target=(0, 0, 0)))
    g = circle(0.4, Layer.WORKCELL, n=200)
    renderer = Renderer(aspect)
    vp = renderer.viewport(100, 30, "braille")
    from scara_tui.graphics import project_geometry
    from scara_tui.graphics.raster import line_dots
    ix, iy, _ = line_dots(project_geometry(g, cam, vp)[0])
    width = (np.ptp(ix) + 1) * vp.dot_width
    height = (np.ptp(iy) + 1) * vp.dot_height
    assert abs(width - height) <= max(vp.dot_width, vp.dot_height) + 1e-9
    frame = renderer.render(g, cam, 100, 30, "ascii")
    rows, cols = np.nonzero(frame.layers)
    assert abs((np.ptp(cols) + 1) - (np.ptp(rows) + 1) * aspect) <= aspect + 1e-9

"""Exported plots are real vector figures: SVG paths on round, labelled ticks, axes with units, a
legend (no Braille screenshot); PNG where matplotlib is installed and a clear message where not."""

from __future__ import annotations

import math
import re
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from scara_tui.runs import plot_export
from scara_tui.runs.evaluation_view import ACTUAL, DESIRED, LIMIT, VIA, PlotData, Series
from scara_tui.runs.plot_export import (
    BOTTOM,
    LEFT,
    PANEL_H,
    PANEL_W,
    RIGHT,
    TITLE_H,
    TOP,
    PlotsUnavailable,
    figure_png,
    figure_svg,
    nice_ticks,
    panel_ranges,
    tick_text,
)

SVG = "{http://www.w3.org/2000/svg}"


def sine_plot(n: int = 2001) -> PlotData:
    t = np.linspace(0.0, 2.0, n)
    return PlotData("θ1 position [deg]", "t [s]", "deg", (
        Series("desired", t, 30.0 * np.sin(np.pi * t), DESIRED),
        Series("actual", t, 30.0 * np.sin(np.pi * t) - 0.5, ACTUAL),
        Series("limit ±40", np.array([0.0, 2.0]), np.full(2, 40.0), LIMIT),
        Series("via points", np.array([0.5, 1.5]), np.array([30.0, -30.0]), VIA, scatter=True),
    ), (0.0, 2.0))


def path_points(d: str) -> np.ndarray:
    return np.array([[float(a), float(b)] for a, b in re.findall(r"[ML](-?[\d.]+),(-?[\d.]+)", d)])


@given(st.floats(-1e6, 1e6), st.floats(1e-6, 1e6))
def test_ticks_are_round_evenly_spaced_and_inside_the_range(low, span):
    assume(span >= 1e-3 * max(1.0, abs(low)))          # a range plotted, not one lost in rounding
    high = low + span
    ticks = nice_ticks(low, high)
    assert ticks.size >= 2
    assert ticks.min() >= low - span * 1e-9 and ticks.max() <= high + span * 1e-9
    steps = np.diff(ticks)
    step = steps[0]
    np.testing.assert_allclose(steps, step, rtol=1e-6)
    mantissa = step / 10.0 ** math.floor(math.log10(step))
    assert min(abs(mantissa - m) for m in (1.0, 2.0, 5.0, 10.0)) < 1e-6
    assert 2 <= ticks.size <= 11
    labels = [tick_text(v, ticks) for v in ticks]
    assert len(set(labels)) == len(labels)              # as many decimals as the step needs
    assert all(lab != "-0" and not lab.startswith("-0.0") or float(lab) != 0 for lab in labels)


def test_the_svg_is_vector_paths_with_axes_units_ticks_and_a_legend():
    svg = figure_svg([sine_plot()], "demo #1 joints")
    root = ET.fromstring(svg)                           # well-formed XML
    assert not re.search("[\u2800-\u28ff]", svg)        # no Braille: not a screenshot
    texts = ["".join(t.itertext()) for t in root.iter(f"{SVG}text")]
    assert "demo #1 joints" in texts and "θ1 position [deg]" in texts and "t [s]" in texts
    for label in ("desired", "actual", "limit ±40", "via points"):  # the legend
        assert label in texts
    assert {"0.0", "0.5", "1.0", "1.5", "2.0"} <= set(texts)       # x ticks
    assert {"-20", "0", "20"} <= set(texts)                        # y ticks
    paths = {p.get("data-label"): p for p in root.iter(f"{SVG}path")}
    assert {"desired", "actual", "limit ±40"} <= set(paths)
    assert paths["desired"].get("stroke-dasharray") and not paths["actual"].get("stroke-dasharray")
    assert len(list(root.iter(f"{SVG}circle"))) >= 2 + 1          # the via points and their legend mark


def test_a_path_maps_data_to_the_panel_linearly_and_back():
    plot = sine_plot()
    svg = figure_svg([plot], "t")
    root = ET.fromstring(svg)
    actual = next(p for p in root.iter(f"{SVG}path") if p.get("data-label") == "actual")
    points = path_points(actual.get("d"))
    (x0, x1), (y0, y1) = panel_ranges(plot)
    width, height = PANEL_W - LEFT - RIGHT, PANEL_H - TOP - BOTTOM
    t = x0 + (points[:, 0] - LEFT) / width * (x1 - x0)
    value = y0 + (TITLE_H + TOP + height - points[:, 1]) / height * (y1 - y0)
    np.testing.assert_allclose(value, 30.0 * np.sin(np.pi * t) - 0.5, atol=(y1 - y0) / height)


def test_a_short_spike_in_a_long_series_is_drawn():
    t = np.linspace(0.0, 100.0, 200_001)
    y = np.zeros_like(t)
    y[123_457] = 50.0                                    # one sample in 200 000
    plot = PlotData("spike", "t [s]", "mm", (Series("actual", t, y, ACTUAL),), (0.0, 100.0))
    root = ET.fromstring(figure_svg([plot], "t"))
    [path] = [p for p in root.iter(f"{SVG}path")]
    points = path_points(path.get("d"))
    assert points.shape[0] <= 2 * (PANEL_W - LEFT - RIGHT) + 2   # thinned to the panel's width ...
    (_x0, _x1), (y0, y1) = panel_ranges(plot)
    height = PANEL_H - TOP - BOTTOM
    top_value = y0 + (TITLE_H + TOP + height - points[:, 1].min()) / height * (y1 - y0)
    assert top_value == pytest.approx(50.0, abs=0.01 * (y1 - y0))  # ... and the spike is kept


def test_equal_aspect_keeps_a_millimetre_as_long_across_as_down():
    circle = np.linspace(0, 2 * np.pi, 200)
    plot = PlotData("path", "x [mm]", "y [mm]", (Series("actual", 100 * np.cos(circle), 30 * np.sin(circle), ACTUAL),),
                    equal_aspect=True)
    (x0, x1), (y0, y1) = panel_ranges(plot)
    assert (x1 - x0) / (PANEL_W - LEFT - RIGHT) == pytest.approx((y1 - y0) / (PANEL_H - TOP - BOTTOM))


def test_panels_fill_a_grid_of_columns():
    svg = figure_svg([sine_plot(50)] * 8, "joints", columns=2)
    root = ET.fromstring(svg)
    assert root.get("width") == str(2 * PANEL_W) and root.get("height") == str(TITLE_H + 4 * PANEL_H)
    assert len(root.findall(f"{SVG}g[@class='panel']")) == 8


def test_png_where_matplotlib_is_installed():
    pytest.importorskip("matplotlib", reason="matplotlib is the optional extra [plots]; the test extra installs it")
    png = figure_png([sine_plot(), sine_plot()], "demo", columns=2)
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    assert (width, height) == (2 * PANEL_W, TITLE_H + PANEL_H)


def test_without_matplotlib_png_says_how_to_get_it(monkeypatch):
    for name in ("matplotlib", "matplotlib.figure", "matplotlib.backends", "matplotlib.backends.backend_agg"):
        monkeypatch.setitem(sys.modules, name, None)     # import fails as if not installed
    assert not plot_export.png_available()
    with pytest.raises(PlotsUnavailable, match=r"pip install 'scara-tui\[plots\]'"):
        figure_png([sine_plot()], "demo")


def test_a_png_is_written_atomically_byte_for_byte(tmp_path):
    from scara_tui.core.fileio import atomic_write_bytes

    target = tmp_path / "plot.png"
    target.write_bytes(b"old")
    target.chmod(0o640)
    data = bytes(range(256)) * 64                        # every byte value, newlines and NULs included
    atomic_write_bytes(target, data)
    assert target.read_bytes() == data
    assert target.stat().st_mode & 0o777 == 0o640         # the file's permissions are kept
    assert [p.name for p in tmp_path.iterdir()] == ["plot.png"]   # no temporary left behind

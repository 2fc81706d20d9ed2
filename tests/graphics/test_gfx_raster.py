"""Rasterizers: continuous lines at any slope, Braille bits, ASCII characters, layers, labels."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.graphics import Layer
from scara_tui.graphics.layers import DOTTED, DOTTED_MASK, RANK
from scara_tui.graphics.raster import BRAILLE_BASE, Label, changed_spans, line_dots, rasterize_ascii, rasterize_braille

COLS, ROWS = 30, 10          # Braille: 60 x 40 dots
DW, DH = 2 * COLS, 4 * ROWS

xs = st.floats(0, DW - 1e-6, allow_nan=False)
ys = st.floats(0, DH - 1e-6, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(xs, ys, xs, ys)
def test_a_line_is_8_connected_from_its_first_dot_to_its_last(x0, y0, x1, y1):
    ix, iy, seg = line_dots(np.array([[x0, y0, x1, y1]]))
    assert (ix[0], iy[0]) == (int(x0), int(y0))
    assert (ix[-1], iy[-1]) == (int(x1), int(y1))
    steps = np.maximum(np.abs(np.diff(ix)), np.abs(np.diff(iy)))
    assert steps.max(initial=0) <= 1, "a gap in the line"
    assert set(seg.tolist()) == {0}


@settings(max_examples=100, deadline=None)
@given(xs, ys, xs, ys)
def test_every_dot_touches_the_ideal_line(x0, y0, x1, y1):
    ix, iy, _ = line_dots(np.array([[x0, y0, x1, y1]]))
    # a dot is the unit square [ix, ix+1) x [iy, iy+1); its centre is within √2/2 of the line
    cx, cy = ix + 0.5, iy + 0.5
    d = np.array([x1 - x0, y1 - y0])
    n = np.hypot(*d)
    if n < 1e-9:
        return
    dist = np.abs(d[0] * (cy - y0) - d[1] * (cx - x0)) / n
    assert dist.max() <= np.sqrt(0.5) + 1e-9


def test_many_segments_at_once_keep_their_own_dots():
    screen = np.array([[0.5, 0.5, 10.5, 0.5], [3.2, 7.9, 3.2, 1.1], [0, 0, 0, 0]])
    ix, iy, seg = line_dots(screen)
    assert np.all(np.diff(seg) >= 0)
    for k, (x0, y0, x1, y1) in enumerate(screen):
        mine = seg == k
        assert (ix[mine][0], iy[mine][0]) == (int(x0), int(y0))
        assert (ix[mine][-1], iy[mine][-1]) == (int(x1), int(y1))
    assert set(iy[seg == 0].tolist()) == {0}          # horizontal stays on one row
    assert set(ix[seg == 1].tolist()) == {3}          # vertical stays in one column


@pytest.mark.parametrize("row, col, bit", [
    (0, 0, 0x01), (1, 0, 0x02), (2, 0, 0x04), (3, 0, 0x40),
    (0, 1, 0x08), (1, 1, 0x10), (2, 1, 0x20), (3, 1, 0x80),
])
def test_each_dot_sets_its_unicode_braille_bit(row, col, bit):
    # dot (x, y) = (2·cell_col + col, 4·cell_row + row) inside cell (1, 2)
    x, y = 2 * 2 + col + 0.5, 4 * 1 + row + 0.5
    frame = rasterize_braille(np.array([[x, y, x, y]]), np.array([Layer.ROBOT], np.uint8), 4, 3)
    assert frame.codes[1, 2] == BRAILLE_BASE + bit
    assert frame.layers[1, 2] == Layer.ROBOT
    assert frame.codes.sum() - frame.codes[1, 2] == 11 * 0x20     # the rest are spaces
    assert frame.lines()[1][2] == chr(BRAILLE_BASE + bit)


def test_a_full_row_of_dots_makes_full_cells():
    frame = rasterize_braille(np.array([[0.0, y + 0.5, 7.99, y + 0.5] for y in range(4)]),
                              np.full(4, Layer.WORKCELL, np.uint8), 4, 1)
    assert frame.lines() == ["⣿⣿⣿⣿"]


def test_a_dotted_layer_draws_every_other_dot_along_the_major_axis():
    horizontal = rasterize_braille(np.array([[0.0, 0.5, 7.99, 0.5]]), np.array([Layer.GRID], np.uint8), 4, 1)
    assert horizontal.lines() == ["⠁⠁⠁⠁"]             # the left column's top dot of each cell
    vertical = rasterize_braille(np.array([[0.5, 0.0, 0.5, 7.99]]), np.array([Layer.GRID], np.uint8), 1, 2)
    assert vertical.lines() == ["⠅", "⠅"]             # rows 0 and 2 of each cell
    # a steep diagonal thins along y, so it keeps one dot in two, evenly
    steep = rasterize_braille(np.array([[0.5, 0.0, 3.5, 15.99]]), np.array([Layer.GRID], np.uint8), 2, 4)
    dots = sum(bin(c - BRAILLE_BASE).count("1") for c in steep.codes.ravel() if c != 0x20)
    assert dots == 8
    assert set(DOTTED) == {Layer.GRID} and not DOTTED_MASK[[Layer.ROBOT, Layer.WORKCELL]].any()


@pytest.mark.parametrize("low, high", [(Layer.GRID, Layer.ROBOT), (Layer.AXIS_X, Layer.WORKCELL),
                                       (Layer.WORKCELL, Layer.TOOL), (Layer.GRID, Layer.TRACE_ACTUAL)])
def test_a_lower_ranked_layer_gives_up_its_dots_in_a_higher_ranked_cell(low, high):
    # two dots of the same cell, and a third dot of the low layer in the next cell
    screen = np.array([[0.5, 0.5, 0.5, 0.5], [1.5, 3.5, 1.5, 3.5], [2.5, 0.5, 2.5, 0.5]])
    frame = rasterize_braille(screen, np.array([high, low, low], np.uint8), 2, 1)
    assert RANK[low] < RANK[high]
    assert frame.codes[0, 0] == BRAILLE_BASE + 0x01 and frame.layers[0, 0] == high
    assert frame.codes[0, 1] == BRAILLE_BASE + 0x01 and frame.layers[0, 1] == low


def test_overlapping_layers_take_the_highest_priority_and_merge_dots():
    screen = np.array([[0.5, 0.5, 0.5, 0.5], [1.5, 3.5, 1.5, 3.5]])
    for order in ([Layer.HIGHLIGHT, Layer.ROBOT], [Layer.ROBOT, Layer.HIGHLIGHT]):
        frame = rasterize_braille(screen, np.array(order, np.uint8), 2, 1)
        assert frame.layers[0, 0] == Layer.HIGHLIGHT
        assert frame.codes[0, 0] == BRAILLE_BASE + 0x01 + 0x80
    assert list(Layer) == sorted(Layer), "layer ids are their priorities"


def test_frame_lines_and_runs():
    frame = rasterize_braille(np.array([[0.5, 0.5, 9.5, 0.5], [12.5, 0.5, 15.5, 0.5]]),
                              np.array([Layer.ROBOT, Layer.TOOL], np.uint8), 10, 2)
    lines = frame.lines()
    assert len(lines) == 2 and all(len(s) == 10 for s in lines)
    assert frame.text() == "\n".join(lines)
    assert frame.runs(0) == [(0, 5, Layer.ROBOT), (5, 6, 0), (6, 8, Layer.TOOL), (8, 10, 0)]
    assert frame.runs(1) == [(0, 10, 0)]
    assert frame.all_runs() == [frame.runs(0), frame.runs(1)]
    # blanks join the run before them: only the leading blanks keep layer 0
    assert frame.all_runs(join_blanks=True) == [[(0, 6, Layer.ROBOT), (6, 10, Layer.TOOL)], [(0, 10, 0)]]


# ------------------------------------------------------------------ ASCII
def _ascii(*segments, layers=None, cols=12, rows=6):
    screen = np.array(segments, dtype=float).reshape(-1, 4)
    lay = np.full(len(screen), Layer.ROBOT, np.uint8) if layers is None else np.array(layers, np.uint8)
    return rasterize_ascii(screen, lay, cols, rows, dot_width=1.0, dot_height=2.0)


@pytest.mark.parametrize("segment, char", [
    ((0.5, 2.5, 11.5, 2.5), "-"),
    ((5.5, 0.5, 5.5, 5.5), "|"),
    ((0.5, 5.5, 10.5, 0.5), "/"),     # 10 across, 5 rows up: 45° with cells twice as tall
    ((0.5, 0.5, 10.5, 5.5), "\\"),
    ((3.5, 3.5, 3.5, 3.5), "."),
])
def test_ascii_characters_follow_the_direction_on_screen(segment, char):
    text = _ascii(segment).text()
    assert set(text) - {" ", "\n"} == {char}


def test_ascii_crossings_and_layer_winner():
    frame = _ascii((0.5, 2.5, 11.5, 2.5), (5.5, 0.5, 5.5, 5.5))
    assert frame.lines()[2][5] == "+"
    frame = _ascii((0.5, 5.5, 10.5, 0.5), (0.5, 0.5, 10.5, 5.5))
    assert "X" in frame.text()
    # a lower layer's direction does not spoil the winner's character
    frame = _ascii((0.5, 2.5, 11.5, 2.5), (5.5, 0.5, 5.5, 5.5), layers=[Layer.WORKCELL, Layer.ROBOT])
    assert frame.lines()[2][5] == "|" and frame.layers[2, 5] == Layer.ROBOT
    assert frame.lines()[2][4] == "-" and frame.layers[2, 4] == Layer.WORKCELL


def test_ascii_grid_is_dots_and_never_covers_a_line():
    frame = _ascii((0.5, 2.5, 11.5, 2.5), (0.5, 0.5, 10.5, 5.5), (5.5, 0.5, 5.5, 5.5),
                   layers=[Layer.GRID, Layer.GRID, Layer.ROBOT])
    grid_cells = frame.layers == Layer.GRID
    assert grid_cells.sum() > 10 and set(frame.codes[grid_cells].tolist()) == {ord(".")}
    assert set(frame.codes[frame.layers == Layer.ROBOT].tolist()) == {ord("|")}


def test_ascii_cell_takes_the_direction_most_of_its_dots_follow():
    # a long horizontal line and a short diagonal ending in it: the shared cell stays "-"
    frame = _ascii((0.5, 2.5, 11.5, 2.5), (3.5, 0.5, 5.5, 2.5), (5.5, 2.6, 5.5, 2.6), cols=12, rows=6)
    row = frame.lines()[2]
    assert row[5] == "-" and set(row.strip()) == {"-"}


def test_ascii_line_is_continuous_cell_by_cell():
    frame = _ascii((0.2, 0.3, 11.9, 5.7), cols=12, rows=6)
    rows, cols = np.nonzero(frame.layers)
    order = np.argsort(cols)
    assert np.all(np.abs(np.diff(rows[order])) <= 1) and np.all(np.diff(cols[order]) <= 1)


# ------------------------------------------------------------------ labels and diffs
def test_labels_are_placed_right_of_their_point_or_moved_inside_the_edge():
    labels = [Label(4.5, 5.0, "P1", Layer.VIA), Label(17.0, 0.0, "LONGNAME", Layer.VIA),
              Label(-3.0, 9.0, "ABCD", Layer.VIA), Label(3.0, 12.5, "BELOW", Layer.VIA)]
    frame = rasterize_braille(np.empty((0, 4)), np.empty(0, np.uint8), 10, 3, labels)
    lines = frame.lines()
    assert lines[1][3:5] == "P1" and frame.layers[1, 3] == Layer.VIA
    assert lines[0][:8] == "LONGNAME"     # no room right of its point: left of it, whole (tests/graphics/test_labels.py)
    assert "BCD" not in frame.text()      # its point is off the frame
    assert "BELOW" not in frame.text() and all(len(s) == 10 for s in lines)


def test_changed_spans_cover_exactly_the_changed_cells():
    a = rasterize_braille(np.array([[0.5, 0.5, 19.5, 0.5]]), np.array([1], np.uint8), 10, 3)
    b = rasterize_braille(np.array([[0.5, 0.5, 19.5, 0.5], [6.5, 9.5, 8.5, 9.5]]), np.array([1, 2], np.uint8), 10, 3)
    assert changed_spans(a, a) == []
    assert changed_spans(a, b) == [(2, 3, 5)]
    assert changed_spans(None, b) == [(0, 0, 10), (1, 0, 10), (2, 0, 10)]

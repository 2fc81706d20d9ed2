"""Point labels on the wireframe do not collide: each is drawn whole where it is placed, never
over or against another label, never over a via point's cross; near an edge it shifts inside
instead of being cut; a wide frame shows long names in full; what fits nowhere is dropped."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.graphics.labels import Label, place_labels
from scara_tui.graphics.raster import empty_frame, rasterize_ascii

LAYER = 7


def text_of(frame, row: int) -> str:
    return "".join(chr(c) for c in frame.codes[row])


def place(cols: int, rows: int, labels: list[Label]):
    frame = empty_frame(cols, rows)
    return frame, place_labels(frame, labels, 1.0, 1.0)


def test_two_close_points_both_read_in_full():
    """The seed's overlap: pallet_col_end and end one cell apart, via1 and pk on one row."""
    labels = [Label(10, 5, "pallet_col_end", LAYER), Label(12, 5, "end", LAYER),
              Label(30, 8, "via1", LAYER), Label(32, 8, "pk", LAYER)]
    frame, placed = place(60, 12, labels)
    assert len(placed) == 4
    screen = "\n".join(text_of(frame, r) for r in range(12))
    for name in ("pallet_col_end", "end", "via1", "pk"):
        assert f" {name} " in f" {screen} ".replace("\n", " \n "), name
    assert "pallet_col_endend" not in screen and "via1pk" not in screen


def test_a_label_at_the_right_edge_shifts_inside_instead_of_being_cut():
    frame, [placed] = place(20, 3, [Label(18, 1, "conveyor_exit", LAYER)])
    assert "conveyor_exit" in text_of(frame, placed.row)
    assert placed.col + len("conveyor_exit") <= 20


def test_a_wide_frame_shows_a_long_name_in_full():
    name = "pallet_column_end_of_the_second_row"           # far past 12 characters
    frame, [placed] = place(200, 10, [Label(50, 5, name, LAYER)])
    assert placed.text == name and name in text_of(frame, placed.row)


def test_a_name_wider_than_the_frame_is_cut_to_it():
    frame, [placed] = place(8, 3, [Label(2, 1, "a_very_long_name", LAYER)])
    assert placed.text == "a_very_l"


def test_what_fits_nowhere_is_dropped_the_later_first():
    labels = [Label(x, 0, f"p{x}", LAYER) for x in range(6)]     # one row, six crosses side by side
    _frame, placed = place(6, 1, labels)
    assert [p.label.text for p in placed] == [lab.text for lab in labels][:len(placed)]
    assert len(placed) < len(labels)


def test_ascii_frames_place_labels_the_same_way():
    labels = [Label(10, 5, "pallet_col_end", LAYER), Label(12, 5, "end", LAYER)]
    frame = rasterize_ascii(np.zeros((0, 4)), np.zeros(0, np.uint8), 40, 10, labels)
    screen = "".join(text_of(frame, r) for r in range(10))
    assert "pallet_col_end" in screen and "end" in screen.replace("pallet_col_end", "")


names = st.text(alphabet="abcdefghijklmnopqrstuvwxyz_0123456789", min_size=1, max_size=24)


@settings(max_examples=150, deadline=None)
@given(cols=st.integers(5, 120), rows=st.integers(1, 30),
       points=st.lists(st.tuples(st.floats(0, 1), st.floats(0, 1), names), max_size=25))
def test_placed_labels_are_whole_apart_and_off_every_cross(cols, rows, points):
    labels = [Label(fx * cols * 0.999, fy * rows * 0.999, name, LAYER) for fx, fy, name in points]
    frame, placed = place(cols, rows, labels)
    anchors = {(int(lab.y), int(lab.x)) for lab in labels}
    cells: dict[tuple[int, int], int] = {}
    for number, p in enumerate(placed):
        assert p.text == p.label.text[:cols]                  # shortened only past the frame's width
        assert 0 <= p.col and p.col + len(p.text) <= cols     # inside the frame
        assert text_of(frame, p.row)[p.col:p.col + len(p.text)] == p.text   # drawn whole
        for c in range(p.col, p.col + len(p.text)):
            assert (p.row, c) not in anchors                  # never over a cross
            assert (p.row, c) not in cells                    # never over another label
            cells[(p.row, c)] = number
    for (row, col), number in cells.items():                  # never touching another on its row
        for neighbour in ((row, col - 1), (row, col + 1)):
            assert cells.get(neighbour, number) == number
    if len(labels) == 1:                                      # a lone label with room beside its cross is drawn
        col, width = int(labels[0].x), min(len(labels[0].text), cols)
        assert bool(placed) == (width <= cols - col - 1 or width <= col or rows > 1 and width <= cols)

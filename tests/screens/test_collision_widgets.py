"""The widgets' collision parts without a screen: the timeline's contact marks, the readout's clearance line."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.teaching.contact import INSIDE_TOLERANCE, PoseContact
from scara_tui.tui.widgets.readout import clearance_text
from scara_tui.tui.widgets.timeline import CONTACT_MARKS, bar_cells, cell_of


@settings(max_examples=100, deadline=None)
@given(st.integers(3, 120), st.floats(0.0, 1.0), st.lists(st.floats(0.0, 1.0), max_size=5),
       st.lists(st.floats(0.0, 1.0), min_size=1, max_size=5), st.booleans())
def test_contacts_show_over_marks_and_under_the_cursor(width, fraction, marks, contacts, ascii_mode):
    bar = bar_cells(width, fraction, marks, ascii_mode, contacts)
    contact = CONTACT_MARKS[1 if ascii_mode else 0]
    knob = cell_of(fraction, width)
    assert len(bar) == width
    for c in contacts:
        cell = cell_of(c, width)
        assert bar[cell] == (("O" if ascii_mode else "●") if cell == knob else contact)
    contact_cells = {cell_of(c, width) for c in contacts} - {knob}
    assert {i for i, ch in enumerate(bar) if ch == contact} == contact_cells


def test_contacts_are_told_from_marks_in_ascii():
    assert bar_cells(11, 0.0, marks=[0.5], ascii_mode=True, contacts=[1.0]) == "O----|----X"


def test_clearance_line_says_inside_near_or_clear():
    inside = clearance_text(PoseContact(-0.052, "tool", "feeder"), 0.005)
    assert inside == ("INSIDE   52.0 mm tool-feeder", "bold red")
    near_text, near_style = clearance_text(PoseContact(0.003, "link2", "feeder"), 0.005)
    assert "3.0 mm link2-feeder" in near_text and near_style == "yellow"
    far_text, far_style = clearance_text(PoseContact(0.2, "tool", "table"), 0.005)
    assert "200.0 mm" in far_text and far_style == "dim"
    # touching (within the tolerance) is not inside
    assert clearance_text(PoseContact(-INSIDE_TOLERANCE / 2, "tool", "part"), 0.005)[0].startswith("clear")
    assert "no workcell" in clearance_text(None)[0]

"""Points as JSON (TEACH's recovery files): a round trip, and bad text refused like a bad points file."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.core.errors import RobotFileError
from scara_tui.language.points import Point, point_name_problem
from scara_tui.teaching.points_file import points_from_json, points_to_json

names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,12}", fullmatch=True).filter(lambda n: point_name_problem(n) is None)
coordinates = st.floats(-100_000.0, 100_000.0, allow_nan=False)
points = st.builds(Point, coordinates, coordinates, coordinates, st.floats(-100_000.0, 100_000.0),
                   st.sampled_from(["right", "left", None]), st.text(max_size=20))
tables = st.dictionaries(names, points, max_size=12).filter(
    lambda table: len({n.upper() for n in table}) == len(table))


@settings(max_examples=150, deadline=None)
@given(tables)
def test_a_table_goes_through_json_unchanged_in_order(table):
    text = points_to_json(table)
    back = points_from_json(text)
    assert back == table and list(back) == list(table)
    assert text.isascii()                           # any note survives, whatever the file's encoding


@pytest.mark.parametrize("text, where", [
    ("{not json", "not a JSON points table"),
    ('{"format": "scara-points/1", "points": {"bad name": {"x": 1, "y": 2, "z": 3}}}', "bad name"),
    ('{"format": "scara-points/1", "points": {"P1": {"x": 1, "y": 2}}}', "P1"),
    ('{"format": "scara-points/1", "points": {"P1": {"x": 1, "y": 2, "z": 1e9}}}', "P1"),
])
def test_bad_json_is_refused_naming_the_file_and_key(text, where):
    with pytest.raises(RobotFileError) as caught:
        points_from_json(text, "rec.json")
    assert "rec.json" in str(caught.value) and where in str(caught.value)

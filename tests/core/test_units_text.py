"""Poses in words, one way everywhere: messages wrap the roll into (-180°, 180°], readouts
show mm and degrees as given."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st

from scara_tui.core.units import pose_text, position_text


@given(roll=st.floats(min_value=-50.0, max_value=50.0), turns=st.integers(-5, 5))
def test_the_roll_in_a_message_is_the_same_angle_within_one_turn(roll, turns):
    shown = float(pose_text([0.3, 0.0, 0.2, roll + 2 * math.pi * turns]).split("roll=")[1].rstrip("°)"))
    assert -180.0 - 0.05 <= shown <= 180.0 + 0.05
    assert math.isclose(math.cos(math.radians(shown)), math.cos(roll), abs_tol=2e-3)
    assert math.isclose(math.sin(math.radians(shown)), math.sin(roll), abs_tol=2e-3)


def test_pose_and_position_texts():
    assert pose_text([0.35, -0.1, 0.2, math.pi]) == "pose (x=350.0 mm, y=-100.0 mm, z=200.0 mm, roll=180.0°)"
    assert position_text([300, 200, 150, 45]) == "X 300.0 Y 200.0 Z 150.0 U 45.0"

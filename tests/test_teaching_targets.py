"""Typed targets on the teach pendant: a pose or four joint values, checked like a jog."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from test_teaching import SETTINGS, joints_within

from scara_tui.language.points import Point
from scara_tui.teaching import TeachError, point_from_q
from scara_tui.teaching.targets import (
    TargetError,
    joint_field_texts,
    move_refusal,
    pose_field_texts,
    pose_goal,
    read_hand,
    read_joints,
    read_number,
    read_point,
)


@pytest.mark.parametrize("text", ["", "abc", "1,5", "nan", "inf", "1e9"])
def test_a_field_that_is_not_a_usable_number_is_refused_naming_the_field(text):
    with pytest.raises(TeachError, match=r"^y: "):
        read_number("y", text)


def test_numbers_are_read_as_typed():
    assert read_number("x", " 12.5 ") == 12.5
    assert read_number("x", "−3") == -3.0                 # the minus sign the app prints
    assert math.copysign(1.0, read_number("x", "-0")) == 1.0   # no −0


def test_hand_accepts_the_words_and_letters_and_nothing_else():
    assert [read_hand(t) for t in ("R", "right", " l ", "LEFT", "")] == ["right", "right", "left", "left", None]
    with pytest.raises(TeachError, match="hand"):
        read_hand("up")


@SETTINGS
@given(st.data())
def test_typed_joints_shown_then_read_back_are_the_same_joints(robot, data):
    q = data.draw(joints_within(robot))
    back = read_joints(robot, joint_field_texts(q))
    tolerance = np.array([math.radians(0.0005), math.radians(0.0005), 0.0000005, math.radians(0.0005)])
    assert np.all(np.abs(back - q) <= tolerance + 1e-12)
    assert np.all(robot.within_limits(back))


def test_joints_outside_a_limit_are_refused_with_the_typed_value_and_the_limits(robot):
    texts = joint_field_texts(robot.home())
    upper = math.degrees(robot.q_upper[1])
    texts[1] = f"{upper + 0.01:.2f}"
    with pytest.raises(TeachError) as caught:
        read_joints(robot, texts)
    text = str(caught.value)
    assert "joint 2 (θ2)" in text and f"{upper + 0.01:.2f}" in text and "outside its limits" in text
    texts = joint_field_texts(robot.home())
    texts[2] = "-1"                                       # d3 above the top of its stroke
    with pytest.raises(TeachError, match=r"joint 3 \(d3\) = -1 mm"):
        read_joints(robot, texts)


@SETTINGS
@given(st.data())
def test_a_pose_typed_from_a_reached_pose_goes_back_to_it(robot, data):
    q = data.draw(joints_within(robot))
    margin = np.array([0.01, 0.01, 0.0001, 0.01])          # rounding to 0.001 mm must not cross a limit
    assume(np.all(q > robot.q_lower + margin) and np.all(q < robot.q_upper - margin) and abs(q[1]) > 0.01)
    point = point_from_q(robot, q)
    typed = read_point(pose_field_texts(point), point.hand or "")
    assert typed == point
    goal = pose_goal(robot, typed, q)
    np.testing.assert_allclose(robot.fk(goal)[:3], typed.pose_si()[:3], atol=2e-6)
    assert math.remainder(robot.fk(goal)[3] - typed.pose_si()[3], 2 * math.pi) == pytest.approx(0.0, abs=1e-4)
    assert robot.hand_of(goal) == typed.hand and np.all(robot.within_limits(goal))


def test_a_pose_in_the_dead_zone_or_beyond_the_reach_is_refused_with_the_reason(robot):
    inner, outer = robot.inner_reach * 1000, robot.reach * 1000
    with pytest.raises(TeachError, match="dead zone"):
        pose_goal(robot, Point(inner * 0.5, 0.0, 200.0, 0.0, "right"), robot.home())
    with pytest.raises(TeachError, match="outer reach"):
        pose_goal(robot, Point(outer + 10.0, 0.0, 200.0, 0.0, "right"), robot.home())
    with pytest.raises(TeachError, match="stroke"):
        pose_goal(robot, Point(350.0, 0.0, 5000.0, 0.0, "right"), robot.home())


def test_typed_coordinates_are_kept_at_the_points_file_resolution():
    point = read_point(["300.00049", "-0.0001", "100", "45.5"], "l", note="edited")
    assert point == Point(300.0, 0.0, 100.0, 45.5, "left", "edited")


def test_a_refusal_names_the_fields_to_fix(robot):
    cases = [(lambda: pose_goal(robot, Point(robot.inner_reach * 500, 0.0, 200.0, 0.0, "right"), robot.home()),
              ("x", "y")),
             (lambda: pose_goal(robot, Point(350.0, 0.0, 5000.0, 0.0, "right"), robot.home()), ("z",)),
             (lambda: read_joints(robot, ["0", "90", "0", "999"]), ("θ4",)),
             (lambda: read_point(["1", "2", "x3", "0"], ""), ("z",)),
             (lambda: read_hand("?"), ("hand",))]
    for call, fields in cases:
        with pytest.raises(TargetError) as caught:
            call()
        assert caught.value.fields == fields


# ------------------------------------------------------------------ contact (the default cell)
@pytest.fixture(scope="module")
def world():
    from scara_tui.engine import load_robot
    from scara_tui.engine.collision import CollisionWorld
    from scara_tui.engine.workcell import load_workcell

    return CollisionWorld(load_robot(), load_workcell())


def test_a_move_into_the_feeder_or_through_it_is_refused_naming_it(robot, world):
    home = robot.home()
    inside = pose_goal(robot, Point(350.0, 300.0, 130.0, 0.0, "right"), home)   # feeder: z 100..160
    assert "target is not free" in move_refusal(world, home, inside) and "feeder" in move_refusal(world, home, inside)
    low_a = pose_goal(robot, Point(350.0, 200.0, 130.0, 0.0, "right"), home)     # 40 mm beside it ...
    low_b = pose_goal(robot, Point(350.0, 400.0, 130.0, 0.0, "right"), home)     # ... on either side
    assert move_refusal(world, home, low_a) is None and move_refusal(world, low_b, low_b) is None
    refusal = move_refusal(world, low_a, low_b)
    assert refusal is not None and "way there is not free" in refusal and "feeder" in refusal
    high_a = pose_goal(robot, Point(350.0, 200.0, 250.0, 0.0, "right"), home)    # the same, above it
    high_b = pose_goal(robot, Point(350.0, 400.0, 250.0, 0.0, "right"), home)
    assert move_refusal(world, high_a, high_b) is None
    assert move_refusal(None, low_a, low_b) is None                               # no workcell: no check

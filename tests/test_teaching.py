"""The teach pendant's logic: jogs, limits, hand switch, point book, merge and the points file."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from scara_tui.language.points import Point, load_points, load_points_text, save_points
from scara_tui.teaching import (
    STEPS,
    PointBook,
    PointsChangedOnDisk,
    PointsFile,
    StepSize,
    TeachError,
    interpolate_joints,
    jog,
    jog_joint,
    jog_world,
    limit_fractions,
    merge_points,
    point_from_q,
    q_for_point,
    same_point,
    step_increment,
    switch_hand,
)

SETTINGS = settings(max_examples=80, deadline=None)


def joints_within(robot):
    lower, upper = robot.q_lower, robot.q_upper
    return st.tuples(*[st.floats(float(lo), float(hi)) for lo, hi in zip(lower, upper)]).map(np.array)


axes = st.integers(0, 3)
directions = st.sampled_from([1, -1])
steps = st.sampled_from(STEPS)


# ------------------------------------------------------------------ joint jogs
def test_joint_jog_moves_exactly_one_joint_by_the_step(robot):
    q = robot.home()
    for axis in range(4):
        for step in STEPS:
            result = jog_joint(robot, q, axis, +1, step)
            assert result.complete and result.fraction == 1.0
            expected = q.copy()
            expected[axis] += step.linear if axis == 2 else math.radians(step.value)
            np.testing.assert_allclose(result.q, expected, atol=1e-12)


def test_joint_jog_stops_at_the_limit_and_names_it(robot):
    q = robot.home()
    q[0] = robot.q_upper[0] - math.radians(3.0)
    result = jog_joint(robot, q, 0, +1, StepSize(10.0))
    assert result.q[0] == robot.q_upper[0]
    assert result.fraction == pytest.approx(0.3)
    assert "upper limit" in result.message and "132.0°" in result.message and "θ1" in result.message
    again = jog_joint(robot, result.q, 0, +1, StepSize(10.0))
    assert not again.moved and np.array_equal(again.q, result.q)
    assert "at its upper limit" in again.message


def test_quill_jog_stops_at_the_top(robot):
    q = robot.home()  # d3 = 0: quill fully up
    result = jog_joint(robot, q, 2, -1, StepSize(1.0))
    assert not result.moved and "d3" in result.message and "lower limit 0.0 mm" in result.message


@SETTINGS
@given(st.data(), axes, directions, steps)
def test_joint_jog_never_leaves_the_limits(robot, data, axis, direction, step):
    q = data.draw(joints_within(robot))
    result = jog_joint(robot, q, axis, direction, step)
    assert robot.within_limits(result.q, tol=0.0)
    others = [j for j in range(4) if j != axis]
    np.testing.assert_array_equal(result.q[others], q[others])
    if result.complete:
        back = jog_joint(robot, result.q, axis, -direction, step)
        assert back.complete
        np.testing.assert_allclose(back.q, q, atol=1e-12)


# ------------------------------------------------------------------ world jogs
def test_world_jog_keeps_the_other_coordinates(robot):
    q = robot.home()
    q[2] = 0.1
    start = robot.fk(q)
    for axis in range(4):
        result = jog_world(robot, q, axis, +1, StepSize(10.0))
        assert result.complete, result.message
        moved = robot.fk(result.q) - start
        expected = np.zeros(4)
        expected[axis] = step_increment("world", axis, StepSize(10.0))
        np.testing.assert_allclose(moved, expected, atol=1e-9)
        assert robot.hand_of(result.q) == robot.hand_of(q)


def test_world_z_jog_up_at_the_top_says_why(robot):
    result = jog_world(robot, robot.home(), 2, +1, StepSize(1.0))
    assert not result.moved
    assert "quill's stroke" in result.message and result.message.startswith("Z+")


def test_world_jog_stops_at_the_outer_reach(robot):
    q = np.array([0.0, math.radians(20.0), 0.05, 0.0])
    result = jog_world(robot, q, 0, +1, StepSize(50.0))
    reach = math.hypot(*robot.fk(result.q)[:2])
    assert 0.0 < result.fraction < 1.0
    assert "outer reach" in result.message
    assert reach == pytest.approx(robot.reach, abs=1e-5)
    np.testing.assert_allclose(robot.fk(result.q)[1:], robot.fk(q)[1:], atol=1e-9)


def test_world_roll_jog_does_not_flip_theta4(robot):
    q = robot.home()
    q[3] = robot.q_upper[3] - math.radians(2.0)   # roll = θ1 + θ2 − θ4
    result = jog_world(robot, q, 3, -1, StepSize(10.0))   # roll down -> θ4 up towards 360°
    assert result.q[3] == pytest.approx(robot.q_upper[3], abs=1e-6)
    assert "θ4" in result.message and "upper limit 360.0°" in result.message


@SETTINGS
@given(st.data(), axes, directions, steps)
def test_world_jog_never_leaves_the_limits_and_keeps_other_coordinates(robot, data, axis, direction, step):
    q = data.draw(joints_within(robot))
    assume(abs(math.sin(q[1])) > 0.05)
    start = robot.fk(q)
    result = jog_world(robot, q, axis, direction, step)
    assert robot.within_limits(result.q)
    end = robot.fk(result.q)
    others = [j for j in range(4) if j != axis]
    diff = end - start
    diff[3] = math.remainder(diff[3], 2 * math.pi)
    np.testing.assert_allclose(diff[others], 0.0, atol=1e-7)
    assert abs(result.q[3] - q[3]) < math.radians(60.0) + step.angular  # no 360° flip of θ4
    if not result.complete:
        assert result.message


@SETTINGS
@given(st.data(), axes, directions, steps)
def test_world_jog_then_the_opposite_jog_returns_to_the_start(robot, data, axis, direction, step):
    q = data.draw(joints_within(robot))
    assume(abs(math.sin(q[1])) > 0.05)
    there = jog_world(robot, q, axis, direction, step)
    assume(there.complete)
    back = jog_world(robot, there.q, axis, -direction, step)
    assert back.complete, back.message
    np.testing.assert_allclose(back.q, q, atol=1e-7)


def test_jog_dispatches_on_mode(robot):
    q = robot.home()
    assert np.allclose(jog(robot, q, "joint", 1, -1, StepSize(1)).q, jog_joint(robot, q, 1, -1, StepSize(1)).q)
    assert np.allclose(jog(robot, q, "world", 1, -1, StepSize(1)).q, jog_world(robot, q, 1, -1, StepSize(1)).q)
    with pytest.raises(ValueError):
        jog(robot, q, "tool", 0, 1, StepSize(1))  # type: ignore[arg-type]
    with pytest.raises(ValueError):
        jog(robot, q, "joint", 0, 2, StepSize(1))


# ------------------------------------------------------------------ hand, motion helpers
@SETTINGS
@given(st.data())
def test_hand_switch_keeps_the_pose_and_changes_the_elbow(robot, data):
    q = data.draw(joints_within(robot))
    assume(abs(math.sin(q[1])) > 0.05)
    result = switch_hand(robot, q)
    if not result.moved:
        assert "cannot reach" in result.message
        return
    assert robot.hand_of(result.q) != robot.hand_of(q)
    diff = robot.fk(result.q) - robot.fk(q)
    diff[3] = math.remainder(diff[3], 2 * math.pi)
    np.testing.assert_allclose(diff, 0.0, atol=1e-9)
    assert robot.within_limits(result.q)


def test_hand_switch_at_home_mirrors_the_elbow(robot):
    result = switch_hand(robot, robot.home())
    assert result.complete
    assert result.q[1] == pytest.approx(-math.pi / 2)


def test_hand_switch_stretched_arm_says_so(robot):
    result = switch_hand(robot, np.array([0.3, 0.0, 0.0, 0.0]))
    assert not result.moved and "stretched" in result.message


def test_interpolation_goes_from_start_to_goal_smoothly(robot):
    a, b = robot.home(), robot.home() + np.array([0.5, -0.3, 0.1, 1.0])
    np.testing.assert_allclose(interpolate_joints(a, b, 0.0), a)
    np.testing.assert_allclose(interpolate_joints(a, b, 1.0), b)
    np.testing.assert_allclose(interpolate_joints(a, b, 0.5), (a + b) / 2)
    early = interpolate_joints(a, b, 0.05) - a
    assert np.linalg.norm(early) < 0.05 * np.linalg.norm(b - a)   # eased: slow start


def test_limit_fractions(robot):
    np.testing.assert_allclose(limit_fractions(robot, robot.q_lower), 0.0)
    np.testing.assert_allclose(limit_fractions(robot, robot.q_upper), 1.0)
    np.testing.assert_allclose(limit_fractions(robot, (robot.q_lower + robot.q_upper) / 2), 0.5)


def test_point_from_q_and_back(robot):
    q = np.array([0.4, -1.0, 0.12, 0.7])
    point = point_from_q(robot, q)
    assert point.hand == "left"
    assert point.x == round(point.x, 3)
    q_back = q_for_point(robot, point, q)
    np.testing.assert_allclose(q_back, q, atol=1e-4)


# ------------------------------------------------------------------ the point book
def pt(x: float, hand: str | None = "right") -> Point:
    return Point(x, 0.0, 200.0, 0.0, hand)  # type: ignore[arg-type]


def test_point_book_operations():
    book = PointBook()
    assert book.default_name() == "P1"
    book.record("P1", pt(300))
    book.record("pick", pt(310))
    assert book.default_name() == "P2"
    assert book.modified
    with pytest.raises(TeachError, match="exists already"):
        book.record("p1", pt(1))
    book.record("p1", pt(320), overwrite=True)
    assert book.names() == ["P1", "pick"] and book["P1"].x == 320
    assert book.rename("P1", "start") == "start"
    assert book.names() == ["start", "pick"]
    with pytest.raises(TeachError, match="exists already"):
        book.rename("start", "PICK")
    with pytest.raises(TeachError, match="cannot name a point"):
        book.record("3abc", pt(1))
    with pytest.raises(TeachError, match="keyword"):
        book.record("move", pt(1))
    book.delete("PICK")
    assert book.names() == ["start"]
    with pytest.raises(TeachError, match="no point named"):
        book.delete("pick")
    book.mark_saved()
    assert not book.modified
    book.rename("start", "START")
    assert book.modified


# ------------------------------------------------------------------ merging
def test_merge_takes_each_sides_own_changes():
    base = {"P1": pt(1), "P2": pt(2), "P3": pt(3)}
    ours = {"P1": pt(10), "P2": pt(2), "P3": pt(3), "mine": pt(4)}
    theirs = {"P1": pt(1), "P3": pt(3), "yours": pt(5)}        # they deleted P2, added yours
    result = merge_points(base, ours, theirs)
    assert result.points == {"P1": pt(10), "P3": pt(3), "mine": pt(4), "yours": pt(5)}
    assert result.removed == ["P2"] and result.added == ["yours"] and not result.conflicts


def test_merge_conflict_keeps_both_versions():
    base = {"P3": pt(3), "P3_theirs": pt(9)}
    ours = {"P3": pt(30), "P3_theirs": pt(9)}
    theirs = {"P3": pt(31), "P3_theirs": pt(9)}
    result = merge_points(base, ours, theirs)
    assert result.points["P3"] == pt(30)
    assert result.points["P3_theirs2"] == pt(31)
    assert [c.theirs_name for c in result.conflicts] == ["P3_theirs2"]
    assert "P3" in result.summary()


def test_merge_delete_against_change_keeps_the_change():
    base = {"A": pt(1), "B": pt(2)}
    result = merge_points(base, {"B": pt(20)}, {"A": pt(11)})   # each deleted what the other changed
    assert result.points == {"B": pt(20), "A": pt(11)}
    assert len(result.conflicts) == 2


names = st.sampled_from(["P1", "P2", "P3", "P4", "pick"])
tables = st.dictionaries(names, st.integers(0, 3).map(lambda v: pt(float(v))), max_size=5)


@SETTINGS
@given(tables, tables, tables)
def test_merge_loses_nothing_either_side_taught(base, ours, theirs):
    merged = merge_points(base, ours, theirs).points
    values = list(merged.values())
    for side in (ours, theirs):
        for name, point in side.items():
            if name not in base or not same_point(base[name], point):
                assert any(same_point(point, v) for v in values), (name, point)
    assert len({n.upper() for n in merged}) == len(merged)


@SETTINGS
@given(tables, tables)
def test_merge_with_an_unchanged_side_is_the_other_side(base, changed):
    assert merge_points(base, changed, base).points == changed
    assert merge_points(base, base, changed).points == changed


# ------------------------------------------------------------------ the points file
def test_points_file_round_trip_in_the_language_format(tmp_path, robot):
    path = tmp_path / "points.yaml"
    points = PointsFile(path)
    assert len(points.book) == 0 and not points.changed_on_disk()
    points.book.record("P1", point_from_q(robot, robot.home()))
    points.save()
    assert not points.book.modified
    text = path.read_text()
    assert "format: scara-points/1" in text
    loaded = load_points(path)
    assert list(loaded) == ["P1"] and loaded["P1"].x == pytest.approx(325.0)
    assert loaded["P1"].hand == "right"


def test_concurrent_edits_are_detected_and_merged(tmp_path):
    path = tmp_path / "points.yaml"
    save_points(path, {"P1": pt(1), "P2": pt(2)})
    alice, bob = PointsFile(path), PointsFile(path)
    alice.book.record("A1", pt(100))
    alice.save()
    bob.book.record("B1", pt(200))
    bob.book.record("P2", pt(22), overwrite=True)
    assert bob.changed_on_disk()
    with pytest.raises(PointsChangedOnDisk):
        bob.save()
    assert "A1" in load_points(path)               # Alice's save survived the refused save
    result = bob.merge()
    assert result.added == ["A1"] and not result.conflicts
    bob.save()
    final = load_points(path)
    assert set(final) == {"P1", "P2", "A1", "B1"} and final["P2"].x == 22
    assert alice.changed_on_disk()
    alice.load()
    assert set(alice.book.names()) == set(final)


def test_rewriting_the_same_content_is_not_a_change(tmp_path):
    path = tmp_path / "points.yaml"
    save_points(path, {"P1": pt(1)})
    points = PointsFile(path)
    save_points(path, {"P1": pt(1)})
    assert not points.changed_on_disk()
    path.write_text(path.read_text().replace("x: 1.0", "x: 2.0"))
    assert points.changed_on_disk()
    assert load_points_text(path.read_text())["P1"].x == 2.0


def test_point_list_keeps_long_names_apart():
    from scara_tui.language.points import Point
    from scara_tui.tui.widgets.point_list import MAX_NAME_WIDTH, point_line

    names = ["pallet_row_end", "pallet_col_end", "pallet_first"]
    shown = [point_line(n, Point(1.0, 2.0, 3.0, 4.0, "right"), MAX_NAME_WIDTH).plain.split(" ")[0] for n in names]
    assert len(set(shown)) == 3                      # the ends, where these names differ, are kept
    assert all(len(s) <= MAX_NAME_WIDTH for s in shown)

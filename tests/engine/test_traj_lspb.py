"""LSPB building blocks: 1-D trapezoids, merged pieces, Craig's via-point timing (no robot)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from scara_tui.engine.trajectory.errors import MotionArgumentError
from scara_tui.engine.trajectory.piecewise import Piecewise, join, merge
from scara_tui.engine.trajectory.trapezoid import fastest_trapezoid, stretched_trapezoid
from scara_tui.engine.trajectory.via_path import plan_via_path

GROUPS = ((0, 1, 2), (3,))

distances = st.floats(-2.0, 2.0).filter(lambda d: abs(d) > 1e-6)
limits = st.floats(0.05, 10.0)


def piece_ends(pw: Piecewise):
    """Value and rate at the left end of each piece and at the right end of each piece."""
    c = pw.coef
    dt = np.diff(pw.breaks)[:, None]
    left_v, left_r = c[:, 0], c[:, 1]
    right_v = c[:, 0] + c[:, 1] * dt + c[:, 2] * dt * dt
    right_r = c[:, 1] + 2 * c[:, 2] * dt
    return left_v, left_r, right_v, right_r


def assert_c1(pw: Piecewise, atol: float = 1e-9) -> None:
    """Value and first derivative continuous across every piece boundary."""
    lv, lr, rv, rr = piece_ends(pw)
    np.testing.assert_allclose(rv[:-1], lv[1:], atol=atol)
    np.testing.assert_allclose(rr[:-1], lr[1:], atol=atol)


# ------------------------------------------------------------------------ trapezoids
@given(distances, limits, limits)
def test_fastest_trapezoid_closed_form(d, v, a):
    prof = fastest_trapezoid(d, v, a)
    if abs(d) <= v * v / a:       # never reaches v: triangle, T = 2·sqrt(d/a)
        assert prof.duration == pytest.approx(2 * math.sqrt(abs(d) / a))
        assert prof.speed <= v * (1 + 1e-12)
    else:                         # T = d/v + v/a
        assert prof.duration == pytest.approx(abs(d) / v + v / a)
        assert prof.speed == pytest.approx(v)
    assert prof.accel == pytest.approx(a)
    pw = prof.piecewise(0.3)
    val, rate, acc = pw.evaluate([0.0, prof.duration])
    np.testing.assert_allclose(val[:, 0], [0.3, 0.3 + d], atol=1e-12)
    np.testing.assert_allclose(rate[:, 0], [0.0, 0.0], atol=1e-9 * max(1, v))
    assert_c1(pw)


@given(distances, limits, limits, st.floats(1.0, 5.0), st.one_of(st.none(), st.floats(0.0, 3.0)))
def test_stretched_trapezoid_takes_the_time_within_limits(d, v, a, factor, preferred):
    fastest = fastest_trapezoid(d, v, a)
    duration = fastest.duration * factor
    prof = stretched_trapezoid(d, v, a, duration, preferred_blend=preferred)
    assert prof.duration == duration
    assert prof.speed <= v * (1 + 1e-9)
    assert prof.accel <= a * (1 + 1e-9)
    pw = prof.piecewise(-1.0)
    t = np.linspace(0, duration, 501)
    val, rate, acc = pw.evaluate(t)
    assert val[-1, 0] == pytest.approx(-1.0 + d, abs=1e-12)
    assert np.all(np.abs(rate) <= v * (1 + 1e-9))
    assert np.all(np.abs(acc) <= a * (1 + 1e-9))
    assert_c1(pw)


@given(distances, limits, limits, st.floats(0.0, 1.0))
def test_time_to_cover_inverts_distance_at(d, v, a, fraction):
    prof = fastest_trapezoid(d, v, a)
    t = prof.time_to_cover(abs(d) * fraction)
    assert prof.distance_at(t) == pytest.approx(abs(d) * fraction, abs=1e-9)
    pw = prof.piecewise(0.0)
    assert abs(pw.evaluate([t])[0][0, 0]) == pytest.approx(abs(d) * fraction, abs=1e-9)


# -------------------------------------------------------------------- merging pieces
@settings(max_examples=50)
@given(st.lists(st.tuples(distances, st.floats(0.0, 0.5)), min_size=1, max_size=4))
def test_merge_evaluates_each_part_at_its_offset(parts_spec):
    parts, singles = [], []
    for col, (d, offset) in enumerate(parts_spec):
        pw = fastest_trapezoid(d, 1.0, 3.0).piecewise(float(col))
        parts.append((pw, offset, [col]))
        singles.append((pw, offset))
    merged = merge(parts, len(parts))
    t = np.linspace(-0.1, merged.duration + 0.1, 777)
    mv, mr, ma = merged.evaluate(t)
    for col, (pw, offset) in enumerate(singles):
        v, r, a = pw.evaluate(t - offset)
        inside = (t >= 0) & (t <= merged.duration)
        np.testing.assert_allclose(mv[:, col], v[:, 0], atol=1e-12)
        np.testing.assert_allclose(mr[inside, col], r[inside, 0], atol=1e-9)
    assert_c1(merged)


def test_join_puts_pieces_end_to_end():
    a = fastest_trapezoid(1.0, 1.0, 1.0).piecewise(0.0)
    hold = Piecewise.constant([1.0], 0.5)
    b = fastest_trapezoid(-1.0, 1.0, 1.0).piecewise(1.0)
    joined = join([a, hold, b])
    assert joined.duration == pytest.approx(a.duration + 0.5 + b.duration)
    v, r, _ = joined.evaluate([a.duration + 0.25, joined.duration])
    np.testing.assert_allclose(v[:, 0], [1.0, 0.0], atol=1e-12)
    assert_c1(joined)


def test_piecewise_is_immutable():
    pw = Piecewise.constant([1.0, 2.0], 1.0)
    with pytest.raises(AttributeError):
        pw.breaks = np.zeros(2)
    with pytest.raises(ValueError):
        pw.coef[0, 0, 0] = 5.0


# ---------------------------------------------------------------- via-point LSPB paths
points_4d = st.lists(st.tuples(*[st.floats(-1.0, 1.0)] * 3, st.floats(-3.0, 3.0)),
                     min_size=2, max_size=6)


def distinct(points: np.ndarray) -> bool:
    return bool(np.all(np.linalg.norm(np.diff(points, axis=0), axis=1) > 1e-3))


def sampled(plan, n=4001):
    t = np.linspace(0.0, plan.duration, n)
    return (t, *plan.piecewise().evaluate(t))


@settings(max_examples=150)
@given(points_4d, st.floats(0.05, 2.0), st.floats(0.1, 10.0), st.floats(0.2, 5.0), st.floats(0.5, 20.0))
def test_via_path_limits_continuity_and_rest(points, speed, accel, roll_speed, roll_accel):
    x = np.array(points)
    assume(distinct(x))
    plan = plan_via_path(x, GROUPS, [speed, roll_speed], [accel, roll_accel])
    pw = plan.piecewise()
    assert_c1(pw, atol=1e-9)
    # accelerations: per-piece constant, within the limits of each group's norm
    acc = 2 * pw.coef[:, 2]
    assert np.all(np.linalg.norm(acc[:, :3], axis=1) <= accel * (1 + 1e-9))
    assert np.all(np.abs(acc[:, 3]) <= roll_accel * (1 + 1e-9))
    t, val, rate, _ = sampled(plan)
    assert np.all(np.linalg.norm(rate[:, :3], axis=1) <= speed * (1 + 1e-9))
    assert np.all(np.abs(rate[:, 3]) <= roll_speed * (1 + 1e-9))
    np.testing.assert_allclose(val[0], x[0], atol=1e-12)
    np.testing.assert_allclose(val[-1], x[-1], atol=1e-9)
    np.testing.assert_allclose(rate[[0, -1]], 0.0, atol=1e-9)


@settings(max_examples=150)
@given(points_4d, st.floats(0.05, 2.0), st.floats(0.1, 10.0))
def test_via_path_straight_portions_lie_on_the_via_lines(points, speed, accel):
    x = np.array(points)
    assume(distinct(x))
    plan = plan_via_path(x, GROUPS, [speed, 2.0], [accel, 8.0])
    pw = plan.piecewise()
    for k in range(len(x) - 1):
        begin = plan.centres[k] + plan.blends[k] / 2
        end = plan.centres[k + 1] - plan.blends[k + 1] / 2
        if end - begin < 1e-9:
            continue
        t = np.linspace(begin, end, 50)
        val = pw.evaluate(t)[0]
        direction = x[k + 1] - x[k]
        s = (val - x[k]) @ direction / (direction @ direction)
        np.testing.assert_allclose(val, x[k] + s[:, None] * direction, atol=1e-9)
        # and the extended line passes through each via point at the blend centres
        assert s.min() >= -1e-9 and s.max() <= 1 + 1e-9


@settings(max_examples=100)
@given(points_4d, st.floats(0.05, 2.0), st.floats(0.1, 10.0))
def test_speed_limited_legs_are_timed_by_the_slower_group(points, speed, accel):
    x = np.array(points)
    assume(distinct(x))
    roll_speed = 1.5
    plan = plan_via_path(x, GROUPS, [speed, roll_speed], [accel, 10.0])
    legs = np.diff(plan.centres)
    wanted = np.maximum(np.linalg.norm(np.diff(x[:, :3], axis=0), axis=1) / speed,
                        np.abs(np.diff(x[:, 3])) / roll_speed)
    # never faster than the slower group allows; only stretched where blends would overlap
    assert np.all(legs >= wanted * (1 - 1e-12))
    linear = legs - (plan.blends[:-1] + plan.blends[1:]) / 2
    assert np.all(linear >= -1e-12)
    stretched = legs > wanted * (1 + 1e-9)
    # a stretched leg is never left longer than needed when it is the only one
    if len(x) == 2 and stretched[0]:
        assert linear[0] == pytest.approx(0.0, abs=1e-9 * legs[0])


@given(st.floats(0.01, 2.0), st.floats(0.05, 2.0), st.floats(0.1, 10.0))
def test_two_points_take_the_minimum_time_trapezoid(length, speed, accel):
    x = np.array([[0.0, 0, 0, 0], [length * 0.6, -length * 0.8, 0, 0]])
    plan = plan_via_path(x, GROUPS, [speed, 1.0], [accel, 10.0])
    assert plan.duration == pytest.approx(fastest_trapezoid(length, speed, accel).duration, rel=1e-9)


def craig_1d(theta, td, acc):
    """Craig (Introduction to Robotics, 3rd ed., eqs. 7.24-7.31), written out independently."""
    n = len(theta)
    sgn = np.sign
    t = np.zeros(n)
    v = np.zeros(n - 1)
    a1 = sgn(theta[1] - theta[0]) * acc
    t[0] = td[0] - math.sqrt(td[0] ** 2 - 2 * (theta[1] - theta[0]) / a1)
    v[0] = (theta[1] - theta[0]) / (td[0] - t[0] / 2)
    an = sgn(theta[-2] - theta[-1]) * acc
    t[-1] = td[-1] - math.sqrt(td[-1] ** 2 + 2 * (theta[-1] - theta[-2]) / an)
    v[-1] = (theta[-1] - theta[-2]) / (td[-1] - t[-1] / 2)
    for j in range(1, n - 2):
        v[j] = (theta[j + 1] - theta[j]) / td[j]
    for k in range(1, n - 1):
        ak = sgn(v[k] - v[k - 1]) * acc
        t[k] = (v[k] - v[k - 1]) / ak if ak else 0.0
    return t, v


@pytest.mark.parametrize("theta,td,acc", [
    ([10.0, 35.0, 25.0, 10.0], [2.0, 1.0, 3.0], 50.0),
    ([0.0, 1.0, 3.0, 3.5, 2.0], [1.5, 1.0, 1.0, 2.0], 8.0),
])
def test_given_durations_match_craigs_equations(theta, td, acc):
    x = np.zeros((len(theta), 4))
    x[:, 0] = theta
    plan = plan_via_path(x, ((0,), (1, 2, 3)), [1.0, 1.0], [acc, 1.0], durations=td)
    t_ref, v_ref = craig_1d(np.array(theta), td, acc)
    np.testing.assert_allclose(plan.blends, t_ref, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(plan.velocities[:, 0], v_ref, rtol=1e-9)
    np.testing.assert_allclose(plan.via_times, np.concatenate([[0], np.cumsum(td)]))
    val = plan.piecewise().evaluate([0.0, sum(td)])[0]
    np.testing.assert_allclose(val[:, 0], [theta[0], theta[-1]], atol=1e-9)


def test_single_segment_with_duration_is_a_symmetric_trapezoid():
    x = np.array([[0.0, 0, 0, 0], [0.3, 0.4, 0, 0]])          # 0.5 m
    plan = plan_via_path(x, GROUPS, [1, 1], [2.0, 1.0], durations=[1.5])
    tb = plan.blends[0]
    assert plan.blends[1] == pytest.approx(tb)
    assert tb * (1.5 - tb) == pytest.approx(0.5 / 2.0)       # t_b (T − t_b) = d / a
    assert plan.duration == pytest.approx(1.5)


def test_durations_too_short_are_refused():
    x = np.array([[0.0, 0, 0, 0], [1.0, 0, 0, 0], [1.0, 1.0, 0, 0]])
    with pytest.raises(MotionArgumentError, match="too short"):
        plan_via_path(x, GROUPS, [1, 1], [0.5, 1.0], durations=[0.5, 5.0])
    with pytest.raises(MotionArgumentError, match="positive"):
        plan_via_path(x, GROUPS, [1, 1], [0.5, 1.0], durations=[1.0, -1.0])


def test_blend_time_is_a_lower_bound():
    x = np.array([[0.0, 0, 0, 0], [0.2, 0, 0, 0], [0.2, 0.2, 0, 0]])
    plan = plan_via_path(x, GROUPS, [0.1, 1.0], [10.0, 10.0], blend_time=0.3)
    assert np.all(plan.blends >= 0.3 - 1e-12)

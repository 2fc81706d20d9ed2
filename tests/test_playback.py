"""Playback model: the time cursor of the PROGRAM screen."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.runs.playback import MAX_SPEED, MIN_SPEED, Marker, Playback


def make(n: int = 1001, dt: float = 1e-3, segments: int = 4, labels=None) -> Playback:
    t = np.arange(n) * dt
    seg = np.minimum((np.arange(n) * segments) // n, segments - 1)
    return Playback(t, seg, labels if labels is not None else [10 * (k + 1) for k in range(segments)])


@st.composite
def playbacks(draw):
    n = draw(st.integers(1, 3000))
    dt = draw(st.sampled_from([1e-4, 1e-3, 2e-3, 1e-2, 0.05]))
    cuts = sorted(draw(st.lists(st.integers(0, n), max_size=6)))
    seg = np.searchsorted(np.array(cuts), np.arange(n), side="right")
    labels = draw(st.lists(st.integers(1, 99), min_size=int(seg.max()) + 1, max_size=int(seg.max()) + 1))
    return Playback(np.arange(n) * dt, seg, labels)


actions = st.lists(st.one_of(
    st.tuples(st.just("tick"), st.floats(-1.0, 5.0, allow_nan=False)),
    st.tuples(st.just("seek"), st.floats(-1e3, 1e3, allow_nan=False)),
    st.tuples(st.just("fraction"), st.floats(-2.0, 3.0, allow_nan=False)),
    st.tuples(st.just("step"), st.integers(-50, 50)),
    st.tuples(st.just("speed"), st.floats(-100.0, 100.0, allow_nan=False)),
    st.tuples(st.just("faster"), st.none()),
    st.tuples(st.just("slower"), st.none()),
    st.tuples(st.just("play"), st.none()),
    st.tuples(st.just("toggle"), st.none()),
), max_size=40)


@settings(max_examples=150, deadline=None)
@given(playbacks(), actions)
def test_time_always_within_the_run_and_speed_within_bounds(pb, steps):
    for name, arg in steps:
        if name == "tick":
            pb.tick(arg)
        elif name == "seek":
            pb.seek(arg)
        elif name == "fraction":
            pb.seek_fraction(arg)
        elif name == "step":
            pb.step(arg)
        elif name == "speed":
            pb.set_speed(arg)
        else:
            getattr(pb, name)()
        assert pb.start <= pb.time <= pb.end
        assert 0.0 <= pb.fraction <= 1.0
        assert MIN_SPEED <= pb.speed <= MAX_SPEED
        assert 0 <= pb.index < pb.t.size
        assert pb.t[pb.index] <= pb.time + 1e-12


@settings(max_examples=150, deadline=None)
@given(playbacks(), st.floats(0.0, 1.0), st.integers(1, 5))
def test_step_forward_then_back_returns_to_the_same_index(pb, fraction, frames):
    pb.seek_fraction(fraction)
    pb.seek_index(pb.index)          # stand on a sample
    start = pb.index
    if start + frames * pb.frame_stride > pb.t.size - 1:
        frames = (pb.t.size - 1 - start) // pb.frame_stride
    pb.step(frames)
    assert pb.index == start + frames * pb.frame_stride
    pb.step(-frames)
    assert pb.index == start


@settings(max_examples=150, deadline=None)
@given(playbacks(), st.lists(st.floats(-1.0, 200.0, allow_nan=False), min_size=2, max_size=30))
def test_segment_mapping_is_monotone_in_time_and_line_is_its_label(pb, times):
    times = sorted(times)
    segs = [pb.segment_at(t) for t in times]
    assert segs == sorted(segs)
    for t, s in zip(times, segs):
        assert pb.line_at(t) == pb.labels[s]


def test_frame_stride_gives_the_frame_rate_whatever_the_step():
    for dt in (1e-4, 1e-3, 5e-3):
        pb = Playback(np.arange(int(2.0 / dt) + 1) * dt, frame_rate=25.0)
        assert pb.frame_stride * dt == pytest.approx(1 / 25.0, rel=0.05)
    coarse = Playback(np.arange(11) * 0.1)
    assert coarse.frame_stride == 1


def test_tick_advances_by_wall_time_times_speed_and_stops_at_the_end():
    pb = make()                            # 1 s long
    pb.play()
    pb.tick(0.04)
    assert pb.time == pytest.approx(0.04)
    pb.set_speed(0.1)
    pb.tick(0.1)
    assert pb.time == pytest.approx(0.05)
    pb.set_speed(10)
    pb.tick(0.2)
    assert pb.at_end and not pb.playing
    assert pb.time == pb.end
    pb.play()                              # from the end: starts again
    assert pb.time == pb.start and pb.playing


def test_paused_tick_does_not_move():
    pb = make()
    pb.seek(0.3)
    assert pb.tick(0.2) == []
    assert pb.time == pytest.approx(0.3)


def test_speed_ladder_is_monotone_and_bounded():
    pb = make()
    seen = [pb.speed]
    for _ in range(20):
        seen.append(pb.faster())
    assert seen == sorted(seen) and seen[-1] == MAX_SPEED
    down = [pb.speed]
    for _ in range(20):
        down.append(pb.slower())
    assert down == sorted(down, reverse=True) and down[-1] == MIN_SPEED


def test_lines_follow_segment_labels_during_playback():
    pb = make(labels=[3, 5, 5, 9])
    pb.play()
    lines = []
    while pb.playing:
        pb.tick(0.04)
        lines.append(pb.line)
    assert set(lines) == {3, 5, 9}
    assert lines[-1] == 9
    assert pb.first_time_of_line(5) == pytest.approx(0.251, abs=2e-3)
    assert pb.first_time_of_line(42) is None


def test_markers_are_reported_once_when_passed():
    t = np.arange(1001) * 1e-3
    marks = [Marker(0.0, "display", "start"), Marker(0.5, "display", "half"), Marker(1.0, "print", "end")]
    pb = Playback(t, markers=marks)
    pb.play()
    passed = []
    while pb.playing:
        passed.extend(pb.tick(0.04))
    assert [m.text for m in passed] == ["start", "half", "end"]


def test_trace_indices_are_thinned_and_end_at_the_cursor():
    pb = make(n=5001)
    pb.seek(3.0e-3 * 1000)
    idx = pb.trace_indices(max_points=100)
    assert len(idx) <= 100
    assert idx[0] == 0 and idx[-1] == pb.index
    assert np.all(np.diff(idx) > 0)
    assert list(make(n=10).trace_indices(upto=5)) == [0, 1, 2, 3, 4, 5]


def test_invalid_inputs_are_refused():
    with pytest.raises(ValueError):
        Playback([])
    with pytest.raises(ValueError):
        Playback([0.0, 1.0, 0.5])
    with pytest.raises(ValueError):
        Playback([0.0, 1.0], [0])


def test_single_sample_run_never_plays():
    pb = Playback([0.0])
    pb.play()
    assert not pb.playing
    pb.step(3)
    assert pb.index == 0 and pb.time == 0.0


class HandClock:
    """A clock the test moves: the animation advances exactly as far as it says."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


@settings(max_examples=60, deadline=None)
@given(advances=st.lists(st.floats(0.0, 0.05, allow_nan=False), min_size=1, max_size=60),
       speed=st.sampled_from([0.1, 0.5, 1.0, 2.0, 10.0]))
def test_a_hand_driven_clock_moves_the_animation_by_what_it_advanced(advances, speed):
    clock = HandClock()
    pb = Playback(np.arange(5001) * 1e-3, clock=clock)
    pb.set_speed(speed)
    pb.play()
    expected = 0.0
    for step in advances:
        clock.now += step
        pb.tick()
        expected = min(expected + step * pb.speed, pb.end)
        assert pb.time == pytest.approx(expected, abs=1e-3)


def test_a_marker_at_the_start_is_reported_once_when_ticks_do_not_move():
    clock = HandClock()
    pb = Playback(np.arange(1001) * 1e-3, markers=[Marker(0.0, "display", "start")], clock=clock)
    pb.play()
    passed = []
    for _ in range(5):                       # the clock has not moved on: nothing passes
        passed.extend(pb.tick())
    clock.now += 0.1
    passed.extend(pb.tick())
    for _ in range(5):
        passed.extend(pb.tick())
    assert [m.text for m in passed] == ["start"]

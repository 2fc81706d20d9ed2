"""EVALUATE's Textual-free logic: series, units, windows, decimation, tables, saved runs."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.engine import load_robot
from scara_tui.engine.control import ControllerConfig
from scara_tui.engine.evaluate import evaluate
from scara_tui.engine.result import Event, SimulationResult
from scara_tui.language.diagnostics import Diagnostic
from scara_tui.runs.evaluation_view import (
    ACTUAL,
    COMMANDED,
    DESIRED,
    EFFORT,
    LIMIT,
    OUTLINE,
    VIA,
    RunView,
    TimeWindow,
    comparison_rows,
    decimate,
    deviation_plot,
    event_rows,
    export_stem,
    height_plot,
    joint_plot,
    parse_time_range,
    path_plot,
    run_view,
    summary_rows,
    via_points,
    window_indices,
)
from scara_tui.runs.record import RunRecord
from scara_tui.runs.saved import export_run, load_run
from scara_tui.tui.widgets.plots import square_ranges
from scara_tui.workspace.folder import Workspace

ROBOT = load_robot()


def synthetic_result(n: int = 401, duration: float = 2.0, lag: float = 0.01) -> SimulationResult:
    """A made-up run: sinusoidal joints, the actual lagging; two segments; one saturation."""
    t = np.linspace(0.0, duration, n)
    base = ROBOT.home()
    amplitude = np.array([0.5, -0.4, 0.05, 1.0])
    q_d = base + amplitude * np.sin(t)[:, None]
    q = base + amplitude * np.sin(t - lag)[:, None]
    qd_d = amplitude * np.cos(t)[:, None]
    qd = amplitude * np.cos(t - lag)[:, None]
    tau = np.column_stack([60 * np.sin(3 * t), 10 * np.cos(t), 30 + 0 * t, 0.5 * t])
    x_d = ROBOT.fk(q_d)
    x = ROBOT.fk(q)
    segment = (t >= duration / 2).astype(np.int64)
    events = (Event(float(t[n // 2 + 5]), "saturation", 0, "joint 1 effort clipped", 1, float(t[n // 2 + 9])),)
    return SimulationResult(t=t, q_d=q_d, qd_d=qd_d, qdd_d=np.zeros_like(q_d), q=q, qd=qd, tau=tau,
                            x_d=x_d, x=x, segment=segment, events=events, robot=ROBOT,
                            controller=ControllerConfig(), dt=float(t[1] - t[0]))


def make_view(**kwargs) -> RunView:
    result = synthetic_result(**kwargs)
    return RunView("demo.prg #1 (ideal)", result, evaluate(result), segment_lines=(7, 9))


# ------------------------------------------------------------------- series
def test_joint_position_series_are_the_run_in_degrees_and_mm():
    view = make_view()
    window = TimeWindow.full(view.duration)
    for joint, scale in ((0, 180 / math.pi), (2, 1000.0)):
        plot = joint_plot(view, joint, "position", window)
        desired, actual = plot.series
        assert (desired.role, actual.role) == (DESIRED, ACTUAL)
        np.testing.assert_allclose(desired.y, view.result.q_d[:, joint] * scale)
        np.testing.assert_allclose(actual.y, view.result.q[:, joint] * scale)
        assert plot.y_label == ("deg" if joint == 0 else "mm")


def test_error_is_desired_minus_actual_and_effort_has_its_limits():
    view = make_view()
    window = TimeWindow.full(view.duration)
    [error] = joint_plot(view, 1, "error", window).series
    np.testing.assert_allclose(error.y, np.degrees(view.result.q_d[:, 1] - view.result.q[:, 1]))
    effort = joint_plot(view, 0, "effort", window)
    limits = [s for s in effort.series if s.role == LIMIT]
    assert sorted(float(s.y[0]) for s in limits) == [-ROBOT.effort_max[0], ROBOT.effort_max[0]]
    assert "N·m" in effort.title and "N" in joint_plot(view, 2, "effort", window).title


def test_effort_plot_shows_the_commanded_effort_against_the_clipped_one():
    result = synthetic_result()
    limit = ROBOT.effort_max
    commanded = result.tau * 3.0                     # the controller asked for three times as much
    applied = np.clip(commanded, -limit, limit)
    clipped = dataclasses.replace(result, tau=applied, tau_cmd=commanded)
    view = RunView("clipped", clipped, evaluate(clipped))
    window = TimeWindow.full(view.duration)
    plot = joint_plot(view, 0, "effort", window)
    roles = [s.role for s in plot.series]
    assert roles == [COMMANDED, EFFORT, LIMIT, LIMIT]
    asked, got = plot.series[0], plot.series[1]
    np.testing.assert_allclose(asked.y, commanded[:, 0])
    np.testing.assert_allclose(got.y, applied[:, 0])
    assert np.abs(got.y).max() <= limit[0] < np.abs(asked.y).max()
    assert sorted(float(s.y[0]) for s in plot.series[2:]) == [-limit[0], limit[0]]
    assert view.evaluation.peak_effort_pct[0] > 100.0
    # a run without the commanded effort recorded draws the applied one only
    assert COMMANDED not in [s.role for s in joint_plot(make_view(), 0, "effort", window).series]


def test_a_diverged_run_says_when_in_the_summary_and_the_comparison():
    result = synthetic_result()
    q, x = result.q.copy(), result.x.copy()
    q[300:] = x[300:] = np.nan                       # a batch row keeps running NaN after diverging
    diverged = dataclasses.replace(result, q=q, x=x)
    evaluation = evaluate(diverged)
    assert evaluation.diverged_at is not None
    view = RunView("diverged", diverged, evaluation)
    rows = {r.label: r for r in summary_rows(view)}
    assert rows["DIVERGED at"].value == pytest.approx(evaluation.diverged_at)
    assert f"{evaluation.diverged_at:.3f} s" in rows["DIVERGED at"].text
    assert "DIVERGED at" not in {r.label for r in summary_rows(make_view())}
    compared = {label: (ta, tb) for label, ta, tb, _delta in comparison_rows(make_view(), view)}
    assert compared["DIVERGED at"][0] == "—" and compared["DIVERGED at"][1] == rows["DIVERGED at"].text
    assert compared["cycle time"] == (f"{make_view().evaluation.cycle_time:.3f} s", rows["cycle time"].text)
    assert set(compared) == {r.label for r in summary_rows(view)}


def test_comparison_adds_the_second_run_labelled():
    a, b = make_view(), make_view(lag=0.05)
    plot = joint_plot(a, 0, "position", TimeWindow.full(a.duration), compare=b)
    assert [s.label for s in plot.series] == ["desired A", "actual A", "desired B", "actual B"]
    assert [s.run for s in plot.series] == [0, 0, 1, 1]


def test_world_plots_path_height_and_deviation():
    view = make_view()
    window = TimeWindow.full(view.duration)
    path = path_plot(view, window, reach_mm=600.0)
    desired = next(s for s in path.series if s.role == DESIRED)
    np.testing.assert_allclose(desired.x, view.result.x_d[:, 0] * 1000)
    np.testing.assert_allclose(desired.y, view.result.x_d[:, 1] * 1000)
    assert any(s.role == VIA and s.scatter for s in path.series)
    assert any(s.role == OUTLINE and s.label == "reach" for s in path.series)
    assert path.equal_aspect
    [dev] = deviation_plot(view, window).series
    expected = np.linalg.norm(view.result.x[:, :3] - view.result.x_d[:, :3], axis=1) * 1000
    np.testing.assert_allclose(dev.y, expected)
    assert dev.y.max() == pytest.approx(view.evaluation.path_deviation_max_mm)
    height = height_plot(view, window)
    np.testing.assert_allclose(height.series[0].y, view.result.x_d[:, 2] * 1000)


def test_via_points_are_segment_ends_unless_recorded():
    view = make_view()
    vias = via_points(view)
    assert vias.shape == (3, 3)                       # start, the segment change, the end
    np.testing.assert_allclose(vias[0], view.result.x_d[0, :3] * 1000)
    recorded = RunView(view.name, view.result, view.evaluation, via_points_mm=np.array([[1.0, 2.0, 3.0]]))
    np.testing.assert_allclose(via_points(recorded), [[1.0, 2.0, 3.0]])


def test_workcell_outlines_are_closed_polygons_around_each_object():
    from scara_tui.engine.workcell import load_workcell

    workcell = load_workcell(None)
    view = make_view()
    outlines = [s for s in path_plot(view, TimeWindow.full(2.0), workcell=workcell).series if s.role == OUTLINE]
    assert len(outlines) == len(workcell.objects)
    for series, obj in zip(outlines, workcell.objects):
        assert series.x[0] == pytest.approx(series.x[-1]) and series.y[0] == pytest.approx(series.y[-1])
        centre = np.array(obj.position[:2]) * 1000
        assert np.mean(series.x[:-1]) == pytest.approx(centre[0], abs=1e-6)
        assert np.mean(series.y[:-1]) == pytest.approx(centre[1], abs=1e-6)


# ------------------------------------------------------------------- window
def test_the_window_cuts_every_series():
    view = make_view()
    window = TimeWindow.full(view.duration).clipped(0.5, 1.0)
    for series in joint_plot(view, 0, "velocity", window).series:
        assert series.x[0] <= 0.5 <= series.x[1] and series.x[-2] <= 1.0 <= series.x[-1]
    assert joint_plot(view, 0, "velocity", window).x_range == (0.5, 1.0)


@settings(max_examples=150, deadline=None)
@given(duration=st.floats(0.01, 100), start=st.floats(-50, 150), span=st.floats(-10, 200),
       factor=st.floats(0.1, 10), shift=st.floats(-3, 3))
def test_windows_stay_inside_the_run(duration, start, span, factor, shift):
    window = TimeWindow.full(duration).clipped(start, start + span)
    for moved in (window, window.zoom(factor), window.pan(shift)):
        assert -1e-9 <= moved.start <= moved.end <= duration + 1e-9
        assert moved.span >= min(window.min_span(), duration) - 1e-9


@settings(max_examples=100, deadline=None)
@given(duration=st.floats(1, 100), a=st.floats(0.1, 0.4), b=st.floats(0.6, 0.9))
def test_zoom_in_then_out_returns_to_the_same_window(duration, a, b):
    window = TimeWindow.full(duration).clipped(a * duration, b * duration)
    back = window.zoom(2.0).zoom(0.5)
    assert back.start == pytest.approx(window.start) and back.end == pytest.approx(window.end)


def test_time_ranges_typed_by_people():
    assert parse_time_range("0.5-1.2", 3.0) == TimeWindow(0.5, 1.2, 3.0)
    assert parse_time_range(" 0.5 .. 1.2 s", 3.0) == TimeWindow(0.5, 1.2, 3.0)
    assert parse_time_range("1 9", 3.0).end == 3.0
    for bad in ("", "abc", "2-1", "5-6"):
        with pytest.raises(ValueError):
            parse_time_range(bad, 3.0)


@settings(max_examples=150, deadline=None)
@given(values=st.lists(st.floats(-1e6, 1e6), min_size=1, max_size=2000), buckets=st.integers(1, 300))
def test_decimation_keeps_every_extreme_and_only_real_points(values, buckets):
    y = np.array(values)
    x = np.arange(y.size, dtype=float)
    xs, ys = decimate(x, y, buckets)
    assert xs.size <= max(y.size, 2 * buckets + 2)
    assert ys.max() == y.max() and ys.min() == y.min()
    assert xs[0] == 0 and xs[-1] == y.size - 1
    assert np.all(np.diff(xs) > 0)
    np.testing.assert_array_equal(ys, y[xs.astype(int)])


def test_window_indices_cover_the_window():
    t = np.linspace(0, 1, 11)
    cut = window_indices(t, TimeWindow(0.25, 0.55, 1.0))
    assert t[cut][0] <= 0.25 and t[cut][-1] >= 0.55


@settings(max_examples=100, deadline=None)
@given(x0=st.floats(-1000, 1000), dx=st.floats(1, 2000), y0=st.floats(-1000, 1000),
       dy=st.floats(1, 2000), cols=st.integers(5, 200), rows=st.integers(3, 60))
def test_square_ranges_make_a_millimetre_equal_both_ways(x0, dx, y0, dy, cols, rows):
    (a0, a1), (b0, b1) = square_ranges((x0, x0 + dx), (y0, y0 + dy), cols, rows)
    assert a0 <= x0 + 1e-9 and a1 >= x0 + dx - 1e-9 and b0 <= y0 + 1e-9 and b1 >= y0 + dy - 1e-9
    assert (a1 - a0) / cols == pytest.approx((b1 - b0) / (2 * rows))


# ------------------------------------------------------------------- tables
def test_summary_rows_are_the_evaluation_in_people_units():
    view = make_view()
    rows = {r.label: r for r in summary_rows(view)}
    assert rows["cycle time"].value == pytest.approx(2.0)
    assert rows["θ1 max error"].value == pytest.approx(math.degrees(view.evaluation.position_error_max[0]))
    assert rows["d3 RMS error"].value == pytest.approx(view.evaluation.position_error_rms[2] * 1000)
    assert rows["θ1 peak effort"].value == pytest.approx(view.evaluation.peak_effort_pct[0])
    assert rows["violations"].value == 1
    assert "theta1 max error" in {r.label for r in summary_rows(view, ascii_only=True)}


def test_comparison_rows_give_b_minus_a():
    a, b = make_view(), make_view(lag=0.05)
    rows = {label: (ta, tb, delta) for label, ta, tb, delta in comparison_rows(a, b)}
    expected = math.degrees(b.evaluation.position_error_max[0] - a.evaluation.position_error_max[0])
    assert float(rows["θ1 max error"][2].split()[0]) == pytest.approx(expected, rel=1e-2)


def test_events_carry_their_program_line():
    view = make_view()
    [row] = event_rows(view)
    assert (row.kind, row.joint, row.line) == ("saturation", 1, 9)   # segment 1 -> line 9
    with_warning = RunView(view.name, view.result, view.evaluation, (7, 9),
                           warnings=(Diagnostic("demo.prg", 3, 0, "slow", severity="warning"),))
    rows = event_rows(with_warning)
    assert [r.kind for r in rows] == ["warning", "saturation"]
    assert (rows[0].line, rows[0].message) == (3, "slow")


def test_export_stem():
    assert export_stem("demo.prg #2 (payload unknown)") == "demo_2_payload_unknown"
    assert export_stem("???") == "run"


# --------------------------------------------------------------- saved runs
def test_exported_runs_load_back_with_the_same_series_and_figures(tmp_path):
    workspace = Workspace(tmp_path / "ws")
    result = synthetic_result()
    record = RunRecord("demo.prg #1 (ideal)", workspace.folder / "demo.prg", result, evaluate(result),
                       segment_lines=(7, 9))
    csv_path, json_path = export_run(record, workspace.results_folder, full_rate=True)
    again_csv, again_json = export_run(record, workspace.results_folder, full_rate=True)
    assert again_csv != csv_path and again_json.name == "demo_1_ideal-2.json"   # never overwrites
    loaded = load_run(json_path, workspace)
    assert loaded is not None and loaded.segment_lines == (7, 9)
    for name in ("t", "q_d", "q", "qd_d", "qd", "tau", "x_d", "x"):
        np.testing.assert_allclose(getattr(loaded.result, name), getattr(result, name), rtol=1e-7, atol=1e-9)
    np.testing.assert_array_equal(loaded.result.segment, result.segment)
    assert [e.kind for e in loaded.result.events] == ["saturation"]
    assert loaded.evaluation.path_deviation_max_mm == pytest.approx(record.evaluation.path_deviation_max_mm, rel=1e-6)
    assert load_run(csv_path, workspace) is None          # not a saved evaluation


def test_run_labels_say_a_shared_program_once():
    from scara_tui.tui.screens.evaluate import run_labels

    assert run_labels("demo.prg #1 (ideal)", None) == ("demo.prg (ideal)", "")
    assert run_labels("demo.prg #1 (ideal)", "demo.prg #3 (payload unknown, no H)") == (
        "ideal", "payload unknown, no H")
    assert run_labels("a.prg #1 (ideal)", "b.prg #2 (no G)") == ("a.prg (ideal)", "b.prg (no G)")
    assert run_labels("saved run [saved]", "demo.prg #2 (ideal)") == ("saved run [saved]", "demo.prg #2 (ideal)")


def test_start_of_a_run_is_described_from_its_record():
    from scara_tui.runs.record import RunStart

    assert RunStart((0, 0, 0, 0), (1, 2, 3, 4), "right", True).describe() == "HOME"
    assert RunStart((0, 0, 0, 0), (300, 200, 150, 45), "right", False).describe() == "X 300.0 Y 200.0 Z 150.0 U 45.0 (right)"
    record = RunRecord("r", None, synthetic_result(), evaluate(synthetic_result()))
    assert run_view(record).start == ""

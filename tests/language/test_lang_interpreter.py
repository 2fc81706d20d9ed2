"""Interpreter: each statement's effect on the plan, checked against geometry and timing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from scara_tui.engine import load_robot
from scara_tui.language.diagnostics import ProgramError
from scara_tui.language.interpreter import Interpreter
from scara_tui.language.limits import Limits
from scara_tui.language.points import Point, save_points

ROBOT = load_robot()
P1 = "P1 = XY(350, 100, 200, 0)\n"


def plan_of(text, **kwargs):
    return Interpreter(ROBOT, **kwargs).execute_program(text, "t.prg")


def error_of(text, **kwargs):
    with pytest.raises(ProgramError) as info:
        plan_of(text, **kwargs)
    return info.value.first


def samples(plan, n=2001):
    t = np.linspace(0.0, plan.duration, n)
    return plan.trajectory.sample(t)


def pose_mm(plan, t):
    return plan.trajectory.sample([t]).pose[0][:3] * 1000.0


def test_go_reaches_the_point_with_joint_interpolation():
    plan = plan_of(P1 + "GO P1")
    assert np.allclose(ROBOT.fk(plan.q_end)[:3] * 1000, [350, 100, 200], atol=1e-6)
    (segment,) = plan.trajectory.segments
    assert segment.kind == "joint" and segment.label == 2


def test_move_is_a_straight_line_and_ends_at_the_target():
    plan = plan_of(P1 + "GO P1\nMOVE P1 + XY(-100, -250, -50, 30)")
    move = [s for s in plan.trajectory.segments if s.label == 3]
    assert move and all(s.kind == "linear" for s in move)
    t = np.linspace(move[0].start, move[-1].end, 400)
    xyz = plan.trajectory.sample(t).pose[:, :3] * 1000.0
    a, b = np.array([350, 100, 200]), np.array([250, -150, 150])
    direction = (b - a) / np.linalg.norm(b - a)
    rel = xyz - a
    off_line = np.linalg.norm(rel - np.outer(rel @ direction, direction), axis=1)
    assert off_line.max() < 1e-6
    assert np.allclose(xyz[-1], b, atol=1e-6)
    assert math.degrees(ROBOT.fk(plan.q_end)[3]) == pytest.approx(30.0)


def test_move_through_via_points_does_not_stop_at_them():
    plan = plan_of(P1 + "GO P1\nMOVE P1 + X(60), P1 + X(60) + Y(-120), P1 + Y(-120)")
    linear = [s for s in plan.trajectory.segments if s.kind == "linear"]
    assert len(linear) == 3 and {s.label for s in linear} == {3}
    junctions = [s.end for s in linear[:-1]]
    speed = np.linalg.norm(plan.trajectory.sample(junctions).pose_d[:, :3], axis=1)
    assert np.all(speed > 0.01)
    assert np.allclose(ROBOT.fk(plan.q_end)[:3] * 1000, [350, -20, 200], atol=1e-6)


def _junction_speed(text):
    plan = plan_of(text)
    first_move = 1 + text.splitlines().index("MOVE P1 + X(80)")
    linear = [s for s in plan.trajectory.segments if s.kind == "linear"]
    first_end = max(s.end for s in linear if s.label == first_move)
    return plan, float(np.linalg.norm(plan.trajectory.sample([first_end]).pose_d[0, :3]))


def test_cp_on_blends_consecutive_moves_and_cp_off_stops():
    body = "GO P1\nMOVE P1 + X(80)\nMOVE P1 + X(80) + Y(-150)\n"
    blended, v_blend = _junction_speed(P1 + "CP ON\n" + body)
    stopped, v_stop = _junction_speed(P1 + body)
    assert v_stop < 1e-9 and v_blend > 0.02
    assert blended.duration < stopped.duration


def test_speeds_and_accels_bound_the_straight_line():
    plan = plan_of(P1 + "GO P1\nSPEEDS 100\nACCELS 500\nMOVE P1 + Y(-300)")
    move = [s for s in plan.trajectory.segments if s.kind == "linear"]
    t = np.linspace(move[0].start, move[-1].end, 3000)
    s = plan.trajectory.sample(t)
    speed = np.linalg.norm(s.pose_d[:, :3], axis=1) * 1000.0
    accel = np.linalg.norm(s.pose_dd[:, :3], axis=1) * 1000.0
    assert speed.max() == pytest.approx(100.0, rel=1e-6)
    assert accel.max() <= 500.0 * (1 + 1e-6)
    # Trapezoid: 300 mm at 100 mm/s with 500 mm/s² takes 300/100 + 100/500 s.
    assert move[-1].end - move[0].start == pytest.approx(3.2, rel=1e-6)


def test_speed_and_accel_percentages_scale_point_to_point_time():
    fast = plan_of(P1 + "SPEED 100\nACCEL 100\nGO P1").duration
    slow = plan_of(P1 + "SPEED 50\nACCEL 25\nGO P1").duration
    # Halving the speed and quartering the acceleration exactly doubles a trapezoid's time.
    assert slow == pytest.approx(2 * fast, rel=1e-9)


def test_jump_rises_to_limz_then_lands_on_the_target():
    plan = plan_of(P1 + "P2 = XY(300, -200, 150, 90)\nGO P1\nJUMP P2 LIMZ 320")
    jump = [s for s in plan.trajectory.segments if s.kind == "jump"]
    assert jump and jump[0].label == 4
    z = plan.trajectory.sample(np.linspace(jump[0].start, jump[0].end, 2001)).pose[:, 2] * 1000.0
    assert z.max() == pytest.approx(320.0, abs=1e-6)
    assert np.allclose(ROBOT.fk(plan.q_end)[:3] * 1000, [300, -200, 150], atol=1e-6)


def test_limz_statement_sets_the_default_clearance():
    plan = plan_of(P1 + "LIMZ 280\nGO P1\nJUMP P1 + Y(-200)")
    (jump,) = [s for s in plan.trajectory.segments if s.kind == "jump"]
    z = plan.trajectory.sample(np.linspace(jump.start, jump.end, 2001)).pose[:, 2] * 1000.0
    assert z.max() == pytest.approx(280.0, abs=1e-6)


def test_home_returns_to_the_home_configuration():
    plan = plan_of(P1 + "GO P1\nHOME")
    assert np.allclose(plan.q_end, ROBOT.home(), atol=1e-12)


def test_delay_holds_still_for_exactly_that_long():
    base = plan_of(P1 + "GO P1")
    plan = plan_of(P1 + "GO P1\nDELAY 0.75")
    assert plan.duration == pytest.approx(base.duration + 0.75, abs=1e-12)
    dwell = [s for s in plan.trajectory.segments if s.kind == "dwell"][0]
    q = plan.trajectory.sample(np.linspace(dwell.start, dwell.end, 20)).q
    assert np.ptp(q, axis=0).max() == 0.0


def test_print_logs_text_and_values_at_the_current_time():
    plan = plan_of(P1 + 'N = 3\nGO P1\nPRINT "n=", N, " twice ", 2 * N, " at ", HERE')
    (entry,) = plan.log
    assert entry.text == "n=3 twice 6 at XY(350, 100, 200, 0) /R"
    assert entry.line == 4 and entry.time == pytest.approx(plan.duration)


def test_display_markers_record_time_line_and_position():
    plan = plan_of(P1 + "DISPLAY\nGO P1\nDISPLAY\nDELAY 1")
    (warning,) = plan.warnings
    assert warning.severity == "warning" and warning.line == 2 and "nothing to show" in warning.message
    first, second = plan.displays
    assert (first.time, first.line, first.motions) == (0.0, 2, 0)
    assert second.line == 4 and second.motions == 1
    assert second.time == pytest.approx(plan.duration - 1.0)
    assert second.position.coordinates() == pytest.approx((350, 100, 200, 0))


def test_payload_schedule_and_start_payload():
    plan = plan_of(P1 + "PAYLOAD 0.5\nGO P1\nPAYLOAD 2, 0.003\nHOME\nPAYLOAD 0")
    assert plan.robot.payload.mass == 0.5
    times = [c.time for c in plan.payload_changes]
    assert [(c.mass, c.izz, c.line) for c in plan.payload_changes] == [(2.0, 0.003, 4), (0.0, 0.0, 6)]
    go_end = plan.trajectory.segments[0].end
    assert times[0] == pytest.approx(go_end) and times[1] == pytest.approx(plan.duration)
    assert plan.payload_schedule[0] == (times[0], 2.0, 0.003)


def test_for_loop_counts_steps_and_leaves_the_variable_past_the_end():
    it = Interpreter(ROBOT)
    plan = it.execute_program("S = 0\nFOR I = 10 TO 1 STEP -3\n  S = S + I\nNEXT I\n"
                              "FOR K = 1 TO 0\n  S = S + 1000\nNEXT\n", "t.prg")
    assert it.variables["S"] == 10 + 7 + 4 + 1
    assert it.variables["I"] == -2
    # 1 (S=0) + 4 iterations x (body 1 + NEXT 1) + 1 (first FOR) + 1 (second FOR, no iterations)
    assert plan.statements == 1 + 1 + 4 * 2 + 1


def test_nested_loops_visit_every_grid_place():
    it = Interpreter(ROBOT)
    it.execute_program("N = 0\nT = 0\nFOR R = 1 TO 3\n FOR C = 1 TO 4\n  N = N + 1\n  T = T + R * 10 + C\n NEXT C\nNEXT R", "t.prg")
    assert it.variables["N"] == 12
    assert it.variables["T"] == sum(r * 10 + c for r in range(1, 4) for c in range(1, 5))


def test_pallet_places_interpolate_the_three_corners():
    it = Interpreter(ROBOT)
    it.execute_program("A = XY(300, 0, 150, 0)\nB = XY(390, 0, 150, 0)\nC = XY(300, -80, 150, 0)\n"
                       "PALLET 2, A, B, C, 4, 3\n"
                       "Q1 = PALLET(2, 1)\nQ4 = PALLET(2, 4)\nQ9 = PALLET(2, 9)\nQ12 = PALLET(2, 12)\n"
                       "Q6 = PALLET(2, 6)\nR6 = PALLET(2, 2, 2)", "t.prg")
    pts = it.points
    assert pts["Q1"].coordinates() == (300, 0, 150, 0)
    assert pts["Q4"].coordinates() == (390, 0, 150, 0)
    assert pts["Q9"].coordinates() == (300, -80, 150, 0)
    assert pts["Q12"].coordinates() == pytest.approx((390, -80, 150, 0))
    assert pts["Q6"] == pts["R6"] and pts["Q6"].coordinates() == pytest.approx((330, -40, 150, 0))


def test_pallet_errors():
    assert "pallet 3 is not defined" in error_of("Q = PALLET(3, 1)").message
    d = error_of("A = XY(300, 0, 150, 0)\nPALLET 1, A, A, A, 2, 2\nQ = PALLET(1, 5)")
    assert d.line == 3 and "has 4 places" in d.message


def test_here_is_the_current_position_and_offsets_work_on_it():
    it = Interpreter(ROBOT)
    it.execute_program(P1 + "GO P1\nP5 = HERE + Z(20)", "t.prg")
    assert it.points["P5"].coordinates() == pytest.approx((350, 100, 220, 0))
    assert it.points["P5"].hand == "right"


def test_points_file_in_the_folder_is_loaded_and_points_statement_switches(tmp_path):
    save_points(tmp_path / "points.yaml", {"pick": Point(300, -100, 150, 0, "right")})
    save_points(tmp_path / "cell2.yaml", {"drop": Point(350, 150, 200, 45, None)})
    plan = plan_of("GO pick\nPOINTS \"cell2.yaml\"\nGO drop", folder=tmp_path)
    assert np.allclose(ROBOT.fk(plan.q_end)[:3] * 1000, [350, 150, 200], atol=1e-6)
    d = error_of("POINTS \"cell2.yaml\"\nGO pick", folder=tmp_path)
    assert d.line == 2 and "'pick' is not defined" in d.message and "cell2.yaml" in d.hint


def test_redefining_a_taught_point_is_a_warning(tmp_path):
    save_points(tmp_path / "points.yaml", {"pick": Point(300, -100, 150, 0, "right")})
    plan = plan_of("PICK = XY(350, 0, 200, 0)\nGO pick\nPICK = HERE", folder=tmp_path)
    (warning,) = plan.warnings
    assert warning.line == 1 and "replaces the taught point pick from points.yaml" in warning.message
    assert np.allclose(ROBOT.fk(plan.q_end)[:3] * 1000, [350, 0, 200], atol=1e-6)


@pytest.mark.parametrize("name", ["../x.yaml", "/etc/passwd", "sub/../../x.yaml"])
def test_points_statement_cannot_leave_the_folder(tmp_path, name):
    d = error_of(f'POINTS "{name}"', folder=tmp_path)
    assert d.line == 1 and "folder" in d.message


def test_missing_points_file_names_the_line(tmp_path):
    d = error_of('HOME\nPOINTS "nope.yaml"', folder=tmp_path)
    assert d.line == 2 and "file not found" in d.message


def test_command_lines_continue_from_the_current_state():
    it = Interpreter(ROBOT)
    it.execute_line("P1 = XY(350, 100, 200, 0)")
    it.execute_line("SPEED 100")
    plan = it.execute_line("GO P1")
    assert np.allclose(plan.q_start, ROBOT.home())
    assert np.allclose(it.q, plan.q_end)
    second = it.execute_line("MOVE HERE + Z(-50)")
    assert np.allclose(second.q_start, plan.q_end)
    assert it.settings["SPEED"] == 100


def test_a_failed_line_leaves_the_state_unchanged():
    it = Interpreter(ROBOT)
    it.execute_line("A = 5")
    q = it.q
    with pytest.raises(ProgramError):
        it.execute_line("A = 7\nGO XY(2000, 0, 0, 0)")
    assert it.variables["A"] == 5 and np.array_equal(it.q, q)


def test_unreachable_point_says_why_and_where():
    d = error_of(P1 + "GO P1\nGO XY(900, 0, 200, 0)")
    assert d.line == 3 and "beyond the outer reach" in d.message and d.hint
    d = error_of("MOVE XY(350, 0, 500, 0)")
    assert "stroke" in d.message and d.line == 1


def test_straight_line_through_the_dead_zone_is_refused_with_its_line():
    d = error_of(P1 + "GO P1\nMOVE XY(-300, 100, 200, 0)")
    assert d.line == 3 and d.message.startswith("MOVE") and "via point" in d.hint


def test_straight_line_through_the_singularity_is_refused_with_its_line():
    d = error_of("GO XY(598, -30, 200, 0)\nMOVE XY(599.95, 0, 200, 0), XY(598, 30, 200, 0)")
    assert d.line == 2 and "singularity" in d.message and "edge" in d.hint


def test_joint_speed_limit_on_a_straight_line_names_the_line_and_what_to_lower():
    d = error_of("GO XY(400, 0, 350, 0)\nSPEEDS 3000\nACCELS 7000\nMOVE XY(400, 0, 120, 0)")
    assert d.line == 4 and "speed" in d.message and "exceeds its limit" in d.message and "SPEEDS" in d.hint


def test_acceleration_from_the_arm_turning_hints_at_the_speed():
    d = error_of("GO XY(300, 300, 200, 0)\nSPEEDS 5000\nACCELS 3000\nMOVE XY(300, -300, 200, 0)")
    assert "acceleration" in d.message and "tool's speed" in d.message and d.hint.startswith("lower SPEEDS")


def test_move_cannot_flip_the_hand():
    d = error_of(P1 + "GO P1\nMOVE P1 /L")
    assert d.line == 3 and "hand" in d.message and "GO" in d.hint


def test_undefined_point_suggests_a_close_name():
    d = error_of("PICK1 = XY(350, 0, 200, 0)\nGO PICK2")
    assert d.message == "'PICK2' is not defined" and d.hint == "did you mean PICK1?"
    assert (d.line, d.column) == (2, 4)


def test_settings_are_range_checked():
    assert "percentage" in error_of("SPEED 0").message
    assert "percentage" in error_of("ACCEL 150").message
    assert "SPEEDS" in error_of("SPEEDS -1").message
    assert "stroke" in error_of("LIMZ 1000").message
    assert "0 s or more" in error_of("DELAY -1").message
    assert "payload mass" in error_of("PAYLOAD -2").message
    assert "below" in error_of(P1 + "GO P1\nJUMP P1 + Y(-100) LIMZ 150").message
    assert "STEP 0" in error_of("FOR I = 1 TO 2 STEP 0\nNEXT").message


def test_runaway_programs_are_refused_before_running():
    d = error_of("FOR I = 1 TO 1000000000\n HOME\nNEXT")
    assert d.line == 1 and "--max-statements" in d.hint
    small = Limits(max_moves=3)
    d = error_of("FOR I = 1 TO 10\n HOME\nNEXT", limits=small)
    assert d.line == 2 and "more than 3 motions" in d.message
    d = error_of("FOR I = 1 TO 10\n DELAY 100\nNEXT", limits=Limits(max_motion_time=500))
    assert d.line == 2 and "500 s" in d.message
    nested = "FOR I = 1 TO 1000\n FOR J = 1 TO 1000\n  A = I * J\n NEXT\nNEXT"
    d = error_of(nested)
    assert "statements" in d.message


def test_point_assignment_types_are_checked_at_their_use():
    d = error_of("A = 3\nGO A")
    assert d.line == 2 and "must be a point" in d.message
    d = error_of(P1 + "SPEED P1")
    assert "must be a number" in d.message


@pytest.mark.parametrize("header", [
    "FOR I = 0 TO 1E300 STEP 1E-300",   # finite bounds, the count overflows a float
    "FOR I = -1E308 TO 1E308",          # the span itself overflows
    "FOR I = 1E308 TO -1E308 STEP -1E-300",
    "FOR I = 0 TO 1E300",               # a finite count with 301 digits
])
def test_loops_with_an_astronomical_count_are_refused_at_their_line(header):
    d = error_of(f"A = 1\n{header}\n A = A + 1\nNEXT I")
    assert d.line == 2 and d.column == 1
    assert "runs" in d.message and "times" in d.message and "statements" in d.message
    assert "--max-statements" in d.hint
    assert len(d.message) < 160   # the count is not spelled out digit by digit


@pytest.mark.parametrize("header", ["FOR I = 1E308 TO -1E308", "FOR I = -1E308 TO 1E308 STEP -1"])
def test_a_loop_already_past_its_end_with_an_overflowing_span_runs_zero_times(header):
    it = Interpreter(ROBOT)
    it.execute_program(f"N = 0\n{header}\n N = N + 1\nNEXT I\nHOME", "t.prg")
    assert it.variables["N"] == 0


def test_acceleration_refusal_hints_at_the_accelerations_not_the_speed():
    diagnostic = error_of("SPEEDS 500\nACCELS 50000\nGO XY(350,0,200,0)\nMOVE XY(350,60,200,0)\n")
    assert diagnostic.line == 4
    assert "acceleration" in diagnostic.message
    assert diagnostic.hint is not None and "ACCELS" in diagnostic.hint and "SPEEDS" not in diagnostic.hint


def test_plan_records_every_motion_target_in_program_order():
    plan = plan_of("P1 = XY(350, 0, 200, 0)\nGO P1\nMOVE XY(350, 100, 200, 0), P1 :Z(150)\n"
                   "JUMP XY(300, -150, 180, 45)\nHOME\n")
    assert [(t.line, t.name) for t in plan.targets] == [(2, "P1"), (3, None), (3, None), (4, None), (5, None)]
    got = [(t.position.x, t.position.y, t.position.z) for t in plan.targets]
    assert got[:4] == [(350, 0, 200), (350, 100, 200), (350, 0, 150), (300, -150, 180)]
    home = ROBOT.fk(ROBOT.home()) * 1000
    np.testing.assert_allclose(got[4], home[:3], atol=1e-9)
    # each GO/JUMP/HOME target is where its segment ends
    ends = [seg.end for seg in plan.trajectory.segments if seg.label in (2, 4, 5)]
    reached = plan.trajectory.sample(np.array(ends)).pose[:, :3] * 1000
    np.testing.assert_allclose(reached, [got[0], got[3], got[4]], atol=1e-6)

"""LIMZ AUTO: the parser, the settings, what the plan records, and the height it chooses.

The height is checked against the truth found independently: a dense scan of gate heights,
each JUMP planned with the engine's own planner and checked with the collision checker.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scara_tui.engine import load_robot
from scara_tui.engine.collision import CollisionWorld
from scara_tui.engine.trajectory import jump_move
from scara_tui.engine.workcell import workcell_from_mapping
from scara_tui.language import ast
from scara_tui.language.diagnostics import ProgramError
from scara_tui.language.interpreter import Interpreter
from scara_tui.language.parser import parse

ROBOT = load_robot()
TOP_MM = ROBOT.z_range[1] * 1000.0
START, TARGET = "XY(300, 250, 190, 0)", "XY(330, -250, 170, 0)"
PROGRAM = f"S = {START}\nT = {TARGET}\nGO S\n"


def cell(*objects, margin_mm=5.0):
    """A workcell of ``objects`` (mappings as in a workcell file) and no table."""
    return workcell_from_mapping({"format": "scara-workcell/1", "name": "test", "margin_mm": margin_mm,
                                  "objects": list(objects)}, "test.workcell.yaml")


def box(name, x, y, z_top, size=(60.0, 60.0), yaw=0.0):
    return {"name": name, "shape": "box", "position_mm": [x, y, 0.0], "size_mm": [size[0], size[1], z_top],
            "yaw_deg": yaw}


def plan_of(text, workcell=None):
    return Interpreter(ROBOT, workcell=workcell).execute_program(text, "t.prg")


def error_of(text, workcell=None):
    with pytest.raises(ProgramError) as info:
        plan_of(text, workcell)
    return info.value.first


def jumps(plan):
    return [t for t in plan.targets if t.limz_mm is not None]


# ------------------------------------------------------------------ the language
def test_limz_auto_parses_as_a_statement_and_as_a_jump_clause_in_any_case():
    setting, jump, fixed = parse("limz Auto\nJUMP P1 LIMZ auto\nJUMP P1 LIMZ 300\n").statements
    assert isinstance(setting, ast.Setting) and isinstance(setting.value, ast.Auto)
    assert isinstance(jump.limz, ast.Auto) and (jump.limz.line, jump.limz.column) == (2, 14)
    assert isinstance(fixed.limz, ast.Number)


@pytest.mark.parametrize("text, column", [("SPEED AUTO", 7), ("AUTO = 1", 1), ("X = AUTO + 1", 5),
                                          ("JUMP P1 LIMZ AUTO + 5", 19), ("FOR AUTO = 1 TO 2\nNEXT", 5)])
def test_auto_is_reserved_outside_a_limz(text, column):
    with pytest.raises(ProgramError) as info:
        parse(text)
    assert (info.value.first.line, info.value.first.column) == (1, column)


def test_settings_show_limz_auto_until_a_fixed_limz_ends_it():
    it = Interpreter(ROBOT)
    it.execute_line("LIMZ AUTO")
    assert it.settings["LIMZ"] == "AUTO"
    it.execute_line("LIMZ 280")
    assert it.settings["LIMZ"] == 280


# --------------------------------------------------------- without a workcell
def test_without_a_cell_auto_is_the_higher_end_and_the_saving_is_against_the_top():
    plan = plan_of(PROGRAM + "JUMP T LIMZ AUTO")
    (jump,) = jumps(plan)
    assert jump.limz_mm == pytest.approx(190.0, abs=1e-6)   # the start, the higher end
    auto = jump.auto_limz
    assert auto.fixed_limz_mm == pytest.approx(TOP_MM)
    arch = plan.trajectory.segments[-1]
    assert auto.duration == pytest.approx(arch.end - arch.start)
    fixed = plan_of(PROGRAM + f"JUMP T LIMZ {TOP_MM}")
    assert auto.fixed_duration == pytest.approx(fixed.trajectory.segments[-1].end - fixed.trajectory.segments[-1].start)
    assert auto.saving == pytest.approx(fixed.duration - plan.duration) and auto.saving > 0.1
    assert plan.limz_saving == pytest.approx(auto.saving)


def test_the_arch_at_the_chosen_height_is_the_fixed_jump_at_that_height():
    auto = plan_of(PROGRAM + "JUMP T LIMZ AUTO")
    fixed = plan_of(PROGRAM + f"JUMP T LIMZ {jumps(auto)[0].limz_mm!r}")
    t = np.linspace(0.0, auto.duration, 500)
    assert fixed.duration == pytest.approx(auto.duration)
    assert np.allclose(auto.trajectory.sample_joints(t).q, fixed.trajectory.sample_joints(t).q, atol=1e-12)


def test_the_statement_applies_to_later_jumps_a_clause_or_a_fixed_limz_wins():
    plan = plan_of(PROGRAM + "LIMZ 300\nLIMZ AUTO\nJUMP T\nJUMP S LIMZ 320\nLIMZ 280\nJUMP T\nJUMP S LIMZ AUTO")
    first, clause, fixed, last = jumps(plan)
    assert first.auto_limz.fixed_limz_mm == pytest.approx(300.0)      # the LIMZ it replaced
    assert first.limz_mm == pytest.approx(190.0, abs=1e-6)
    assert (clause.limz_mm, clause.auto_limz) == (320.0, None)
    assert (fixed.limz_mm, fixed.auto_limz) == (280.0, None)
    assert last.auto_limz.fixed_limz_mm == pytest.approx(280.0)
    assert [t.limz_mm for t in plan.targets if t.limz_mm is None] == [None]   # the GO


def test_a_fixed_limz_below_the_ends_suggests_limz_auto():
    diag = error_of(PROGRAM + "JUMP T LIMZ 150")
    assert "below the start" in diag.message and "LIMZ AUTO" in diag.hint


def test_no_fixed_comparison_when_the_fixed_limz_is_below_an_end():
    (jump,) = jumps(plan_of(PROGRAM + "LIMZ 150\nJUMP T LIMZ AUTO"))
    assert jump.auto_limz.fixed_duration is None and jump.auto_limz.saving == 0.0


# ------------------------------------------------------------ against a cell
def _safe(world, q_start, goal, limz, margin):
    """The truth, found without the code under test: plan the arch at ``limz`` (m) with the
    engine's planner and check it with the checker."""
    traj = jump_move(ROBOT, q_start, goal, hand="right", clearance_z=limz, speed_fraction=0.5,
                     accel_fraction=0.5, label=4)
    check = world.check_motion(lambda t: traj.sample_joints(t).q, 0.0, traj.duration, line=4)
    return not check.contacts and check.min_clearance >= margin


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(fraction=st.floats(0.3, 0.7), top_mm=st.floats(150.0, 340.0), yaw=st.floats(0.0, 90.0),
       width=st.floats(20.0, 90.0))
def test_auto_is_within_1_mm_of_the_lowest_safe_height_from_a_dense_scan(fraction, top_mm, yaw, width):
    start, goal = np.array([0.30, 0.25, 0.19, 0.0]), np.array([0.33, -0.25, 0.17, 0.0])
    q_start = ROBOT.ik(start, "right")
    # an obstacle on the floor about the straight line between start and target, radius kept
    angle = math.atan2(start[1], start[0]) * (1 - fraction) + math.atan2(goal[1], goal[0]) * fraction
    radius = 1000.0 * (np.hypot(*start[:2]) * (1 - fraction) + np.hypot(*goal[:2]) * fraction)
    workcell = cell(box("obstacle", radius * math.cos(angle), radius * math.sin(angle), top_mm, (width, width), yaw))
    world = CollisionWorld(ROBOT, workcell)
    margin = world.margin_for("obstacle")
    plan = plan_of(PROGRAM + "JUMP T LIMZ AUTO", workcell)
    chosen = jumps(plan)[0].limz_mm
    assert _safe(world, q_start, goal, chosen / 1000.0, margin)
    # the scan, on a grid from the start's height: every 0.5 mm from 10 mm below the choice,
    # every 2.5 mm further down
    near = 190.0 + 2.5 * max(0.0, math.floor((chosen - 10.0 - 190.0) / 2.5))
    heights = np.concatenate([np.arange(190.0, near, 2.5), np.arange(near, min(chosen + 1.0, TOP_MM) + 1e-9, 0.5)])
    truth = next(h for h in heights if _safe(world, q_start, goal, h / 1000.0, margin))
    assert abs(chosen - truth) <= 1.0


def test_no_height_clears_a_pillar_taller_than_the_stroke():
    workcell = cell(box("pillar", 420.0, 0.0, 900.0, (80.0, 80.0)))
    diag = error_of(PROGRAM + "JUMP T LIMZ AUTO", workcell)
    assert (diag.line, diag.column) == (4, 13)
    assert "no LIMZ up to the top of the stroke" in diag.message and "pillar" in diag.message
    assert "against pillar" in diag.message and "mm into pillar" in diag.message
    assert "via point" in diag.hint


def test_the_choice_clears_and_one_mm_lower_does_not_over_a_low_obstacle():
    workcell = cell(box("crate", 420.0, 0.0, 240.0, (80.0, 80.0)))
    world = CollisionWorld(ROBOT, workcell)
    (jump,) = jumps(plan_of(PROGRAM + "JUMP T LIMZ AUTO", workcell))
    q_start = ROBOT.ik([0.30, 0.25, 0.19, 0.0], "right")
    goal = np.array([0.33, -0.25, 0.17, 0.0])
    margin = world.margin_for("crate")
    assert jump.limz_mm > 240.0
    assert _safe(world, q_start, goal, jump.limz_mm / 1000.0, margin)
    assert not _safe(world, q_start, goal, (jump.limz_mm - 1.0) / 1000.0, margin)
    assert jump.auto_limz.bodies[1] == "crate"
    assert margin * 1000.0 <= jump.auto_limz.min_clearance_mm < margin * 1000.0 + 1.0


def test_a_workcell_set_later_is_the_one_limz_auto_clears():
    it = Interpreter(ROBOT)
    program = PROGRAM + "JUMP T LIMZ AUTO"
    alone = jumps(it.execute_program(program, "t.prg"))[0].limz_mm
    it.workcell = cell(box("crate", 420.0, 0.0, 240.0, (80.0, 80.0)))
    over = jumps(it.execute_program(program, "t.prg"))[0].limz_mm
    it.workcell = None
    assert jumps(it.execute_program(program, "t.prg"))[0].limz_mm == alone < 240.0 < over

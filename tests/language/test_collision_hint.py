"""The hint of a GO that collides: a JUMP whose LIMZ clears, else a via point, else what to move.

Every hint is taken at its word: the JUMP or the GOs it proposes are compiled and checked with
the collision checker, and must clear where the GO did not.
"""

from __future__ import annotations

import re

import pytest

from scara_tui.engine import load_robot
from scara_tui.engine.collision import CollisionWorld
from scara_tui.engine.trajectory import jump_move
from scara_tui.engine.workcell import load_workcell, workcell_from_mapping
from scara_tui.language.hints import go_collision_hint
from scara_tui.language.interpreter import Interpreter
from scara_tui.language.jumps import clears

ROBOT = load_robot()
DEFAULT_CELL = load_workcell(None)
#: Low beside the feeder of the default cell, as in programs/collision.prg.
BESIDE = "PICK = XY(350, 300, 178, 0)\nBESIDE = PICK + XY(0, -110, -38, 0)\nGO BESIDE\n"


#: A GO across the front of the robot, and a pillar in its way: taller than the tool can rise
#: over (the stroke's top and the margin), lower than the links (420 mm), so the arm can pass
#: over it but the tool and the quill must go around.
ACROSS = "S = XY(300, 250, 190, 0)\nT = XY(330, -250, 170, 0)\nGO S\n"
PILLAR = workcell_from_mapping({"format": "scara-workcell/1", "name": "pillar", "objects": [
    {"name": "pillar", "shape": "box", "position_mm": [400, 0, 0], "size_mm": [60, 60, 400]}]}, "pillar.workcell.yaml")


def go_ends(text, workcell):
    """The joints at the start and at the end of the last motion of ``text``."""
    plan = Interpreter(ROBOT, workcell=workcell).execute_program(text, "t.prg")
    last = plan.trajectory.segments[-1]
    return plan.trajectory.sample_joints([last.start]).q[0], plan.q_end


def test_the_go_collides_and_the_hint_is_the_lowest_whole_mm_jump_that_clears():
    world = CollisionWorld(ROBOT, DEFAULT_CELL)
    q0, q1 = go_ends(BESIDE + "GO PICK", DEFAULT_CELL)
    go = Interpreter(ROBOT, workcell=DEFAULT_CELL).execute_program(BESIDE + "GO PICK", "t.prg")
    last = go.trajectory.segments[-1]
    assert _check(world, go.trajectory, last.start, last.end, ROBOT.fk(q0), ROBOT.fk(q1)).contacts
    hint = go_collision_hint(ROBOT, world, q0, q1, 4, target="PICK")
    found = re.fullmatch(r"use JUMP PICK LIMZ (\d+) \(clears the (\w+) by ([\d.]+) mm\)", hint)
    assert found, hint
    limz, body, clearance = int(found[1]), found[2], float(found[3])
    jump = _jump_check(world, q0, q1, limz)
    assert clears(world, jump) and jump.bodies[1] == body
    assert jump.min_clearance * 1000.0 == pytest.approx(clearance, abs=0.05)
    assert not clears(world, _jump_check(world, q0, q1, limz - 1))


def _jump_check(world, q0, q1, limz_mm):
    """The JUMP from q0 to q1's pose at ``limz_mm``, planned and checked (allowed contacts at its ends)."""
    arch = jump_move(ROBOT, q0, ROBOT.fk(q1), hand="right", clearance_z=limz_mm / 1000.0, speed_fraction=0.5,
                     accel_fraction=0.5, label=4)
    return _check(world, arch, 0.0, arch.duration, ROBOT.fk(q0), ROBOT.fk(q1))


def _check(world, trajectory, t0, t1, start, end):
    return world.check_motion(lambda t: trajectory.sample_joints(t).q, t0, t1, line=4,
                              allowed_start=world.objects_at(start[:3]), allowed_end=world.objects_at(end[:3]))


def test_the_target_is_written_as_coordinates_without_a_name():
    world = CollisionWorld(ROBOT, DEFAULT_CELL)
    q0, q1 = go_ends(BESIDE + "GO PICK", DEFAULT_CELL)
    assert go_collision_hint(ROBOT, world, q0, q1, 4).startswith("use JUMP XY(350, 300, 178, 0) /R LIMZ ")


def test_a_pillar_no_jump_clears_gets_a_via_point_through_which_two_gos_clear():
    world = CollisionWorld(ROBOT, PILLAR)
    q0, q1 = go_ends(ACROSS + "GO T", PILLAR)
    hint = go_collision_hint(ROBOT, world, q0, q1, 4, target="T")
    found = re.fullmatch(r"add a via point: GO (XY\([^)]*\) /[LR]), then GO T "
                         r"\(clears the pillar by ([\d.]+) mm\)", hint)
    assert found, hint
    go = Interpreter(ROBOT, workcell=PILLAR).execute_program(ACROSS + "GO T", "t.prg")
    assert _check(world, go.trajectory, *_span(go, 4), ROBOT.fk(q0), ROBOT.fk(q1)).contacts
    plan = Interpreter(ROBOT, workcell=PILLAR).execute_program(ACROSS + f"GO {found[1]}\nGO T", "t.prg")
    (t0, t1), (t2, t3) = _span(plan, 4), _span(plan, 5)
    ends = [ROBOT.fk(q) for q in plan.trajectory.sample_joints([t0, t1, t3]).q]
    checked = [_check(world, plan.trajectory, t0, t1, ends[0], ends[1]),
               _check(world, plan.trajectory, t2, t3, ends[1], ends[2])]
    assert all(clears(world, c) for c in checked)
    assert min(c.min_clearance for c in checked) * 1000.0 == pytest.approx(float(found[2]), abs=0.05)


def _span(plan, line):
    (seg,) = [s for s in plan.trajectory.segments if s.label == line]
    return seg.start, seg.end


def test_a_target_walled_in_above_the_stroke_has_no_jump_nor_via_point():
    walls = workcell_from_mapping({"format": "scara-workcell/1", "name": "walls", "objects": [
        {"name": "silo", "shape": "cylinder", "position_mm": [350, 300, 0], "radius_mm": 70, "height_mm": 900}]},
        "walls.workcell.yaml")
    world = CollisionWorld(ROBOT, walls)
    q0, q1 = go_ends(BESIDE + "GO PICK", walls)
    assert go_collision_hint(ROBOT, world, q0, q1, 4, target="PICK") == (
        "no JUMP and no single via point clears it: move the point, or the obstacle")

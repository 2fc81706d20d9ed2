"""The bundled programs in the default cell: every one collision-free, and collision.prg's
commented-out GO the collision it shows, hinted with the JUMP that fixes it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from scara_tui.language.interpreter import Interpreter
from scara_tui.language.limits import Limits
from scara_tui.runs.clearance import check_plan, collision_hint, collision_world
from scara_tui.runs.inputs import load_program

PROGRAMS = Path(__file__).resolve().parents[2] / "programs"
COLLIDING_GO = "'GO PICK "


def _checked(path: Path, text: str | None = None):
    loaded = load_program(str(path), None, None, Limits())
    assert loaded.workcell is not None and loaded.workcell_source == "bundled default cell"
    plan = loaded.interpreter.execute_program(loaded.text if text is None else text, path.name)
    world = collision_world(loaded.robot, loaded.workcell)
    return plan, world, check_plan(plan, world, loaded.workcell)


@pytest.mark.parametrize("program", sorted(p.name for p in PROGRAMS.glob("*.prg")))
def test_every_program_is_collision_free_in_the_default_cell(program):
    plan, _, clearance = _checked(PROGRAMS / program)
    assert not clearance.contacts, clearance.contacts
    assert not [m for m in clearance.motions if m.below_margin], "clearance below the margin"
    assert len(clearance.motions) == len(plan.trajectory.segments)


def test_the_example_jumps_clear_by_their_margin_and_save_time():
    plan, _, clearance = _checked(PROGRAMS / "collision.prg")
    auto = [t for t in plan.targets if t.auto_limz is not None]
    assert len(auto) == 3
    for target in auto:
        assert target.limz_mm < target.auto_limz.fixed_limz_mm
        assert target.auto_limz.saving > 0.0
    jumps = [m for m in clearance.motions if m.kind == "jump"]
    assert [round(m.limz * 1000.0, 6) for m in jumps] == [round(t.limz_mm, 6) for t in auto]


def test_the_commented_out_go_collides_with_the_feeder_and_its_hint_is_a_jump():
    path = PROGRAMS / "collision.prg"
    text = path.read_text()
    assert text.count(COLLIDING_GO) == 1
    lines = text.splitlines()
    go_line = next(n for n, line in enumerate(lines, 1) if line.startswith(COLLIDING_GO))
    plan, world, clearance = _checked(path, text.replace(COLLIDING_GO, " GO PICK "))
    assert clearance.contacts
    first = clearance.contacts[0]
    assert first.line == go_line and "feeder" in first.bodies
    hint = collision_hint(plan, world, first)
    assert re.fullmatch(r"use JUMP PICK LIMZ \d+ \(clears the \w+ by [\d.]+ mm\)", hint), hint


def test_without_a_cell_limz_auto_rises_only_to_the_higher_end():
    loaded = load_program(str(PROGRAMS / "collision.prg"), None, None, Limits(), use_workcell=False)
    assert isinstance(loaded.interpreter, Interpreter) and loaded.workcell is None
    plan = loaded.interpreter.execute_program(loaded.text, "collision.prg")
    for target, start_z in _auto_jumps_with_start_z(plan):
        assert target.limz_mm == pytest.approx(max(start_z, target.position.z), abs=1e-6)


def _auto_jumps_with_start_z(plan):
    """Each AUTO JUMP's target with the height of the motion's start (mm)."""
    previous_z = None
    for target in plan.targets:
        if target.auto_limz is not None:
            yield target, previous_z
        previous_z = target.position.z

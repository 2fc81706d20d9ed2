"""The numbers in messages: the dead zone's real radius, limits shown with the digits that
differ, advice that can help, and never -0.0."""

from __future__ import annotations

import math
import re
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from scara_tui.core.units import distinct_digits, fixed, pose_from_human, pose_text, position_text
from scara_tui.engine import PlanningError, UnreachableError, load_robot
from scara_tui.engine.kinematics import inner_radius
from scara_tui.engine.trajectory import linear_path
from scara_tui.language.hints import unreachable_hint

ROBOT = load_robot()
finite = st.floats(-1e6, 1e6, allow_nan=False)


@given(value=finite, digits=st.integers(0, 6))
def test_fixed_never_shows_minus_zero_and_keeps_the_value(value, digits):
    text = fixed(value, digits)
    assert not re.fullmatch(r"-0(\.0*)?", text)
    assert float(text) == pytest.approx(value, abs=0.5 * 10.0 ** -digits + 1e-9 * abs(value))


def test_small_negatives_read_as_zero_everywhere_a_pose_is_written():
    assert fixed(-0.04) == "0.0" and fixed(-0.0) == "0.0" and fixed(-0.06) == "-0.1"
    assert "-0.0" not in pose_text([-1e-7, -0.0, -4e-5, -1e-9])
    assert position_text([-0.01, -0.0, 200, -0.04]) == "X 0.0 Y 0.0 Z 200.0 U 0.0"


@given(value=finite, other=finite)
def test_distinct_digits_is_the_shortest_precision_that_tells_them_apart(value, other):
    assume(abs(value - other) > 1e-6 * max(1.0, abs(value)))
    n = distinct_digits(value, other)
    assert fixed(value, n) != fixed(other, n) or n == 9
    if n > 1:
        assert fixed(value, n - 1) == fixed(other, n - 1)


def _ik_error(x_mm: float, y_mm: float, hand: str = "right", robot=ROBOT) -> UnreachableError:
    with pytest.raises(UnreachableError) as caught:
        robot.ik(pose_from_human(np.array([x_mm, y_mm, 200.0, 0.0])), hand)
    return caught.value


def _numbers(text: str) -> list[float]:
    return [float(v) for v in re.findall(r"-?\d+\.\d+", text)]


@pytest.mark.parametrize("radius", [20.0, 40.0, 120.0, 180.0])
def test_the_dead_zone_message_cites_the_inner_reach_joint_2_leaves(radius):
    inner = inner_radius(ROBOT.link1, ROBOT.link2, ROBOT.q_lower[1], ROBOT.q_upper[1]) * 1000
    assert inner > abs(ROBOT.link1 - ROBOT.link2) * 1000 + 100       # the real limit, far above |L1 - L2|
    error = _ik_error(radius, 0.0)
    assert "|L1 - L2|" not in str(error)
    assert f"{inner:.1f} mm" in str(error) and "dead zone" in str(error)
    assert error.radial_mm == pytest.approx(inner - radius)
    hint = unreachable_hint(error)
    assert "other hand" not in hint and "roll" not in hint.replace("nor roll", "")
    assert "away from the base axis" in hint
    moved = float(re.search(r"by at least ([\d.]+) mm", hint).group(1))
    assert moved >= inner - radius
    ROBOT.ik(pose_from_human(np.array([radius + moved + 1e-6, 0.0, 200.0, 0.0])), "right")   # and it helps


def test_beyond_the_reach_the_hint_says_how_far_inward():
    error = _ik_error(ROBOT.reach * 1000 + 25.0, 0.0)
    hint = unreachable_hint(error)
    assert "closer to the base axis by at least 25" in hint and "hand" not in hint


def test_joint_1_behind_the_base_advises_the_other_hand_only_where_it_reaches():
    error = _ik_error(-350.0, -10.0, "right")
    assert error.joint == 0 and error.other_hand is True
    assert "other hand" in unreachable_hint(error) and "roll cannot help" in unreachable_hint(error)
    ROBOT.ik(pose_from_human(np.array([-350.0, -10.0, 200.0, 0.0])), "left")
    # straight behind the base neither hand reaches it
    behind = [(x, y) for x in range(-580, -200, 20) for y in range(-60, 61, 20)]
    for x, y in behind:
        try:
            ROBOT.ik(pose_from_human(np.array([x, y, 200.0, 0.0])), "right")
        except UnreachableError as exc:
            if exc.joint == 0 and exc.other_hand is False:
                assert "other hand" not in unreachable_hint(exc).replace("neither hand", "")
                for hand in ("right", "left"):
                    with pytest.raises(UnreachableError):
                        ROBOT.ik(pose_from_human(np.array([x, y, 200.0, 0.0])), hand)
                return
    pytest.fail("no pose behind the base that neither hand reaches")


def test_a_joint_just_over_its_limit_shows_the_digits_that_differ():
    p0 = pose_from_human(np.array([400.0, 0.0, 200.0, 0.0]))
    p1 = pose_from_human(np.array([-400.0, 50.0, 200.0, 0.0]))
    with pytest.raises(PlanningError) as caught:
        linear_path(ROBOT, [p0, p1], hand="right", q_start=ROBOT.ik(p0, "right"), speed=0.3, accel=2.0)
    text = str(caught.value)
    match = re.search(r"= (-?[\d.]+)° is outside its limits (-?[\d.]+)° \.\. (-?[\d.]+)°", text)
    assert match, text
    value, low, high = (match.group(k) for k in (1, 2, 3))
    assert value not in (low, high)                     # the message does not contradict itself
    assert not float(low) <= float(value) <= float(high)
    decimals = len(value.split(".")[1])
    assert decimals == distinct_digits(float(value), float(low), float(high)) or decimals > 1


def test_unreachable_joint_2_message_digits_differ_too():
    limit = math.degrees(ROBOT.q_upper[1])
    for radius in np.linspace(150.0, 186.0, 10):
        text = str(_ik_error(float(radius), 0.0))
        match = re.search(r"= (-?[\d.]+)°, outside its limits (-?[\d.]+) \.\. (-?[\d.]+)°", text)
        assert match, text
        assert match.group(1) != match.group(3) and float(match.group(1)) > limit


PAYLOAD_PROGRAM = """SPEED 80
GO XY(350, 0, 200, 0)
DELAY 0.1
PAYLOAD 1.5
GO XY(300, 150, 200, 0)
PAYLOAD 0
GO XY(350, 0, 200, 0)
"""


def test_payload_events_belong_to_their_payload_line_not_the_next_motion(tmp_path):
    from scara_tui.engine.control import ControllerConfig
    from scara_tui.runs.runner import Runner
    from scara_tui.workspace.folder import Workspace

    (tmp_path / "p.prg").write_text(PAYLOAD_PROGRAM, encoding="utf-8")
    workspace = Workspace(tmp_path)
    outcome = Runner(workspace).run_program(tmp_path / "p.prg", workspace.robot.home(), ControllerConfig())
    payload_lines = [n for n, text in enumerate(PAYLOAD_PROGRAM.splitlines(), 1) if text.startswith("PAYLOAD")]
    events = [e for e in outcome.result.events if e.kind == "payload"]
    assert len(events) == 2
    said = [m for m in outcome.messages if m.kind == "event" and "payload" in m.text]
    assert [m.line for m in said] == payload_lines                          # 4 and 6, not 5 and 7
    labels = outcome.plan.segment_lines()
    assert [labels[e.segment] for e in events] == [n + 1 for n in payload_lines]   # the segments' own lines
    # EVALUATE's events table says the same, for the run and for it saved and read back
    from scara_tui.runs.evaluation_view import event_rows, run_view
    from scara_tui.runs.saved import export_run, load_run

    record = outcome.record()
    _csv, saved = export_run(record, tmp_path / "results")
    for shown in (record, load_run(saved, workspace)):
        rows = [row for row in event_rows(run_view(shown)) if row.kind == "payload"]
        assert [row.line for row in rows] == payload_lines


def test_readouts_never_show_minus_zero():
    from dataclasses import replace

    from scara_tui.graphics.camera import Camera
    from scara_tui.language.points import Point
    from scara_tui.teaching.jogging import joint_text, world_text
    from scara_tui.tui.widgets.point_list import point_line

    camera = replace(Camera(), theta=-1e-9, phi=-1e-12)
    assert "-0.0" not in camera.describe()
    assert joint_text(0, -1e-9) == "0.0°" and joint_text(2, -1e-7) == "0.0 mm"
    assert world_text(1, -1e-6) == "0.0 mm" and world_text(3, -1e-9) == "0.0°"
    line = point_line("P1", Point(-0.01, -0.04, 200.0, -0.2, "right")).plain
    assert "-0" not in line and line.split()[1:5] == ["0.0", "0.0", "200.0", "0"]


def test_a_move_refusal_reports_the_roll_actually_on_the_path():
    # a line at roll 0 from end to end, refused where it folds joint 2 near the base: the path
    # keeps roll 0 (it used to turn the tool a whole turn, so the refusal said roll=106.8°)
    p0 = pose_from_human(np.array([326.0, -266.0, 300.0, 0.0]))
    p1 = pose_from_human(np.array([-271.0, 253.0, 300.0, 0.0]))
    with pytest.raises(PlanningError) as caught:
        linear_path(ROBOT, [p0, p1], hand="right", q_start=ROBOT.ik(p0, "right"), speed=0.3, accel=2.0)
    roll = float(re.search(r"roll=(-?[\d.]+)°", str(caught.value)).group(1))
    assert roll == 0.0


@given(x=st.floats(250, 450), y=st.floats(-200, 200), dx=st.floats(-80, 80), dy=st.floats(-80, 80),
       roll=st.floats(-170, 170))
def test_a_straight_line_keeps_the_roll_it_is_given(x, y, dx, dy, roll):
    p0 = pose_from_human(np.array([x, y, 200.0, roll]))
    p1 = pose_from_human(np.array([x + dx, y + dy, 200.0, roll]))
    try:
        path = linear_path(ROBOT, [p0, p1], hand="right", q_start=ROBOT.ik(p0, "right"), speed=0.3, accel=2.0)
    except (PlanningError, UnreachableError):
        return
    sample = path.sample(np.linspace(0.0, path.duration, 50))
    assert np.ptp(sample.pose[:, 3]) < 1e-9                             # the tool does not turn
    assert abs(math.remainder(float(sample.pose[0, 3]) - p0[3], 2 * math.pi)) < 1e-9
    wrapped = np.remainder(ROBOT.fk(sample.q)[:, 3] - p0[3] + math.pi, 2 * math.pi) - math.pi
    np.testing.assert_allclose(wrapped, 0.0, atol=1e-9)


def test_joint_2_beyond_an_asymmetric_limit_outside_the_dead_zone_is_no_dead_zone(tmp_path):
    text = (Path(resources.files("scara_tui.data").joinpath("fara.robot.yaml"))).read_text(encoding="utf-8")
    assert "min_deg: -145" in text
    path = tmp_path / "robot.yaml"
    path.write_text(text.replace("min_deg: -145", "min_deg: -100"), encoding="utf-8")
    robot = load_robot(path)
    # 303 mm from the axis, well outside the dead zone: one hand needs θ2 below -100°, the other reaches it
    errors = []
    for hand in ("right", "left"):
        try:
            robot.ik(pose_from_human(np.array([303.0, 0.0, 200.0, 0.0])), hand)
        except UnreachableError as exc:
            errors.append(exc)
    (error,) = errors
    assert error.joint == 1 and "dead zone" not in str(error)
    assert error.other_hand is True and error.radial_mm is None
    hint = unreachable_hint(error)
    assert hint is None or "neither hand" not in hint

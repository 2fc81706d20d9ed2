"""TEACH: jogging in both modes, limits, hand switch, taught points, saving, concurrent edits."""

from __future__ import annotations

import math

import numpy as np
import pytest
from screen_support import make_app, open_teach, teach_with_p1, wait_for
from textual import events

from scara_tui.language.points import Point, load_points, save_points
from scara_tui.tui.screens.dialogs import ConfirmScreen, PromptScreen
from scara_tui.tui.screens.merge_choice import MergeChoiceScreen
from scara_tui.tui.screens.teach import TeachScreen
from scara_tui.tui.widgets.point_list import PointList
from scara_tui.tui.widgets.readout import PoseReadout

JOG_PLUS = "qwer"
JOG_MINUS = "asdf"


def readout_text(screen: TeachScreen) -> str:
    return screen.query_one(PoseReadout).render().plain


def message(screen: TeachScreen) -> str:
    return str(screen.query_one("#teach-message").render())


async def wait_still(pilot, screen: TeachScreen) -> None:
    await wait_for(pilot, lambda: not screen.moving, "the move to finish")


async def type_name(pilot, name: str) -> None:
    await pilot.press("home", "ctrl+k", *name, "enter")
    await pilot.pause()


# ------------------------------------------------------------------ jogging
async def test_joint_jog_moves_each_joint_by_the_step(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        session = app.session
        for axis in range(4):
            before = session.q.copy()
            await pilot.press(JOG_PLUS[axis])
            expected = before.copy()
            expected[axis] += 0.001 if axis == 2 else math.radians(1.0)
            np.testing.assert_allclose(session.q, expected, atol=1e-12)
        text = readout_text(screen)
        assert "1.0°" in text and "91.0°" in text and "1.0mm" in text
        await pilot.press("3")                       # step 5 mm/°
        before = session.q.copy()
        await pilot.press(JOG_MINUS[1])
        assert session.q[1] == pytest.approx(before[1] - math.radians(5.0))
        assert "86.0°" in readout_text(screen)


async def test_world_jog_moves_one_coordinate_and_keeps_the_others(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        session, robot = app.session, app.session.robot
        await pilot.press("m", "4")                  # world mode, 10 mm/°
        assert screen.mode == "world"
        for key, axis, sign in (("q", 0, 1), ("w", 1, 1), ("d", 2, -1), ("r", 3, 1),
                                ("a", 0, -1), ("s", 1, -1), ("e", 2, 1), ("f", 3, -1)):
            before = robot.fk(session.q)
            await pilot.press(key)
            change = robot.fk(session.q) - before
            change[3] = math.remainder(change[3], 2 * math.pi)
            expected = np.zeros(4)
            expected[axis] = sign * (0.010 if axis < 3 else math.radians(10.0))
            np.testing.assert_allclose(change, expected, atol=1e-9)
        pose = robot.fk(session.q)
        assert f"{pose[0] * 1000:.1f}" in readout_text(screen)


async def test_joint_jog_stops_at_the_limit_and_says_so(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        session = app.session
        q = session.q.copy()
        q[0] = session.robot.q_upper[0] - math.radians(2.0)
        session.set_q(q)
        await pilot.press("5", "q")                  # 50° step from 130°
        assert session.q[0] == session.robot.q_upper[0]
        assert "upper limit" in message(screen) and "132.0°" in message(screen)
        await pilot.press("q")
        assert session.q[0] == session.robot.q_upper[0]
        assert "cannot jog further" in message(screen)
        await pilot.press("d")                       # d3 is at its top: 0 mm
        assert session.q[2] == 0.0 and "lower limit 0.0 mm" in message(screen)


async def test_world_jog_out_of_the_workspace_gives_the_reason(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        before = app.session.q.copy()
        await pilot.press("m", "e")                  # Z+ with the quill at the top
        np.testing.assert_array_equal(app.session.q, before)
        assert "quill's stroke" in message(screen)


async def test_hand_switch_keeps_the_pose(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        session = app.session
        q0 = session.q.copy()
        pose = session.robot.fk(q0)
        # Progress counts frames of a wall-clock timer, and pilot.press waits for the app to
        # be idle (up to 2 s while the animation renders): with a short move the press could
        # outlast it. An hour-long move is still at its start whatever the machine's load.
        screen.move_duration = 3600.0
        await pilot.press("h")
        assert screen.moving and session.hand == "right"   # animated, not a jump
        await wait_for(pilot, lambda: not np.array_equal(session.q, q0), "the first frame of the move")
        assert screen.moving and session.hand == "right"   # on the way, frame by frame
        screen.move_duration = 0.2                          # now let it arrive
        await wait_still(pilot, screen)
        assert session.hand == "left"
        np.testing.assert_allclose(session.robot.fk(session.q), pose, atol=1e-9)
        assert "left hand" in readout_text(screen)


# ------------------------------------------------------------------ points
async def test_record_save_rename_delete(workspace):
    app = make_app(workspace)
    path = workspace / "points.yaml"
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        points = screen.query_one(PointList)
        await pilot.press("p")
        assert isinstance(app.screen, PromptScreen)
        await pilot.press("enter")                   # accept the default name P1
        await pilot.pause()
        assert screen.points.book.names() == ["P1"]
        assert points.border_title == "points.yaml *"
        assert app.unsaved_changes()
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert points.border_title == "points.yaml"
        on_disk = load_points(path)
        pose = app.session.robot.fk(app.session.q)
        assert on_disk["P1"].x == pytest.approx(pose[0] * 1000, abs=1e-3)
        assert on_disk["P1"].hand == "right"
        assert "format: scara-points/1" in path.read_text()
        assert not app.unsaved_changes()

        await pilot.press("q", "p")
        await type_name(pilot, "pick")
        assert screen.points.book.names() == ["P1", "pick"]
        await pilot.press("n")
        await type_name(pilot, "place")
        assert screen.points.book.names() == ["P1", "place"]
        await pilot.press("x")
        assert isinstance(app.screen, ConfirmScreen)
        await pilot.press("y")
        await pilot.pause()
        assert screen.points.book.names() == ["P1"]
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert list(load_points(path)) == ["P1"]


async def test_overwrite_asks_first(workspace):
    async with teach_with_p1(workspace) as (app, pilot, screen):
        first = screen.points.book["P1"]
        await pilot.press("5", "q", "o")
        assert isinstance(app.screen, ConfirmScreen)
        await pilot.press("n")
        await pilot.pause()
        assert screen.points.book["P1"] == first
        await pilot.press("o", "y")
        await pilot.pause()
        moved = screen.points.book["P1"]
        assert moved != first
        # recording under an existing name asks too
        await pilot.press("q", "p")
        await type_name(pilot, "p1")
        assert isinstance(app.screen, ConfirmScreen)
        await pilot.press("y")
        await pilot.pause()
        assert screen.points.book.names() == ["P1"] and screen.points.book["P1"] != moved


async def test_go_to_a_point_is_animated(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        session = app.session
        await pilot.press("p", "enter")
        await pilot.pause()
        taught = session.q.copy()
        await pilot.press("5", "q", "w", "e")
        away = session.q.copy()
        screen.move_duration = 3600.0                 # long enough to be seen moving on any machine
        await pilot.press("g")
        await wait_for(pilot, lambda: not np.allclose(session.q, away), "the first frame of the move")
        assert screen.moving
        between = session.q.copy()
        assert not np.allclose(between, away) and not np.allclose(between, taught)
        screen.move_duration = 0.2                    # then let it arrive
        await wait_still(pilot, screen)
        np.testing.assert_allclose(session.q, taught, atol=1e-5)
        screen.move_duration = 0.5
        assert "At P1" in message(screen)
        # Enter on the list goes too; Esc stops a move
        screen.move_duration = 3600.0
        await pilot.press("a", "enter")
        await wait_for(pilot, lambda: screen.moving, "the move to start")
        assert screen.moving
        await pilot.press("escape")
        assert not screen.moving and "Stopped" in message(screen)


async def test_unsaved_points_guard_quitting(workspace):
    async with teach_with_p1(workspace) as (app, pilot, _):
        assert any("points.yaml" in item for item in app.unsaved_changes())
        await pilot.press("f10")
        await pilot.pause()
        assert isinstance(app.screen, ConfirmScreen)
        assert "points.yaml" in app.screen.question
        await pilot.press("n")
        await pilot.pause()
        assert isinstance(app.screen, TeachScreen)


# ------------------------------------------------------------------ concurrent edits
def other_session_adds(path, name: str, x: float) -> None:
    """Another session (or editor) adds a point and saves, with the same library calls."""
    points = load_points(path) if path.exists() else {}
    points[name] = Point(x, 0.0, 300.0, 0.0, "right")
    save_points(path, points)


async def test_save_after_someone_else_saved_offers_merge(workspace):
    path = workspace / "points.yaml"
    save_points(path, {"P1": Point(350.0, 0.0, 300.0, 0.0, "right")})
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        assert screen.points.book.names() == ["P1"]
        await pilot.press("p", "enter")              # P2 here
        await pilot.pause()
        other_session_adds(path, "B1", 400.0)        # B1 there
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert isinstance(app.screen, MergeChoiceScreen)
        assert set(load_points(path)) == {"P1", "B1"}   # nothing written yet
        await pilot.press("m")
        await pilot.pause()
        assert set(load_points(path)) == {"P1", "P2", "B1"}
        assert set(screen.points.book.names()) == {"P1", "P2", "B1"}
        assert not screen.points.book.modified


async def test_conflicting_edits_keep_both_versions(workspace):
    path = workspace / "points.yaml"
    save_points(path, {"P1": Point(350.0, 0.0, 300.0, 0.0, "right")})
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        await pilot.press("o", "y")                  # overwrite P1 with the current pose here
        await pilot.pause()
        mine = screen.points.book["P1"]
        other_session_adds(path, "P1", 410.0)        # and differently there
        await pilot.press("ctrl+s")
        await pilot.pause()
        await pilot.press("m")
        await pilot.pause()
        on_disk = load_points(path)
        assert on_disk["P1"] == mine
        assert on_disk["P1_theirs"].x == 410.0
        assert "conflict" in message(screen)


async def test_reload_instead_of_merge_and_overwrite(workspace):
    path = workspace / "points.yaml"
    async with teach_with_p1(workspace) as (_, pilot, screen):
        other_session_adds(path, "B1", 400.0)
        await pilot.press("ctrl+s")
        await pilot.pause()
        await pilot.press("r")                       # reload theirs, drop mine
        await pilot.pause()
        assert screen.points.book.names() == ["B1"] and not screen.points.book.modified
        await pilot.press("p", "enter")
        await pilot.pause()
        other_session_adds(path, "B2", 410.0)
        await pilot.press("ctrl+s")
        await pilot.pause()
        await pilot.press("o")                       # explicit overwrite
        await pilot.pause()
        assert set(load_points(path)) == {"B1", "P1"}


async def test_resume_notices_changes_on_disk(workspace):
    path = workspace / "points.yaml"
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        await pilot.press("f1")
        await pilot.pause()
        other_session_adds(path, "B1", 400.0)
        await pilot.press("f3")                      # no local changes: reloaded quietly
        await pilot.pause()
        assert screen.points.book.names() == ["B1"]
        assert "reloaded" in message(screen)
        await pilot.press("p", "enter")              # now with a local change
        await pilot.pause()
        await pilot.press("f1")
        await pilot.pause()
        other_session_adds(path, "B2", 420.0)
        await pilot.press("f3")
        await pilot.pause()
        assert isinstance(app.screen, MergeChoiceScreen)
        await pilot.press("m")
        await pilot.pause()
        assert set(screen.points.book.names()) == {"B1", "P1", "B2"}
        assert screen.points.book.modified           # merged, not yet saved
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert set(load_points(path)) == {"B1", "P1", "B2"}


async def test_unreadable_points_file_is_reported_and_not_silently_replaced(workspace):
    path = workspace / "points.yaml"
    path.write_text("points: [oops\n")
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        assert "points.yaml" in message(screen) and "line" in message(screen)
        await pilot.press("p", "enter")
        await pilot.pause()
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert isinstance(app.screen, ConfirmScreen)
        await pilot.press("n")
        await pilot.pause()
        assert path.read_text() == "points: [oops\n"


# ------------------------------------------------------------------ snapshot
def test_teach_snapshot_80x24(workspace, snap_compare):
    save_points(workspace / "points.yaml", {"P1": Point(350.0, 0.0, 300.0, 0.0, "right"),
                                            "pick": Point(300.0, -150.0, 150.0, 90.0, "left")})
    assert snap_compare(make_app(workspace), press=["f3", "_", "q", "m", "3", "a"], terminal_size=(80, 24))


async def test_two_sessions_teaching_into_one_file_lose_nothing(workspace):
    alice, bob = make_app(workspace), make_app(workspace)
    path = workspace / "points.yaml"
    async with alice.run_test(size=(80, 24)) as pa, bob.run_test(size=(80, 24)) as pb:
        screen_a = await open_teach(alice, pa)
        screen_b = await open_teach(bob, pb)
        await pa.press("p", "enter")                 # Alice: P1 at home
        await pa.pause()
        await pa.press("ctrl+s")
        await pa.pause()
        await pb.press("5", "q", "p")                # Bob: his own P1, somewhere else
        await pb.pause()
        await pb.press("enter")
        await pb.pause()
        await pb.press("ctrl+s")
        await pb.pause()
        assert isinstance(bob.screen, MergeChoiceScreen)
        await pb.press("m")
        await pb.pause()
        on_disk = load_points(path)
        assert on_disk["P1"] == screen_b.points.book["P1"]          # Bob's kept under its name
        assert on_disk["P1_theirs"] == screen_a.points.book["P1"]   # Alice's kept beside it
        await pa.press("f1")
        await pa.pause()
        await pa.press("f3")                          # Alice comes back: reloaded, sees both
        await pa.pause()
        assert set(screen_a.points.book.names()) == {"P1", "P1_theirs"}


async def test_buttons_work_with_the_mouse(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        before = app.session.q.copy()
        await pilot.click("#jog-0-plus")
        await pilot.pause()
        assert app.session.q[0] == pytest.approx(before[0] + math.radians(1.0))
        await pilot.click("#jog-step")               # cycles the step: 1 -> 5
        await pilot.click("#jog-mode")
        await pilot.pause()
        assert screen.mode == "world" and screen.step.value == 5.0
        await pilot.click("#jog-2-minus")            # Z− 5 mm
        await pilot.pause()
        assert app.session.robot.fk(app.session.q)[2] == pytest.approx(0.355)


@pytest.mark.parametrize("size", [(80, 24), (120, 40), (100, 30)])
async def test_layout_fits_and_follows_resizes(workspace, size):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        await pilot.resize_terminal(*size)
        await pilot.pause()
        width, height = size
        for widget in [*screen.query("JogPanel Button"), screen.query_one(PoseReadout)]:
            region = widget.region
            assert region.width > 0 and region.right <= width and region.bottom <= height - 1, widget
        points = screen.query_one(PointList)
        assert points.region.height >= 6 and points.region.bottom <= height - 1
        view = screen.query_one("#teach-view")
        assert view.region.width >= 30 and view.region.height >= 18


async def test_ascii_mode_draws_the_bars_and_view_in_ascii(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        assert "├" in readout_text(screen)
        await pilot.press("ctrl+t")
        await pilot.pause()
        assert app.session.ascii_mode
        assert "├" not in readout_text(screen) and "|" in readout_text(screen)
        view = screen.query_one("#teach-view")
        assert view.ascii_mode
        assert all(ord(ch) < 128 for ch in view.text())


# ------------------------------------------------------------------ keys typed in a burst
async def burst(app, pilot, *keys: str) -> None:
    """Send keys the way they arrive over SSH: all at once, nothing handled in between."""
    for key in keys:
        event = events.Key(key, key if len(key) == 1 else None)
        event.set_sender(app)
        app.post_message(event)
    for _ in range(3):
        await pilot.pause()


async def test_keys_typed_in_a_burst_after_opening_the_prompt_reach_it(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        await burst(app, pilot, "p", "backspace", "backspace", *"pick", "enter")
        assert screen.points.book.names() == ["pick"]
        await burst(app, pilot, "n", "ctrl+u", *"place", "enter")
        assert screen.points.book.names() == ["place"]


async def test_rename_to_a_bad_name_is_refused_inside_the_dialog(workspace):
    async with teach_with_p1(workspace) as (app, pilot, screen):
        await pilot.press("n")
        await type_name(pilot, "bad name!")
        assert isinstance(app.screen, PromptScreen)          # still open, saying why
        assert "cannot name a point" in str(app.screen.query_one("#error").render())
        await type_name(pilot, "good")
        assert screen.points.book.names() == ["good"]
        await pilot.press("o")
        await pilot.pause()
        await pilot.press("n")                                # keep it
        await pilot.pause()
        assert "Kept good as it was" in message(screen)


async def test_a_long_warning_keeps_the_layout_and_is_shown_in_full(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        box = screen.query_one("#teach-message")
        top_before = screen.query_one(PointList).region.y
        long_text = "pose (x=1.0 mm, y=2.0 mm, z=3.0 mm, roll=4.0°) needs joint 1 (θ1) = 150.0°, " * 3
        screen.say(long_text, "warning")
        await pilot.pause()
        assert box.region.height == 2
        assert screen.query_one(PointList).region.y == top_before
        assert any(n.message == long_text for n in app._notifications)

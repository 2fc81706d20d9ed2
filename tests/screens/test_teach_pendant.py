"""TEACH like a teach pendant: typed targets (a pose or joint values), a point's coordinates
typed in, undo/redo of the point edits (Ctrl+Z / Ctrl+Y) and the speed override."""

from __future__ import annotations

import math

import numpy as np
import pytest
from screen_support import make_app, open_teach, screen_text, teach_with_p1, wait_for
from textual import events

from scara_tui.language.points import Point, save_points
from scara_tui.teaching import point_from_q
from scara_tui.teaching.targets import joint_field_texts
from scara_tui.tui.screens.dialogs import ConfirmScreen
from scara_tui.tui.screens.teach import SPEED_OVERRIDES, TeachScreen
from scara_tui.tui.screens.teach_goto import TargetScreen
from scara_tui.tui.widgets.jog_panel import JogPanel


def message(screen: TeachScreen) -> str:
    return str(screen.query_one("#teach-message").render())


async def fill(pilot, dialog: TargetScreen, texts: list[str]) -> None:
    """Type each text into its field (replacing what it held), then Enter."""
    for index, text in enumerate(texts):
        dialog.set_focus(dialog.inputs[index])
        await pilot.press("home", "ctrl+k", *text)
    await pilot.press("enter")
    await pilot.pause()


async def arrive(pilot, screen: TeachScreen) -> None:
    await wait_for(pilot, lambda: not screen.moving, "the move to finish")


# ------------------------------------------------------------------ typed targets
async def test_typed_joint_values_are_reached(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        screen.move_duration = 0.1
        await pilot.press("t")
        dialog = app.screen
        assert isinstance(dialog, TargetScreen) and dialog.fields == ["θ1", "θ2", "d3", "θ4"]
        assert dialog.texts() == ["0", "90", "0", "90"]            # starts at the robot's joints
        await fill(pilot, dialog, ["30", "-45.5", "120", "10"])
        await arrive(pilot, screen)
        expected = np.array([math.radians(30), math.radians(-45.5), 0.120, math.radians(10)])
        np.testing.assert_allclose(app.session.q, expected, atol=1e-12)
        assert "typed joints" in message(screen)


async def test_typed_pose_is_reached_with_the_typed_hand(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        screen.move_duration = 0.1
        await pilot.press("m", "t")
        dialog = app.screen
        assert isinstance(dialog, TargetScreen) and dialog.fields == ["x", "y", "z", "roll", "hand"]
        await fill(pilot, dialog, ["300", "-150", "250", "30", "l"])
        await arrive(pilot, screen)
        robot, q = app.session.robot, app.session.q
        np.testing.assert_allclose(robot.fk(q), [0.300, -0.150, 0.250, math.radians(30)], atol=1e-9)
        assert robot.hand_of(q) == "left"


@pytest.mark.parametrize("mode_keys, texts, reason", [
    ((), ["0", "150", "0", "90"], "joint 2 (θ2) = 150° is outside its limits"),
    ((), ["0", "90", "abc", "90"], "d3: 'abc' is not a number"),
    (("m",), ["50", "0", "250", "0", "r"], "dead zone"),
    (("m",), ["900", "0", "250", "0", "r"], "outer reach"),
    (("m",), ["300", "0", "250", "0", "up"], "hand: 'up'"),
])
async def test_a_typed_target_that_cannot_be_reached_is_refused_in_the_dialog(workspace, mode_keys, texts, reason):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        before = app.session.q.copy()
        await pilot.press(*mode_keys, "t")
        dialog = app.screen
        await fill(pilot, dialog, texts)
        assert app.screen is dialog                                    # still open, saying why
        assert reason in str(dialog.query_one("#target-error").render())
        assert any(i.has_class("-bad") for i in dialog.inputs)
        await pilot.press("escape")
        await pilot.pause()
        assert app.screen is screen and not screen.moving
        np.testing.assert_array_equal(app.session.q, before)


async def test_a_typed_target_taken_in_a_burst_with_the_key_that_opens_it(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        screen.move_duration = 0.1
        await pilot.press("t", "home", "ctrl+k", *"45", "enter")      # θ1 = 45, the rest kept
        await arrive(pilot, screen)
        assert app.session.q[0] == pytest.approx(math.radians(45))


# ------------------------------------------------------------------ a point's coordinates
async def test_a_points_coordinates_are_edited_by_typing_and_undone(workspace):
    save_points(workspace / "points.yaml", {"P1": Point(350.0, 0.0, 200.0, 0.0, "right", "pick here")})
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        await pilot.press("c")
        dialog = app.screen
        assert isinstance(dialog, TargetScreen)
        assert dialog.texts() == ["350", "0", "200", "0", "right"]
        await fill(pilot, dialog, ["320.5", "40", "180", "15", "l"])
        assert app.screen is screen
        assert screen.points.book["P1"] == Point(320.5, 40.0, 180.0, 15.0, "left", "pick here")
        assert screen.points.book.modified
        await pilot.press("c")
        await fill(pilot, app.screen, ["5", "0", "180", "15", "l"])    # in the dead zone: refused
        assert "dead zone" in str(app.screen.query_one("#target-error").render())
        await fill(pilot, app.screen, ["350", "300", "130", "0", "r"])  # inside the bundled cell's feeder
        error = str(app.screen.query_one("#target-error").render())
        assert "inside feeder" in error and "cannot be inside a body" in error
        await pilot.press("escape")
        await pilot.press("ctrl+z")
        await pilot.pause()
        assert screen.points.book["P1"] == Point(350.0, 0.0, 200.0, 0.0, "right", "pick here")
        assert not screen.points.book.modified and "Undid edit P1" in message(screen)


# ------------------------------------------------------------------ undo / redo
async def test_record_overwrite_rename_delete_are_undone_and_redone(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        book = lambda: screen.points.book.as_dict()                    # noqa: E731
        await pilot.press("p", "enter")                                # record P1 at home
        await pilot.pause()
        at_home = book()
        await pilot.press("5", "q", "o", "y")                          # overwrite P1 50° further
        await pilot.pause()
        moved = book()
        await pilot.press("n", "home", "ctrl+k", *"pick", "enter")     # rename to pick
        await pilot.pause()
        await pilot.press("x", "y")                                    # delete it
        await pilot.pause()
        assert book() == {}
        states = [{"pick": moved["P1"]}, moved, at_home, {}]
        labels = ["delete pick", "rename P1 to pick", "overwrite P1", "record P1"]
        for state, label in zip(states, labels):
            await pilot.press("ctrl+z")
            await pilot.pause()
            assert book() == state and f"Undid {label}" in message(screen)
        await pilot.press("ctrl+z")
        assert "Nothing to undo" in message(screen)
        for state, label in zip([*reversed(states[:-1]), {}], reversed(labels)):
            await pilot.press("ctrl+y")
            await pilot.pause()
            assert book() == state and f"Redid {label}" in message(screen)
        await pilot.press("ctrl+y")
        assert book() == {} and "Nothing to redo" in message(screen)


async def test_undo_of_a_record_asked_over_an_existing_name(workspace):
    async with teach_with_p1(workspace) as (app, pilot, screen):
        first = screen.points.book["P1"]
        await pilot.press("q", "p", "home", "ctrl+k", *"p1", "enter")
        await wait_for(pilot, lambda: isinstance(app.screen, ConfirmScreen), "the overwrite question")
        await pilot.press("y")
        await pilot.pause()
        assert screen.points.book["P1"] != first
        await pilot.press("ctrl+z")
        await pilot.pause()
        assert screen.points.book["P1"] == first


# ------------------------------------------------------------------ speed override
async def test_the_speed_override_is_shown_and_slows_the_moves_down(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        panel = screen.query_one(JogPanel)
        assert screen.speed_override == 100 and "speed 100%" in screen_text(app)
        full = screen.move_frames
        seen = []
        for _ in SPEED_OVERRIDES:
            await pilot.press("v")
            await pilot.pause()
            seen.append(screen.speed_override)
            assert f"speed {screen.speed_override}%" in str(panel.query_one("#jog-speed").render())
            assert screen.move_frames == pytest.approx(full * 100 / screen.speed_override, abs=1)
        assert seen == [10, 25, 50, 100]
        await pilot.click("#jog-speed")                              # the button cycles too
        await pilot.pause()
        assert screen.speed_override == 10

        # at 10 % the move takes ten times the frames of a move at 100 %
        screen.move_duration = 0.1
        start = app.session.q.copy()
        goal = start + np.array([0.3, 0.0, 0.0, 0.0])
        frames = []
        original = screen._move_tick

        def counting_tick() -> None:
            frames.append(1)
            original()

        screen._move_tick = counting_tick                             # the timer calls the wrapper
        screen.start_move(goal, "the goal")
        await arrive(pilot, screen)
        slow = len(frames)
        np.testing.assert_allclose(app.session.q, goal)
        await pilot.press("v", "v", "v")                              # 100 %
        frames.clear()
        screen.start_move(start, "the start")
        await arrive(pilot, screen)
        assert slow == 10 * len(frames)


async def test_the_pendant_fits_80x24_with_the_new_row(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        text = screen_text(app)
        assert "speed 100% (v)" in text and "type a target (t)" in text
        for button in screen.query("JogPanel Button"):
            assert button.region.right <= 80 and button.region.bottom <= 23
        await pilot.click("#jog-type")                                # the mouse opens the typed target
        await wait_for(pilot, lambda: isinstance(app.screen, TargetScreen), "the typed target dialog")
        here = point_from_q(app.session.robot, app.session.q)
        assert app.screen.texts()[:2] == joint_field_texts(app.session.q)[:2] and here.hand == "right"


async def test_a_typed_target_sent_in_one_burst_with_tabs(workspace):
    """``t 30<Tab>-45<Tab>100<Tab>5<Enter>`` arriving in one write (SSH, a paste) fills each field."""
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        screen.move_duration = 0.05
        for key in ["t", *"30", "tab", *"-45", "tab", *"100", "tab", *"5", "enter"]:
            event = events.Key(key, key if len(key) == 1 else None)
            event.set_sender(app)
            app.post_message(event)
        await wait_for(pilot, lambda: app.screen is screen and screen.history is not None and not screen.moving
                       and not np.allclose(app.session.q, app.session.robot.home()), "the move to the typed joints")
        np.testing.assert_allclose(app.session.q, [math.radians(30), math.radians(-45), 0.100, math.radians(5)],
                                   atol=1e-12)


# ------------------------------------------------------------------ contact (the bundled cell)
async def test_a_typed_pose_inside_the_feeder_is_refused_naming_it(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        before = app.session.q.copy()
        await pilot.press("m", "t")
        dialog = app.screen
        await fill(pilot, dialog, ["350", "300", "130", "0", "r"])         # feeder: z 100..160 mm
        assert app.screen is dialog
        error = str(dialog.query_one("#target-error").render())
        assert "target is not free" in error and "feeder" in error
        await pilot.press("escape")
        await pilot.pause()
        assert app.screen is screen and not screen.moving
        np.testing.assert_array_equal(app.session.q, before)


async def test_going_to_a_point_through_the_feeder_is_refused(workspace):
    save_points(workspace / "points.yaml", {"beyond": Point(350.0, 400.0, 130.0, 0.0, "right")})
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        robot = app.session.robot
        beside = robot.ik(np.array([0.350, 0.200, 0.130, 0.0]), "right", robot.home())   # 40 mm from it
        app.session.set_q(beside)
        screen.refresh_robot()
        await pilot.press("g")
        await pilot.pause()
        assert not screen.moving
        assert "Not moving to beyond: the way there is not free" in message(screen) and "feeder" in message(screen)
        np.testing.assert_array_equal(app.session.q, beside)
        await pilot.press("m", "5", "e", "e")             # world Z+ 100 mm: above the feeder
        screen.move_duration = 0.05
        lifted = app.session.q.copy()
        assert robot.fk(lifted)[2] > 0.2
        await pilot.press("t")
        await fill(pilot, app.screen, ["350", "400", "230", "0", "r"])     # over the top: free
        await arrive(pilot, screen)
        np.testing.assert_allclose(robot.fk(app.session.q)[:3], [0.350, 0.400, 0.230], atol=1e-9)


async def test_the_speed_override_does_not_change_under_a_running_move(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        screen.move_duration = 60.0                                  # still moving when v arrives
        screen.start_move(app.session.q + np.array([0.3, 0.0, 0.0, 0.0]), "the goal")
        assert screen.moving
        before = (screen.speed_override, screen.move_frames)
        await pilot.press("v")
        await pilot.pause()
        assert (screen.speed_override, screen.move_frames) == before and screen.moving
        assert "moving" in screen_text(app)
        await pilot.press("escape")
        await wait_for(pilot, lambda: not screen.moving, "the move to stop")

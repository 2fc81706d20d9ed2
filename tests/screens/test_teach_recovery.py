"""TEACH's recovery file: unsaved taught points written on every change, offered back on
the next start naming the points, removed when saved or discarded."""

from __future__ import annotations

import json

from screen_support import make_app, open_teach, teach_with_p1, wait_for
from textual import events

from scara_tui.language.points import Point, load_points, save_points
from scara_tui.teaching.points_file import points_from_json
from scara_tui.tui.screens.dialogs import ConfirmScreen
from scara_tui.tui.screens.teach import TeachScreen
from scara_tui.tui.screens.teach_recovery import NAMES_SHOWN, describe_changes
from scara_tui.workspace.recovery import POINTS_SUFFIX, SUFFIX, RecoveryStore


async def a_session_records_p1_and_ends_unsaved(workspace) -> None:
    async with teach_with_p1(workspace):
        pass


def recovery_files(workspace):
    folder = workspace / ".scara-recovery"
    return sorted(folder.glob(f"*{POINTS_SUFFIX}")) if folder.is_dir() else []


def recovered_points(workspace) -> dict[str, Point]:
    (path,) = recovery_files(workspace)
    record = json.loads(path.read_text())
    assert record["file"].startswith("points.yaml@")       # this session's own file
    return points_from_json(record["text"])


async def test_every_change_is_written_and_a_save_removes_the_file(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(app, pilot)
        assert recovery_files(workspace) == []
        await pilot.press("p", "enter")
        await pilot.pause()
        assert recovered_points(workspace) == screen.points.book.as_dict()    # at once, no timer
        await pilot.press("n", "home", "ctrl+k", *"pick", "enter")
        await pilot.pause()
        assert list(recovered_points(workspace)) == ["pick"]
        await pilot.press("ctrl+z")                                  # undo the rename: still unsaved
        await pilot.pause()
        assert list(recovered_points(workspace)) == ["P1"]
        await pilot.press("ctrl+z")                                  # undo the record: nothing unsaved
        await pilot.pause()
        assert recovery_files(workspace) == []
        await pilot.press("ctrl+y")
        await pilot.pause()
        assert list(recovered_points(workspace)) == ["P1"]
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert list(load_points(workspace / "points.yaml")) == ["P1"]
        assert recovery_files(workspace) == [] and not (workspace / ".scara-recovery").exists()


async def test_a_reload_that_drops_the_changes_removes_the_file(workspace):
    async with teach_with_p1(workspace) as (_, pilot, _):
        assert recovery_files(workspace)
        await pilot.press("ctrl+r", "y")
        await pilot.pause()
        assert recovery_files(workspace) == []


async def test_the_next_start_offers_the_points_back_naming_them(workspace):
    save_points(workspace / "points.yaml", {"P1": Point(350.0, 0.0, 200.0, 0.0, "right")})
    first = make_app(workspace)
    async with first.run_test(size=(80, 24)) as pilot:
        screen = await open_teach(first, pilot)
        await pilot.press("5", "q", "p", "home", "ctrl+k", *"lost_pick", "enter")
        await pilot.pause()
        taught = screen.points.book.as_dict()
    # the session ended without saving (the connection dropped): the file is as it was
    assert list(load_points(workspace / "points.yaml")) == ["P1"]

    second = make_app(workspace)
    async with second.run_test(size=(80, 24)) as pilot:
        await wait_for(pilot, lambda: isinstance(second.screen, ConfirmScreen), "the recovery offer on start")
        assert second.current_mode == "teach"                          # no key needed: TEACH opens with it
        question = second.screen.question
        assert "Restore the recovered points?" in question and "\n  new: lost_pick\n" in question
        assert "2 points" in question
        await pilot.press("y")
        await wait_for(pilot, lambda: isinstance(second.screen, TeachScreen), "TEACH again")
        screen = second.screen
        assert screen.points.book.as_dict() == taught and screen.points.book.modified
        points = screen.query_one("#teach-points")
        assert [points.get_option_at_index(i).id for i in range(points.option_count)] == ["P1", "lost_pick"]
        assert points.highlighted_option.id == "lost_pick"             # the recovered point is shown
        await pilot.press("ctrl+s")
        await pilot.pause()
    assert list(load_points(workspace / "points.yaml")) == ["P1", "lost_pick"]
    assert recovery_files(workspace) == []


async def test_declining_the_offer_removes_the_recovery(workspace):
    await a_session_records_p1_and_ends_unsaved(workspace)
    second = make_app(workspace)
    async with second.run_test(size=(80, 24)) as pilot:
        await wait_for(pilot, lambda: isinstance(second.screen, ConfirmScreen), "the recovery offer on start")
        assert second.current_mode == "teach"                          # no key needed: TEACH opens with it
        assert recovery_files(workspace)                               # kept while the question is open
        await pilot.press("n")
        await wait_for(pilot, lambda: isinstance(second.screen, TeachScreen), "TEACH again")
        assert second.screen.points.book.names() == [] and not second.screen.points.book.modified
    assert recovery_files(workspace) == []


async def test_teachs_recovery_and_the_editors_of_the_same_file_are_apart(workspace):
    await a_session_records_p1_and_ends_unsaved(workspace)
    editor_store = RecoveryStore(workspace)
    editor_store.save("points.yaml", "edited text", None)
    assert [r.relative for r in editor_store.pending()] == ["points.yaml"]
    assert editor_store.load("points.yaml").text == "edited text"
    assert list(recovered_points(workspace)) == ["P1"]             # TEACH's is untouched
    assert len(list((workspace / ".scara-recovery").glob(f"*{SUFFIX}"))) == 1


async def test_a_start_without_a_recovery_stays_on_the_menu(workspace):
    first = make_app(workspace)
    async with first.run_test(size=(80, 24)) as pilot:
        await open_teach(first, pilot)
        await pilot.press("p", "enter", "ctrl+s")
        await pilot.pause()
    second = make_app(workspace)
    async with second.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        assert second.current_mode == "menu" and not isinstance(second.screen, ConfirmScreen)


def test_the_offer_says_what_is_new_changed_and_deleted():
    a, b, c = Point(1.0, 0.0, 0.0), Point(2.0, 0.0, 0.0), Point(3.0, 0.0, 0.0)
    assert describe_changes({"P1": a, "P2": b}, {"p1": c, "P3": a}) == "new: P3; changed: p1; deleted: P2"
    many = {f"N{i}": a for i in range(NAMES_SHOWN + 3)}
    assert describe_changes({}, many).endswith(f"N{NAMES_SHOWN - 1} and 3 more")
    assert describe_changes({"P1": a, "P2": b}, {"P2": b, "P1": a}) == "the same points in another order"


async def test_a_recovery_that_cannot_be_written_is_said_once(workspace):
    (workspace / ".scara-recovery").write_text("a file where the folder should be")
    async with teach_with_p1(workspace) as (app, pilot, screen):
        await pilot.press("q", "p", "enter")
        await pilot.pause()
        warnings = [n.message for n in app._notifications if "recovery file" in n.message]
        assert len(warnings) == 1 and "TEACH" in warnings[0]
        assert screen.points.book.names() == ["P1", "P2"]          # teaching goes on


async def test_a_point_recorded_in_the_burst_that_opens_teach_is_written_too(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        for key in ("f3", "p", "enter"):                  # one write: TEACH is built while they wait
            event = events.Key(key, key if len(key) == 1 else None)
            event.set_sender(app)
            app.post_message(event)
        await wait_for(pilot, lambda: isinstance(app.screen, TeachScreen) and app.screen.points is not None
                       and app.screen.points.book.names() == ["P1"], "P1 recorded")
        assert list(recovered_points(workspace)) == ["P1"]


# ------------------------------------------------------------------ two sessions, one workspace
async def test_two_sessions_keep_their_own_recovery_and_one_save_leaves_the_other(workspace):
    alice, bob = make_app(workspace), make_app(workspace)
    async with alice.run_test(size=(80, 24)) as pa, bob.run_test(size=(80, 24)) as pb:
        screen_a = await open_teach(alice, pa)
        screen_b = await open_teach(bob, pb)
        assert not isinstance(bob.screen, ConfirmScreen)      # Alice's session is alive: nothing offered
        await pa.press("p", "home", "ctrl+k", *"alice", "enter")
        await pa.pause()
        await pb.press("5", "q", "p", "home", "ctrl+k", *"bob", "enter")
        await pb.pause()
        assert len(recovery_files(workspace)) == 2
        await pa.press("ctrl+s")
        await pa.pause()
        (left,) = recovery_files(workspace)                    # Alice's went with her save ...
        assert list(points_from_json(json.loads(left.read_text())["text"])) == ["bob"]   # ... Bob's stays
        assert screen_a.points.book.names() == ["alice"] and screen_b.points.book.names() == ["bob"]


async def test_two_dropped_sessions_are_offered_in_turn_and_merged(workspace):
    save_points(workspace / "points.yaml", {"P1": Point(350.0, 0.0, 200.0, 0.0, "right")})
    alice, bob = make_app(workspace), make_app(workspace)
    async with alice.run_test(size=(80, 24)) as pa, bob.run_test(size=(80, 24)) as pb:
        await open_teach(alice, pa)
        await open_teach(bob, pb)
        await pa.press("p", "home", "ctrl+k", *"alice", "enter")
        await pa.pause()
        await pb.press("5", "q", "o", "y")                     # Bob moves P1 ...
        await pb.pause()
        await pb.press("p", "home", "ctrl+k", *"bob", "enter")  # ... and teaches his own point
        await pb.pause()
        bobs_p1 = bob.screen.points.book["P1"]
    assert len(recovery_files(workspace)) == 2                  # both gone without saving

    carol = make_app(workspace)
    async with carol.run_test(size=(80, 24)) as pilot:
        await wait_for(pilot, lambda: isinstance(carol.screen, ConfirmScreen), "the first offer")
        assert "1 more recovered set" in carol.screen.question and "new: alice" in carol.screen.question
        await pilot.press("y")
        await wait_for(pilot, lambda: isinstance(carol.screen, ConfirmScreen) and "new: bob" in carol.screen.question,
                       "the second offer")
        assert "changed: P1" in carol.screen.question
        await pilot.press("y")
        await wait_for(pilot, lambda: isinstance(carol.screen, TeachScreen), "TEACH")
        book = carol.screen.points.book
        assert set(book.names()) == {"P1", "alice", "bob"} and book["P1"] == bobs_p1
        (mine,) = recovery_files(workspace)                      # both merged into Carol's own
        assert set(points_from_json(json.loads(mine.read_text())["text"])) == {"P1", "alice", "bob"}


def test_a_recovery_is_an_orphan_once_its_session_is_gone():
    import os
    import subprocess
    import sys

    from scara_tui.tui.screens import teach_recovery
    from scara_tui.workspace.recovery import process_running

    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    assert process_running(os.getpid()) and not process_running(child.pid)
    assert teach_recovery.orphaned(f"points.yaml@{child.pid}-0bad")
    live = teach_recovery.session_key("points.yaml")
    assert teach_recovery.orphaned(live)                         # ours, but no screen holds it
    teach_recovery._LIVE.add(live)
    try:
        assert not teach_recovery.orphaned(live)
    finally:
        teach_recovery._LIVE.discard(live)
    assert teach_recovery.orphaned("points.yaml@nonsense")
    # exited but not yet reaped (a zombie) is gone too: its session writes nothing any more
    zombie = subprocess.Popen([sys.executable, "-c", "pass"])
    for _ in range(10**7):
        if not process_running(zombie.pid):
            break
    assert not process_running(zombie.pid)
    assert os.waitpid(zombie.pid, os.WNOHANG)[0] == zombie.pid    # it was there, unreaped, until now
    zombie.returncode = 0

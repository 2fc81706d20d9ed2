"""The application shell: main menu, mode switching, demo offer, quit guard, palette."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from screen_support import make_app

from scara_tui.tui.screens.dialogs import ConfirmScreen
from scara_tui.tui.screens.menu import MenuScreen
from scara_tui.workspace.folder import demo_folder


@pytest.fixture
def workspace(tmp_path):
    target = tmp_path / "ws"
    shutil.copytree(demo_folder(), target)
    return target


async def test_empty_folder_offers_the_demo_and_copies_it(tmp_path):
    app = make_app(tmp_path / "empty")
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        assert isinstance(app.screen, ConfirmScreen)
        await pilot.press("y")
        await pilot.pause()
        assert isinstance(app.screen, MenuScreen)
        assert (tmp_path / "empty" / "demo.prg").exists()
        assert app.session.program == tmp_path / "empty" / "demo.prg"
        assert "demo.prg" in app.sub_title


async def test_declining_the_demo_leaves_the_folder_empty(tmp_path):
    app = make_app(tmp_path / "empty")
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        await pilot.press("n")
        await pilot.pause()
        assert isinstance(app.screen, MenuScreen)
        assert not any((tmp_path / "empty").iterdir())


async def test_menu_shows_robot_and_workspace(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        info = str(app.screen.query_one("#menu-info").render())
        assert "FARA" in info and str(workspace) in info


async def test_letters_and_function_keys_switch_modes(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        for mode, key, letter in (("view", "f2", "v"), ("teach", "f3", "t"), ("program", "f4", "p"),
                                  ("evaluate", "f5", "e"), ("files", "f6", "f"), ("edit", "f7", "d")):
            await pilot.press("f1")
            await pilot.pause()
            assert app.current_mode == "menu"
            await pilot.press(letter)
            await pilot.pause()
            assert app.current_mode == mode, (mode, letter)
            await pilot.press("f1")
            await pilot.pause()
            await pilot.press(key)
            await pilot.pause()
            assert app.current_mode == mode, (mode, key)


async def test_quit_from_menu_exits(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        await pilot.press("q")
        await pilot.pause()
    assert app.return_code == 0


async def test_quit_with_unsaved_work_asks_first(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        app.screen.unsaved_changes = lambda: ["points.yaml"]  # a screen reporting unsaved work
        await pilot.press("f10")
        await pilot.pause()
        assert isinstance(app.screen, ConfirmScreen)
        assert "points.yaml" in str(app.screen.query_one("#question").render())
        await pilot.press("n")
        await pilot.pause()
        assert isinstance(app.screen, MenuScreen) and app.is_running


async def test_palette_offers_every_mode(workspace):
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        titles = [command.title for command in app.get_system_commands(app.screen)]
        for name in ("View", "Teach", "Program", "Evaluate", "Files", "Edit"):
            assert any(t.startswith(name) for t in titles), name
        assert any("ASCII" in t for t in titles)


def test_menu_snapshot(snap_compare, tmp_path, monkeypatch):
    fixed = tmp_path / "scara-snapshot-ws"       # shown as ~/scara-snapshot-ws: no machine's tmp path
    monkeypatch.setenv("HOME", str(tmp_path))
    shutil.copytree(demo_folder(), fixed)
    app = make_app(fixed)
    assert snap_compare(app, terminal_size=(80, 24))


def test_the_menu_shows_the_folder_under_home_with_a_tilde(tmp_path, monkeypatch):
    from scara_tui.tui.screens.menu import display_folder

    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert display_folder(tmp_path / "home" / "cell 1") == str(Path("~") / "cell 1")
    assert display_folder(tmp_path / "home") == "~"
    assert display_folder(tmp_path / "elsewhere") == str(tmp_path / "elsewhere")


async def test_workspace_keymap_remaps_a_binding_by_id(workspace):
    (workspace / "keymap.yaml").write_text('app.view: "f11"\n', encoding="utf-8")   # F12 is full text
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        await pilot.press("f2")          # no longer bound to VIEW
        await pilot.pause()
        assert app.current_mode == "menu"
        await pilot.press("f11")
        await pilot.pause()
        assert app.current_mode == "view"


async def test_a_bad_keymap_is_reported_not_fatal(workspace):
    (workspace / "keymap.yaml").write_text("app.view: [1, 2]\n", encoding="utf-8")
    app = make_app(workspace)
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        assert isinstance(app.screen, MenuScreen)
        assert any("keymap" in n.message and "app.view" in n.message for n in app._notifications)

"""Keys in a burst (one write, as over SSH): how long the app takes to handle them with its
key order (tui/key_order.OrderedKeysApp: each key once the one before is done) against
Textual's own routing (the same app with the ordering bypassed), per key.

EDIT: a line of 200 characters typed into the text; VIEW: the camera's four numbers typed
40 times (e, θ Tab φ Tab ρ Tab D Enter). Run by hand: ``.venv/bin/python benchmarks/bench_key_burst.py``.
"""

from __future__ import annotations

import asyncio
import shutil
import tempfile
import time
from pathlib import Path

from textual.app import App

import scara_tui.tui.app as app_module
from scara_tui.tui.app import ScaraApp
from scara_tui.tui.key_order import keys_of_text
from scara_tui.tui.session import Session
from scara_tui.workspace.folder import Workspace, demo_folder

LINE = "PRINT " + "x" * 194
CAMERA = "e10\t60\t2000\t4\r" * 40


class UnorderedApp(ScaraApp):
    """The same app with Textual's own key routing (the burst bug included)."""

    CSS_PATH = Path(app_module.__file__).parent / ScaraApp.CSS_PATH

    async def on_event(self, event) -> None:  # type: ignore[no-untyped-def]
        await App.on_event(self, event)


async def burst_time(app_class: type[ScaraApp], mode: str, text: str, done) -> tuple[float, bool]:  # type: ignore[no-untyped-def]
    """Seconds from posting ``text``'s keys at once until ``done(app)`` (or 30 s), and whether it was."""
    with tempfile.TemporaryDirectory() as folder:
        workspace = Path(folder) / "ws"
        shutil.copytree(demo_folder(), workspace)
        app = app_class(Session(Workspace(workspace)))
        async with app.run_test(size=(80, 24)) as pilot:
            await pilot.press(mode)
            for _ in range(20):
                await pilot.pause()
            if mode == "f7":
                await pilot.press("ctrl+end")
                await pilot.pause()
            started = time.perf_counter()
            for key in keys_of_text(text):
                key.set_sender(app)
                app.post_message(key)
            while not done(app) and time.perf_counter() - started < 30.0:
                await asyncio.sleep(0.005)
            return time.perf_counter() - started, done(app)


def editor_done(app) -> bool:  # type: ignore[no-untyped-def]
    return app.screen.text_area.text.rstrip("\n").endswith(LINE)


def view_done(app) -> bool:  # type: ignore[no-untyped-def]
    screen = app.screen
    return (screen.focused is screen.active_view and screen.field_texts()["D"] == "4.00"
            and screen.field_texts()["theta"] == "10.0")


async def main() -> None:
    for label, mode, text, done in (("EDIT, 200 characters", "f7", LINE, editor_done),
                                    ("VIEW, 40 camera entries", "f2", CAMERA, view_done)):
        keys = len(keys_of_text(text))
        for name, cls in (("ordered", ScaraApp), ("Textual's routing", UnorderedApp)):
            seconds, ok = await burst_time(cls, mode, text, done)
            result = f"{seconds * 1000 / keys:6.2f} ms a key, {seconds:5.2f} s in all" if ok else "never right (30 s)"
            print(f"{label:26s} {name:18s} {result}")


if __name__ == "__main__":
    asyncio.run(main())

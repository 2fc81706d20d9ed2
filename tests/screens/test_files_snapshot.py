"""FILES at 80x24: the listing with kinds, sizes and times, and the preview."""

from __future__ import annotations

import os
import shutil
import time

import pytest
from screen_support import make_app, make_workspace

FIXED_TIME = 1_765_000_000          # shown as the files' modification time (UTC)


@pytest.fixture
def utc(monkeypatch):
    monkeypatch.setenv("TZ", "UTC")
    time.tzset()
    yield
    monkeypatch.undo()
    time.tzset()


def test_files_screen_80x24(snap_compare, tmp_path_factory, utc):
    folder = tmp_path_factory.getbasetemp() / "snap-files" / "ws"
    shutil.rmtree(folder, ignore_errors=True)
    make_workspace(folder)
    for path in folder.rglob("*"):
        os.utime(path, (FIXED_TIME, FIXED_TIME))
    app = make_app(folder)

    async def run_before(pilot):
        await pilot.pause()
        await pilot.press("f6")
        await pilot.pause()
        await pilot.press("down", "down", "down")        # points.yaml: its preview on the right
        await pilot.pause()

    assert snap_compare(app, terminal_size=(80, 24), run_before=run_before)

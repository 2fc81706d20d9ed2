"""EDIT at 80x24: highlighting, line numbers, a check's marks and problem list."""

from __future__ import annotations

import shutil

from screen_support import make_app, make_workspace

PROGRAM = """' pick and place
SPEED 50            ; percent of the joint limits
P2 = P1 + X(20)
MOVEE P1, P2/L
FOR I = 1 TO 3
  GO XY(300, 100 * I, 150, 0)
NEXT I
PRINT "done", SIN(30)
"""


def test_editor_with_a_checked_program_80x24(snap_compare, tmp_path_factory):
    folder = tmp_path_factory.getbasetemp() / "snap-edit" / "ws"
    shutil.rmtree(folder, ignore_errors=True)
    make_workspace(folder, PROGRAM)
    app = make_app(folder)

    async def run_before(pilot):
        await pilot.pause()
        await pilot.press("f7")
        await pilot.pause()
        await pilot.press("f8")
        await pilot.app.workers.wait_for_complete()
        await pilot.pause()
        pilot.app.clear_notifications()
        await pilot.pause()

    assert snap_compare(app, terminal_size=(80, 24), run_before=run_before)

"""EVALUATE at 80x24 on a made-up (deterministic) run: joints, world and summary views."""

from __future__ import annotations

import pytest
from test_evaluate_logic import synthetic_result

from scara_tui.engine.evaluate import evaluate
from scara_tui.runs.record import RunRecord
from scara_tui.tui.app import ScaraApp
from scara_tui.tui.session import Session
from scara_tui.workspace.folder import Workspace


def make_app(tmp_path) -> ScaraApp:
    session = Session(Workspace(tmp_path / "ws"))
    (tmp_path / "ws" / "demo.prg").write_text("HOME\n")
    result = synthetic_result()
    session.add_run(RunRecord("demo.prg #1 (ideal)", None, result, evaluate(result), segment_lines=(7, 9)))
    return ScaraApp(session)


@pytest.mark.parametrize("keys", [["1", "p"], ["a"], ["w"], ["s"]], ids=["joint", "all", "world", "summary"])
def test_evaluate_views_80x24(snap_compare, tmp_path, keys):
    async def run_before(pilot):
        await pilot.pause()
        await pilot.press("f5")
        await pilot.pause()
        await pilot.press(*keys)
        await pilot.pause()

    assert snap_compare(make_app(tmp_path), terminal_size=(80, 24), run_before=run_before)

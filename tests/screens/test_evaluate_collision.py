"""EVALUATE at 80x24 after a real run in the bundled cell: the clearance view (k: clearance versus
time, planned and simulated, the margin line) and the summary's smallest clearance per motion."""

from __future__ import annotations

import shutil

import numpy as np
from screen_support import wait_for

from scara_tui.runs.evaluation_view import ACTUAL, DESIRED, LIMIT
from scara_tui.tui.app import ScaraApp
from scara_tui.tui.session import Session
from scara_tui.tui.widgets.plots import EvaluationPlot
from scara_tui.tui.widgets.summary_table import SummaryTable
from scara_tui.workspace.folder import Workspace, demo_folder

PROGRAM = """SPEED 60
JUMP PICK LIMZ AUTO
GO P1
HOME
"""


async def test_evaluate_plots_the_clearance_and_lists_it_per_motion(tmp_path):
    folder = tmp_path / "ws"
    folder.mkdir()
    shutil.copy(demo_folder() / "points.yaml", folder / "points.yaml")
    (folder / "demo.prg").write_text(PROGRAM, encoding="utf-8")
    app = ScaraApp(Session(Workspace(folder)))
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("f4")
        await wait_for(pilot, lambda: type(app.screen).__name__ == "ProgramScreen", "PROGRAM")
        await pilot.press("r")
        await pilot.app.workers.wait_for_complete()
        await wait_for(pilot, lambda: len(app.session.runs) == 1, "the run")
        clearance = app.session.runs[0].clearance
        await pilot.press("f5", "k")
        plot = app.screen.query_one("#clearance-plot", EvaluationPlot)
        await wait_for(pilot, lambda: plot.data is not None, "the clearance plot")
        data = plot.data
        assert data.title == "clearance [mm]" and plot.size.height >= 15          # the whole view
        roles = {s.label: s.role for s in data.series}
        assert roles["planned"] == DESIRED and roles["simulated"] == ACTUAL
        margin = next(s for s in data.series if s.role == LIMIT and s.label.startswith("margin"))
        np.testing.assert_allclose(margin.y, clearance.margin * 1000.0)
        planned = next(s for s in data.series if s.label == "planned")
        assert planned.y.min() == clearance.planned.clearances.min() * 1000.0
        await pilot.press("s")
        table = app.screen.query_one(SummaryTable)
        await wait_for(pilot, lambda: table.row_count > 0, "the summary")
        labels = [str(table.get_row_at(i)[0]) for i in range(table.row_count)]
        assert "min clearance plan" in labels and "min clearance sim" in labels
        motions = [label for label in labels if label.startswith("motion ")]
        assert len(motions) == len(clearance.planned.motions) and "motion 1 line 2" in motions

"""The PROGRAM screen's Textual-free runner: what a run hands to the evaluation screens."""

from __future__ import annotations

import shutil

import numpy as np

from scara_tui.engine import ControllerConfig
from scara_tui.language.points import load_points
from scara_tui.runs.evaluation_view import run_view
from scara_tui.runs.runner import Runner
from scara_tui.workspace.folder import Workspace, demo_folder


def test_a_run_carries_its_via_points_and_evaluation_marks_them(tmp_path):
    folder = tmp_path / "ws"
    shutil.copytree(demo_folder(), folder)
    workspace = Workspace(folder)
    (folder / "vias.prg").write_text("GO P1\nMOVE P2, P3\nJUMP P4\n", encoding="utf-8")
    outcome = Runner(workspace).run_program(folder / "vias.prg", workspace.robot.home(), ControllerConfig())
    points = load_points(folder / "points.yaml")
    expected = [[points[n].x, points[n].y, points[n].z] for n in ("P1", "P2", "P3", "P4")]
    record = outcome.record("vias")
    assert record.via_point_names == ("P1", "P2", "P3", "P4")
    np.testing.assert_allclose(record.via_points_mm, expected)
    view = run_view(record)
    np.testing.assert_allclose(view.via_points_mm, expected)

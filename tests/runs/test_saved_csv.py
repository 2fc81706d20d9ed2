"""A saved run's CSV read back: the reader uses the writer's column table (CSV_COLUMNS), the
series come back within the CSV's printed precision, and files of the older layout still load."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from scara_tui.core.errors import ScaraError
from scara_tui.engine.control import ControllerConfig
from scara_tui.engine.evaluate import CSV_COLUMNS, CSV_HEADER
from scara_tui.runs.runner import Runner
from scara_tui.runs.saved import export_run, load_run
from scara_tui.workspace.folder import Workspace, demo_folder

#: %.9g keeps 9 significant digits: half a unit of the 9th digit, relative.
PRINTED = 5.0e-9


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    folder = tmp_path_factory.mktemp("saved") / "ws"
    shutil.copytree(demo_folder(), folder)
    workspace = Workspace(folder)
    outcome = Runner(workspace).run_program(folder / "demo.prg", workspace.robot.home(), ControllerConfig(bandwidth=50.0))
    record = outcome.record("demo.prg #1")
    csv_path, json_path = export_run(record, workspace.results_folder, full_rate=True)
    return workspace, record, csv_path, json_path


def test_a_saved_run_comes_back_within_the_printed_precision(saved):
    workspace, record, _csv, json_path = saved
    loaded = load_run(json_path, workspace)
    assert loaded is not None
    before, after = record.result, loaded.result
    assert after.t.size == before.t.size
    np.testing.assert_array_equal(after.segment, before.segment)
    for name in ("t", "q_d", "q", "qd_d", "qd", "tau", "tau_cmd", "x_d", "x"):
        np.testing.assert_allclose(getattr(after, name), getattr(before, name), rtol=PRINTED * 1.01, atol=1e-300,
                                   err_msg=name)
    ev0, ev1 = record.evaluation, loaded.evaluation
    assert ev1.path_deviation_max_mm == pytest.approx(ev0.path_deviation_max_mm, rel=1e-6)
    np.testing.assert_allclose(ev1.peak_effort, ev0.peak_effort, rtol=1e-8)
    assert ev1.cycle_time == ev0.cycle_time


def test_the_reader_takes_every_column_of_the_table(saved, tmp_path):
    _workspace, _record, csv_path, _json = saved
    header = csv_path.read_text(encoding="utf-8").split("\n", 1)[0]
    assert header == CSV_HEADER
    series = {c.series for c in CSV_COLUMNS}
    # what the reader rebuilds, and the two it derives again from the others
    assert series == {"t", "segment", "q_d", "q", "qd_d", "qd", "tau", "commanded_effort", "x_d", "x",
                      "error", "path_deviation"}


def _rewrite(csv_path: Path, keep) -> None:
    lines = csv_path.read_text(encoding="utf-8").splitlines()
    names = lines[0].split(",")
    chosen = [i for i, name in enumerate(names) if keep(name)]
    csv_path.write_text("\n".join(",".join(line.split(",")[i] for i in chosen) for line in lines) + "\n",
                        encoding="utf-8")


@pytest.fixture
def copy(saved, tmp_path):
    """A copy of the saved pair in a workspace of its own (each test may spoil it)."""
    workspace, record, csv_path, json_path = saved
    folder = tmp_path / "ws"
    shutil.copytree(workspace.folder, folder)
    again = Workspace(folder)
    return again, record, folder / "results" / csv_path.name, folder / "results" / json_path.name


def test_a_file_from_before_the_commanded_effort_loads_with_the_applied_one(copy):
    workspace, record, csv_path, json_path = copy
    _rewrite(csv_path, lambda name: "_commanded_" not in name)
    loaded = load_run(json_path, workspace)
    assert loaded is not None and loaded.result.tau_cmd is None
    np.testing.assert_allclose(loaded.result.commanded_effort, record.result.tau, rtol=PRINTED * 1.01)


def test_a_missing_column_is_named(copy):
    workspace, _record, csv_path, json_path = copy
    _rewrite(csv_path, lambda name: name != "d3_rate_mm_s")
    with pytest.raises(ScaraError, match="column d3_rate_mm_s is missing"):
        load_run(json_path, workspace)


@pytest.mark.parametrize("body, message", [
    ("", "is empty"),
    (CSV_HEADER + "\n", "no time series"),
    (CSV_HEADER + "\n" + ",".join(["1"] * len(CSV_COLUMNS)) + "\n", "no time series"),
    (CSV_HEADER + "\n" + ",".join(["1"] * len(CSV_COLUMNS)) + "\n" + ",".join(["x"] * len(CSV_COLUMNS)) + "\n",
     "not a number"),
    (CSV_HEADER + "\n" + "1,2\n3,4\n", "no time series|not a number"),
])
def test_a_malformed_csv_is_refused_with_its_reason(copy, body, message):
    workspace, _record, csv_path, json_path = copy
    csv_path.write_text(body, encoding="utf-8")
    with pytest.raises(ScaraError, match=message):
        load_run(json_path, workspace)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_in_place_of_the_csv_is_refused_without_blocking(copy):
    workspace, _record, csv_path, json_path = copy
    csv_path.unlink()
    os.mkfifo(csv_path)
    with pytest.raises(ScaraError, match="not a regular file"):
        load_run(json_path, workspace)


def test_a_json_that_is_not_a_saved_run_or_cannot_be_read_is_none(copy):
    workspace, _record, _csv, json_path = copy
    json_path.write_bytes(b"\xff\xfe not text")
    assert load_run(json_path, workspace) is None
    json_path.unlink()
    os.mkfifo(json_path)                                    # read_bounded refuses it, never waits
    assert load_run(json_path, workspace) is None

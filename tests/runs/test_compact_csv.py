"""A saved run's CSV is compact by default (a row every 10 ms, the first and last samples kept)
and full-rate on request; both load back, the compact one on its own spacing."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from scara_tui.engine.control import ControllerConfig
from scara_tui.engine.evaluate import COMPACT_CSV_STEP_S, csv_samples, csv_stride
from scara_tui.runs.runner import Runner
from scara_tui.runs.saved import export_run, load_run
from scara_tui.workspace.folder import Workspace, demo_folder


class _Times:
    def __init__(self, n: int, dt: float) -> None:
        self.t = np.arange(n) * dt
        self.dt = dt


@given(st.integers(1, 5000), st.sampled_from([1e-4, 5e-4, 1e-3, 2.25e-3, 0.01]),
       st.one_of(st.none(), st.floats(1e-4, 0.2)))
def test_the_rows_are_evenly_spaced_from_the_first_sample_and_end_on_the_last(n, dt, step):
    index = csv_samples(_Times(n, dt), step)
    stride = csv_stride(dt, step)
    assert index[0] == 0 and index[-1] == n - 1
    assert np.all(np.diff(index[:-1]) == stride) and 0 < index[-1] - index[-2] <= stride if index.size > 1 else True
    if step is None or step <= dt:
        assert stride == 1 and index.size == n
    else:
        assert abs(stride * dt - step) <= dt / 2 + 1e-12       # the nearest whole number of steps


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    folder = tmp_path_factory.mktemp("ws") / "ws"
    shutil.copytree(demo_folder(), folder)
    workspace = Workspace(folder)
    outcome = Runner(workspace).run_program(folder / "demo.prg", workspace.robot.home(), ControllerConfig())
    record = outcome.record("demo.prg #1")
    compact = export_run(record, workspace.results_folder)
    full = export_run(record, workspace.results_folder, full_rate=True)
    return workspace, record, compact, full


def test_the_default_csv_is_ten_times_smaller_and_full_rate_has_every_step(saved):
    _workspace, record, (compact_csv, _), (full_csv, _) = saved
    n = record.result.t.size
    compact_rows = Path(compact_csv).read_text().splitlines()[1:]
    full_rows = Path(full_csv).read_text().splitlines()[1:]
    assert len(full_rows) == n
    assert len(compact_rows) == pytest.approx(n * record.result.dt / COMPACT_CSV_STEP_S, abs=2)
    assert Path(full_csv).stat().st_size > 8 * Path(compact_csv).stat().st_size
    times = np.array([float(r.split(",", 1)[0]) for r in compact_rows])
    np.testing.assert_allclose(np.diff(times[:-1]), COMPACT_CSV_STEP_S, atol=1e-9)
    assert times[-1] == pytest.approx(record.result.t[-1])


def test_both_load_back_the_full_rate_exactly_the_compact_on_its_spacing(saved):
    workspace, record, (_, compact_json), (_, full_json) = saved
    full = load_run(full_json, workspace)
    compact = load_run(compact_json, workspace)
    assert full is not None and compact is not None
    np.testing.assert_allclose(full.result.q, record.result.q, rtol=1e-7, atol=1e-9)
    assert full.result.dt == pytest.approx(record.result.dt)
    assert compact.result.dt == pytest.approx(COMPACT_CSV_STEP_S)
    step = csv_stride(record.result.dt, COMPACT_CSV_STEP_S)
    np.testing.assert_allclose(compact.result.q[:-1], record.result.q[::step][:compact.result.t.size - 1],
                               rtol=1e-7, atol=1e-9)
    a, b = record.evaluation, compact.evaluation              # the figures, from 10 ms samples
    assert b.cycle_time == pytest.approx(a.cycle_time)
    np.testing.assert_allclose(b.position_error_max, a.position_error_max, rtol=0.1, atol=1e-6)
    assert b.path_deviation_max_mm == pytest.approx(a.path_deviation_max_mm, rel=0.1, abs=0.01)

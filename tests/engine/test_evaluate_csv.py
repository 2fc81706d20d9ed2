"""The CSV time series: streamed block by block, byte for byte what the one-string writer
wrote, with bounded extra memory, and one column table (CSV_COLUMNS) for writer and reader."""

from __future__ import annotations

import io
import re
import stat
import sys
import tracemalloc
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from references import SineReference

from scara_tui.core.units import DEG_PER_RAD, EFFORT_IDS, EFFORT_NAMES, JOINT_IDS, JOINT_SCALE, JOINT_UNITS, MM_PER_M
from scara_tui.engine import ControllerConfig, SimulationResult, load_robot, simulate, simulate_batch
from scara_tui.engine.evaluate import CSV_COLUMNS, CSV_HEADER, csv_chunks, evaluate, path_deviation

ROBOT = load_robot()
DOCS = Path(__file__).resolve().parents[2] / "docs" / "headless.md"


def old_csv_text(res: SimulationResult) -> str:
    """The writer before streaming (Evaluation.csv_text up to 0.1): one table, np.savetxt."""
    columns = [("t_s", res.t), ("segment", res.segment.astype(float))]
    for j in range(4):
        name, unit, scale = JOINT_IDS[j], JOINT_UNITS[j], JOINT_SCALE[j]
        effort, eunit = EFFORT_NAMES[j], EFFORT_IDS[j]
        columns += [
            (f"{name}_desired_{unit}", res.q_d[:, j] * scale), (f"{name}_{unit}", res.q[:, j] * scale),
            (f"{name}_error_{unit}", res.error[:, j] * scale),
            (f"{name}_rate_desired_{unit}_s", res.qd_d[:, j] * scale), (f"{name}_rate_{unit}_s", res.qd[:, j] * scale),
            (f"{name}_{effort}_{eunit}", res.tau[:, j]),
            (f"{name}_{effort}_commanded_{eunit}", res.commanded_effort[:, j]),
        ]
    for prefix, pose in (("desired_", res.x_d), ("", res.x)):
        columns += [(f"{prefix}{axis}_mm", pose[:, i] * MM_PER_M) for i, axis in enumerate("xyz")]
        columns.append((f"{prefix}roll_deg", pose[:, 3] * DEG_PER_RAD))
    columns.append(("path_deviation_mm", path_deviation(res) * MM_PER_M))
    table = np.column_stack([values for _, values in columns])
    buffer = io.StringIO()
    np.savetxt(buffer, table, fmt="%.9g", delimiter=",", header=",".join(n for n, _ in columns), comments="")
    return buffer.getvalue()


def swing(duration: float = 1.5) -> SineReference:
    return SineReference(np.array([0.0, 1.2, 0.1, 0.0]), np.array([0.8, 0.3, 0.02, 1.0]), 6.0, duration, True)


def long_result(n: int) -> SimulationResult:
    """A run of n samples built from arrays (no simulation): every series varies."""
    t = np.arange(n) * 1e-3
    wave = np.sin(np.outer(t, [1.0, 1.3, 1.7, 2.3]))
    q_d = np.array([0.0, 1.2, 0.1, 0.0]) + 0.5 * wave
    q = q_d + 1e-4 * np.cos(np.outer(t, [3.0, 5.0, 7.0, 11.0]))
    rate = np.cos(np.outer(t, [1.0, 1.3, 1.7, 2.3]))
    return SimulationResult(t=t, q_d=q_d, qd_d=rate, qdd_d=-wave, q=q, qd=1.01 * rate, tau=3.0 * wave,
                            x_d=ROBOT.fk(q_d), x=ROBOT.fk(q), segment=(t // 7.0).astype(np.int64), events=(),
                            robot=ROBOT, controller=ControllerConfig(), dt=1e-3, tau_cmd=3.1 * wave,
                            planned_duration=float(t[-1]))


def test_streamed_csv_is_byte_for_byte_the_old_one_on_a_simulated_run(tmp_path):
    result = simulate(ROBOT, swing())
    old = old_csv_text(result)
    ev = evaluate(result)
    assert ev.csv_text() == old
    for rows in (1, 7, 1000, 10 ** 6):                      # block boundaries anywhere
        assert "".join(csv_chunks(result, rows)) == old
    ev.write_csv(tmp_path / "run.csv")
    assert (tmp_path / "run.csv").read_bytes() == old.encode("utf-8")
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_streamed_csv_is_the_old_one_without_a_commanded_series_and_after_a_divergence():
    result = simulate(ROBOT, swing(0.3))
    rebuilt = replace(result, tau_cmd=None)                  # a saved run read back
    assert "".join(csv_chunks(rebuilt, 13)) == old_csv_text(rebuilt)
    batch = simulate_batch(ROBOT, swing(), [ControllerConfig(), ControllerConfig(bandwidth=3000.0, saturate=False)])
    diverged = batch.result(1)
    assert np.isnan(diverged.q).any()                        # NaN rows after the divergence
    text = "".join(csv_chunks(diverged, 11))
    assert text == old_csv_text(diverged) and ",nan," in text


def test_the_header_is_the_column_table_and_the_documented_columns():
    result = simulate(ROBOT, swing(0.05))
    header = evaluate(result).csv_text().splitlines()[0]
    assert header == CSV_HEADER == ",".join(c.name for c in CSV_COLUMNS)
    assert len(set(header.split(","))) == len(CSV_COLUMNS) == 39
    section = DOCS.read_text(encoding="utf-8").split("## The CSV time series", 1)[1]
    block = re.search(r"```text\n(.*?)```", section, re.S)
    assert block is not None, "docs/headless.md lists the CSV header in a text block"
    assert "".join(block.group(1).split()) == header


def test_writing_a_csv_adds_a_small_bounded_amount_of_memory(tmp_path):
    """tracemalloc sees numpy's buffers too: the peak while writing is one block of rows, not
    the table or the text (the old writer needed about 5 times the result's own size). A small
    run with small blocks keeps the test quick under tracemalloc: the extra memory follows the
    block, not the run (CSV_CHUNK_ROWS = 250 rows is about 0.7 MB)."""
    result, rows = long_result(8_000), 50
    own = sum(getattr(result, name).nbytes for name in ("t", "q_d", "qd_d", "qdd_d", "q", "qd", "tau", "tau_cmd",
                                                       "x_d", "x", "segment"))
    ev = evaluate(result)
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        ev.write_csv(tmp_path / "run.csv", rows)
        extra = tracemalloc.get_traced_memory()[1] - before
    finally:
        tracemalloc.stop()
    assert (tmp_path / "run.csv").stat().st_size > own       # the text is larger than the arrays
    assert extra < 0.10 * own, f"writing added {extra} bytes for a {own}-byte result"
    assert extra < rows * 4000                                # one block: about 2.7 kB a row


def test_write_csv_is_atomic_and_a_failing_write_leaves_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "run.csv"
    target.write_text("old\n", encoding="utf-8")
    target.chmod(0o640)
    ev = evaluate(long_result(3000))

    def broken(result, rows=None, step_s=None):
        yield CSV_HEADER + "\n"
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(sys.modules["scara_tui.engine.evaluate"], "csv_chunks", broken)
    with pytest.raises(OSError):
        ev.write_csv(target)
    assert target.read_text(encoding="utf-8") == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv"]
    monkeypatch.undo()
    ev.write_csv(target)
    assert target.read_text(encoding="utf-8") == ev.csv_text()
    assert stat.S_IMODE(target.stat().st_mode) == 0o640


def test_csv_rows_must_be_positive():
    with pytest.raises(ValueError):
        list(csv_chunks(long_result(5), 0))

"""Memory of a run: bytes kept per simulated step, the evaluation's and the CSV writer's extra
memory, and the peak RSS of ``scara-tui run -q`` with and without ``--csv``.

Run by hand:  .venv/bin/python benchmarks/bench_memory.py [--full]

Each figure is printed beside its reference:

* bytes per step: tracemalloc (which sees numpy's buffers) over ``simulate_plan`` and
  ``evaluate``, beside plain numpy arrays of the same shapes (t, segment and nine (N, 4)
  float64 series) — the figure behind ``BYTES_PER_STEP`` and the default ``max_steps`` in
  ``scara_tui/language/limits.py``;
* CSV writing: time per row and extra memory of ``Evaluation.write_csv`` (streamed in blocks),
  beside the old writer (one table, ``np.savetxt`` into one string) on the same run;
* peak RSS (``os.wait4`` of each child): ``GO P1 / DELAY 3500 / HOME`` with the default bounds
  (refused by ``max_steps``), a program at the default bound (1 590 s at dt = 1 ms), each with
  and without ``--csv``, beside a process that only imports numpy. ``--full`` also runs the
  DELAY 3500 program at the old bound (``--max-steps 4000000``), the case the issue measured.
  The CSV written at the bound is then read back as EVALUATE loads a saved run, beside the
  reader before it (the whole text, then Python lists of floats).

Before the fix (commit 5282efc, this 2-core machine) the DELAY 3500 program ran within the
default bounds: peak RSS 1.81 GB without ``--csv``, 5.56 GB with it (a 1.25 GB CSV built in
memory).
"""

from __future__ import annotations

import io
import os
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
POINTS = ROOT / "programs" / "points.yaml"
SERIES = ("t", "q_d", "qd_d", "qdd_d", "q", "qd", "tau", "tau_cmd", "x_d", "x", "segment")


def _plan(folder: Path, seconds: float):
    from scara_tui.language.limits import Limits
    from scara_tui.runs.inputs import load_program

    program = folder / "p.prg"
    program.write_text(f"GO P1\nDELAY {seconds:g}\nHOME\n", encoding="utf-8")
    loaded = load_program(str(program), None, str(POINTS), Limits(max_steps=10 ** 8))
    return loaded.interpreter.execute_program(loaded.text, loaded.name)


def _numpy_reference(n: int) -> int:
    """Bytes tracemalloc sees for plain numpy arrays of a result's shapes."""
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    arrays = [np.empty(n), np.empty(n, dtype=np.int64)] + [np.empty((n, 4)) for _ in range(9)]
    used = tracemalloc.get_traced_memory()[0] - before
    tracemalloc.stop()
    del arrays
    return used


def bytes_per_step(folder: Path) -> object:
    from scara_tui.engine import ControllerConfig
    from scara_tui.engine.evaluate import evaluate
    from scara_tui.language.limits import BYTES_PER_STEP
    from scara_tui.runs.simulation import simulate_plan

    plan = _plan(folder, 100.0)
    simulate_plan(plan, ControllerConfig(), dt=1e-3, limits=_big())       # compile / load the kernel
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    result = simulate_plan(plan, ControllerConfig(), dt=1e-3, limits=_big())
    kept, run_peak = (v - before for v in tracemalloc.get_traced_memory())
    tracemalloc.reset_peak()
    evaluation = evaluate(result)
    current, eval_peak = (v - before for v in tracemalloc.get_traced_memory())
    tracemalloc.stop()
    n = result.t.size
    arrays = sum(getattr(result, name).nbytes for name in SERIES)
    print(f"bytes per step ({n} steps, GO P1 / DELAY 100 / HOME at dt = 1 ms)")
    print(f"  kept by the result            {kept / n:7.1f} B   (numpy reference: same arrays "
          f"{_numpy_reference(n) / n:.1f} B, their nbytes {arrays / n:.1f} B; limits.BYTES_PER_STEP = {BYTES_PER_STEP})")
    print(f"  kept by the evaluation        {(current - kept) / n:7.2f} B")
    print(f"  peak while simulating         {run_peak / n:7.1f} B")
    print(f"  peak while evaluating         {eval_peak / n:7.1f} B   ({(eval_peak - kept) / n:.1f} B over the result)")
    return evaluation


def _big():
    from scara_tui.language.limits import Limits
    return Limits(max_steps=10 ** 8)


def old_csv_text(res) -> str:
    """The writer before streaming: one table of every column, np.savetxt into one string."""
    from scara_tui.engine.evaluate import CSV_COLUMNS, path_deviation

    series = {"t": res.t, "segment": res.segment.astype(float), "q_d": res.q_d, "q": res.q, "error": res.error,
              "qd_d": res.qd_d, "qd": res.qd, "tau": res.tau, "commanded_effort": res.commanded_effort,
              "x_d": res.x_d, "x": res.x, "path_deviation": path_deviation(res)}
    table = np.column_stack([(series[c.series] if c.index is None else series[c.series][:, c.index]) * c.scale
                             for c in CSV_COLUMNS])
    buffer = io.StringIO()
    np.savetxt(buffer, table, fmt="%.9g", delimiter=",", header=",".join(c.name for c in CSV_COLUMNS), comments="")
    return buffer.getvalue()


def csv_writing(folder: Path, evaluation) -> None:
    n = evaluation.result.t.size
    own = sum(getattr(evaluation.result, name).nbytes for name in SERIES)
    path = folder / "run.csv"
    started = time.perf_counter()
    evaluation.write_csv(path)
    streamed = time.perf_counter() - started
    size = path.stat().st_size
    started = time.perf_counter()
    text = old_csv_text(evaluation.result)
    old = time.perf_counter() - started
    assert text == path.read_text(encoding="utf-8"), "the streamed CSV differs from the old one"
    del text
    small = evaluation.result.t.size // 20                            # tracemalloc slows formatting ~5x
    from dataclasses import replace

    from scara_tui.engine.evaluate import CSV_CHUNK_ROWS
    from scara_tui.language.limits import BYTES_PER_STEP, DEFAULT_MAX_STEPS
    part = replace(evaluation, result=_head(evaluation.result, small))
    at_bound = DEFAULT_MAX_STEPS * BYTES_PER_STEP
    print(f"extra memory while writing the CSV (tracemalloc, {small} steps)")
    extras = {}
    for label, write in (("streamed write_csv", lambda: part.write_csv(folder / "part.csv")),
                         ("old csv_text (one string)", lambda: old_csv_text(part.result))):
        tracemalloc.start()
        before = tracemalloc.get_traced_memory()[0]
        write()
        extras[label] = extra = tracemalloc.get_traced_memory()[1] - before
        tracemalloc.stop()
        print(f"  {label:<28} {extra / 1e6:6.2f} MB = {100 * extra / (own * small / n):5.1f} % of the result written")
    print(f"  streamed: one block of {CSV_CHUNK_ROWS} rows whatever the run's length = "
          f"{100 * extras['streamed write_csv'] / at_bound:.2f} % of a run at the default bound ({at_bound / 1e6:.0f} MB);"
          f" old: grows with the run")
    print(f"CSV writing ({n} rows, {size / 1e6:.1f} MB)")
    print(f"  streamed write_csv            {streamed:6.2f} s = {1e6 * streamed / n:5.1f} µs/row")
    print(f"  old csv_text + np.savetxt     {old:6.2f} s = {1e6 * old / n:5.1f} µs/row   (reference, not written)")


def _head(result, n: int):
    from dataclasses import replace
    return replace(result, **{name: getattr(result, name)[:n] for name in SERIES})


def _child_peak(args: list[str], cwd: Path) -> tuple[int, float, int, str]:
    """(exit code, wall time s, peak RSS bytes, stderr) of one child process.

    Through ``/usr/bin/time`` when there is one: Linux carries a process's peak RSS across
    exec, so a child started straight from this (large) process would report at least this
    process's own; /usr/bin/time is small and reports its child's. Otherwise ``os.wait4``.
    """
    started = time.perf_counter()
    if os.path.exists("/usr/bin/time"):
        with tempfile.NamedTemporaryFile("r", suffix=".time") as report:
            done = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", report.name, *args], cwd=cwd,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            peak_kb = int(report.read().split()[-1])
        return done.returncode, time.perf_counter() - started, peak_kb * 1024, done.stderr
    process = subprocess.Popen(args, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(process.pid, 0)
    error = process.stderr.read()
    process.stderr.close()
    return os.waitstatus_to_exitcode(status), time.perf_counter() - started, usage.ru_maxrss * 1024, error


#: Reading a saved run's CSV back (runs/saved.py), and the reader before it, as child processes.
LOAD_NEW = "from pathlib import Path; from scara_tui.runs.saved import _columns; _columns(Path('out.csv'))"
LOAD_OLD = ("import csv, io; import numpy as np; text = open('out.csv', encoding='utf-8').read(); "
            "reader = csv.reader(io.StringIO(text)); next(reader); "
            "np.array([[float(v) for v in row] for row in reader if row], dtype=float)")


def peak_rss(folder: Path, full: bool) -> None:
    from scara_tui.language.limits import DEFAULT_MAX_STEPS, RESULT_MEMORY_BUDGET

    scara = [sys.executable, "-m", "scara_tui"]
    (folder / "delay3500.prg").write_text("GO P1\nDELAY 3500\nHOME\n", encoding="utf-8")
    (folder / "at_bound.prg").write_text("GO P1\nDELAY 1590\nHOME\n", encoding="utf-8")
    (folder / "short.prg").write_text("GO P1\nDELAY 1\nHOME\n", encoding="utf-8")
    (folder / "points.yaml").write_text(POINTS.read_text(encoding="utf-8"), encoding="utf-8")
    cases = [("python -c 'import numpy' (reference)", [sys.executable, "-c", "import numpy"])]
    cases.append(("run -q short.prg (1 s: the process's own memory)", scara + ["run", "-q", "short.prg"]))
    for program, extra in [("delay3500.prg", []), ("at_bound.prg", [])] + (
            [("delay3500.prg", ["--max-steps", "4000000"])] if full else []):
        for csv in ([], ["--csv", "out.csv"]):
            label = f"run -q {program} {' '.join(extra + csv)}".strip()
            cases.append((label, scara + ["run", "-q", program] + extra + csv))
    loaded = False
    print(f"peak RSS of scara-tui run (budget for a run's results {RESULT_MEMORY_BUDGET / 1e6:.0f} MB, "
          f"default max_steps {DEFAULT_MAX_STEPS})")
    for label, args in cases:
        code, wall, peak, error = _child_peak(args, folder)
        csv = folder / "out.csv"
        written = f", CSV {csv.stat().st_size / 1e6:.0f} MB" if csv.exists() else ""
        print(f"  {label:<58} exit {code}  {peak / 1e6:8.1f} MB  {wall:6.1f} s{written}")
        if code:
            print("    " + error.strip().splitlines()[0][:200])
        if csv.exists() and not loaded:
            loaded = True
            for what, snippet in (("load_run's CSV reader (np.loadtxt)", LOAD_NEW), ("old reader (text + lists)", LOAD_OLD)):
                code, wall, peak, error = _child_peak([sys.executable, "-c", snippet], folder)
                print(f"    reading it back, {what:<40} exit {code}  {peak / 1e6:8.1f} MB  {wall:6.1f} s")
        csv.unlink(missing_ok=True)


def main() -> None:
    full = "--full" in sys.argv[1:]
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        peak_rss(folder, full)
        evaluation = bytes_per_step(folder)
        csv_writing(folder, evaluation)


if __name__ == "__main__":
    main()

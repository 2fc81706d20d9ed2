"""How long EVALUATE takes to prepare and draw its plots (run by hand; prints figures).

    python benchmarks/bench_evaluate_plots.py
"""

from __future__ import annotations

import time
from pathlib import Path

from textual_plotext import Plot

from scara_tui.engine.control import ControllerConfig
from scara_tui.runs.evaluation_view import TimeWindow, joint_plot, path_plot, run_view
from scara_tui.runs.record import RunRecord
from scara_tui.runs.runner import Runner
from scara_tui.tui.widgets.plots import series_style
from scara_tui.workspace.folder import Workspace


def main() -> None:
    workspace = Workspace(Path(__file__).resolve().parents[1] / "programs")
    outcome = Runner(workspace).run_program(workspace.folder / "demo.prg", workspace.robot.home(), ControllerConfig())
    view = run_view(RunRecord("demo", outcome.program, outcome.result, outcome.evaluation, outcome.extra()))
    window = TimeWindow.full(view.duration)
    samples = view.result.t.size
    for width, height in ((80, 21), (40, 10), (200, 60)):
        repeats = 20
        start = time.perf_counter()
        for _ in range(repeats):
            data = joint_plot(view, 0, "position", window).thinned((width - 8) * 2)
            plot = Plot()
            plot.plotsize(width, height)
            for series in data.series:
                marker, colour = series_style(series, False)
                plot.plot(series.x.tolist(), series.y.tolist(), marker=marker, color=colour, label=series.label)
            plot.build()
        per_plot = (time.perf_counter() - start) / repeats
        print(f"joint plot {width}x{height}: {samples} samples -> {data.series[0].x.size} points, "
              f"{per_plot * 1000:.1f} ms per plot (series + decimation + plotext build)")
    start = time.perf_counter()
    for _ in range(20):
        path_plot(view, window, reach_mm=600.0)
    print(f"path plot data: {(time.perf_counter() - start) / 20 * 1000:.2f} ms")


if __name__ == "__main__":
    main()

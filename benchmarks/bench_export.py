"""What EVALUATE's export costs (run by hand; prints figures): the CSV compact (a row every
10 ms) against full rate (every step), size and time, and the vector SVG and PNG figures.

    python benchmarks/bench_export.py
"""

from __future__ import annotations

import shutil
import tempfile
import time
from pathlib import Path

from timing import best_of

from scara_tui.engine.control import ControllerConfig
from scara_tui.runs.evaluation_view import run_view
from scara_tui.runs.plot_export import figure_png, figure_svg, joints_figure, png_available, world_figure
from scara_tui.runs.runner import Runner
from scara_tui.runs.saved import export_run
from scara_tui.workspace.folder import Workspace, demo_folder


def main() -> None:
    folder = Path(tempfile.mkdtemp(prefix="bench-export-")) / "ws"
    shutil.copytree(demo_folder(), folder)
    try:
        workspace = Workspace(folder)
        start = time.perf_counter()
        record = Runner(workspace).run_program(folder / "demo.prg", workspace.robot.home(),
                                               ControllerConfig()).record("demo #1")
        print(f"demo.prg: {record.result.t.size} samples, simulated in {time.perf_counter() - start:.2f} s")
        for full_rate in (False, True):
            paths: list[Path] = []
            seconds = best_of(lambda: paths.extend(export_run(record, workspace.results_folder, full_rate=full_rate)),
                              repeat=3, clock=time.process_time)
            size = paths[-2].stat().st_size
            rows = paths[-2].read_text().count("\n") - 1
            print(f"CSV {'full rate' if full_rate else 'compact  '}: {rows:6d} rows, {size / 1e6:6.2f} MB, "
                  f"CSV + JSON written in {seconds * 1000:6.1f} ms CPU")
        view = run_view(record)
        figures = {"joints": (joints_figure(view), 2),
                   "world": (world_figure(view, None, None, workspace.robot.reach * 1000.0), 1)}
        for name, (plots, columns) in figures.items():
            text = ""

            def svg(plots=plots, columns=columns) -> None:
                nonlocal text
                text = figure_svg(plots, name, columns)

            seconds = best_of(svg, repeat=3, clock=time.process_time)
            line = f"{name:6s}: SVG {len(text) / 1e3:6.1f} kB in {seconds * 1000:6.1f} ms CPU"
            if png_available():
                image = b""

                def png(plots=plots, columns=columns) -> None:
                    nonlocal image
                    image = figure_png(plots, name, columns)

                seconds = best_of(png, repeat=2, clock=time.process_time)
                line += f"; PNG {len(image) / 1e3:6.1f} kB in {seconds * 1000:6.1f} ms CPU"
            else:
                line += "; PNG: matplotlib not installed"
            print(line)
    finally:
        shutil.rmtree(folder.parent, ignore_errors=True)


if __name__ == "__main__":
    main()

"""EVALUATE's export: the run's data (CSV, JSON) and its plots (vector SVG; PNG where
matplotlib is installed) to results/.

``x`` writes the compact CSV (a row every 10 ms), ``X`` the full-rate one (every simulated
step). With a comparison shown, run B's CSV and JSON are written too, under B's own names, and
the plots show both. The data files are written by :mod:`scara_tui.runs.saved`, the figures
drawn by :mod:`scara_tui.runs.plot_export`, all atomically. :class:`ExportControls` is mixed
into :class:`~scara_tui.tui.screens.evaluate.EvaluateScreen`.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from textual import work

from scara_tui.core.errors import ScaraError
from scara_tui.core.fileio import atomic_write_bytes, atomic_write_text
from scara_tui.runs.plot_export import (
    PNG_INSTALL_HINT,
    figure_png,
    figure_svg,
    joints_figure,
    png_available,
    world_figure,
)
from scara_tui.runs.saved import export_run, free_stem
from scara_tui.tui.messages import ExportFinished
from scara_tui.workspace.files import plain_reason

if TYPE_CHECKING:
    from scara_tui.runs.evaluation_view import PlotData, RunView
    from scara_tui.runs.record import RunRecord
    from scara_tui.tui.screens.base import ScaraScreen

    _Base = ScaraScreen
else:
    _Base = object

class ExportControls(_Base):
    """Export (x; X at full rate) the run shown (and B) to the workspace's results folder."""

    run_index: int | None
    compare_index: int | None
    exported: list[Path]

    if TYPE_CHECKING:              # provided by EvaluateScreen
        @property
        def run(self) -> RunView | None: ...
        @property
        def compare(self) -> RunView | None: ...
        def _workcell(self) -> object: ...

    def action_export_full_rate(self) -> None:
        """:meth:`action_export` with the CSV of every simulated step."""
        self.action_export(full_rate=True)

    def action_export(self, full_rate: bool = False) -> None:
        """Write the run's data (CSV, compact unless ``full_rate``; JSON) and its plots (SVG, and
        PNG with matplotlib) to results/, in a thread worker; with a comparison shown, run B's
        CSV and JSON too. :meth:`on_export_finished` shows what was written."""
        if self.run_index is None or self.run is None:
            self.notify("No run to export.", severity="warning")
            return
        try:
            folder = self.session.workspace.export_folder()   # never a results/ linked outside
        except ScaraError as exc:
            self.notify(f"cannot export: {exc}", severity="error", timeout=10)
            return
        record = self.session.runs[self.run_index]
        compared = self.session.runs[self.compare_index] if self.compare is not None else None
        world = world_figure(self.run, self.compare, self._workcell(), self.session.robot.reach * 1000.0)
        figures = {"joints": (joints_figure(self.run, self.compare), 2), "world": (world, 1)}
        self._export_worker(record, compared, figures, folder, full_rate)

    @work(thread=True, exclusive=True, group="evaluate-export", exit_on_error=False)
    def _export_worker(self, record: RunRecord, compared: RunRecord | None,
                       figures: dict[str, tuple[list[PlotData], int]], folder: Path, full_rate: bool) -> None:
        """Write the files (in a thread); posts :class:`ExportFinished` (no DOM access here)."""
        try:
            csv_path, json_path = export_run(record, folder, full_rate=full_rate)
            written = [csv_path, json_path]
            if compared is not None:            # B too, under its own names
                written.extend(export_run(compared, folder, full_rate=full_rate))
        except OSError as exc:
            self.post_message(ExportFinished([], [f"cannot export to {folder.name}/: {plain_reason(exc)}"], ""))
            return
        problems: list[str] = []
        png = png_available()
        kinds = ("svg", "png") if png else ("svg",)
        stem = free_stem(folder, csv_path.stem, tuple(f"-{name}.{kind}" for name in figures for kind in kinds))
        for name, (plots, columns) in figures.items():
            title = f"{record.name} — {name}" + (f" (B: {compared.name})" if compared is not None else "")
            for kind in kinds:
                path = folder / f"{stem}-{name}.{kind}"
                try:
                    if kind == "svg":
                        atomic_write_text(path, figure_svg(plots, title, columns))
                    else:
                        atomic_write_bytes(path, figure_png(plots, title, columns))
                except (OSError, ScaraError) as exc:
                    problems.append(f"cannot write {path.name}: "
                                    f"{plain_reason(exc) if isinstance(exc, OSError) else exc}")
                except Exception as exc:  # noqa: BLE001 - a figure that cannot be drawn is said, never a crash
                    problems.append(f"cannot draw {path.name}: {type(exc).__name__}: {exc}")
                else:
                    written.append(path)
        both = " (A and B; the plots show both)" if compared is not None else ""
        rate = "full-rate" if full_rate else "compact (10 ms; X for full rate)"
        hint = "" if png else f". {PNG_INSTALL_HINT}"
        self.post_message(ExportFinished(written, problems, f"Exported{both}, CSV {rate}, to {folder.name}/: "
                                         + ", ".join(p.name for p in written) + hint))

    def on_export_finished(self, message: ExportFinished) -> None:
        for problem in message.problems:
            self.notify(problem, severity="error", timeout=10)
        if message.written:
            self.exported = message.written
            self.notify(message.summary, timeout=10)

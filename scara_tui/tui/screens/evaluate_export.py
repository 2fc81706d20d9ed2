"""EVALUATE's export: the run's data (CSV, JSON) and SVG screenshots of its plots to results/.

With a comparison shown, run B's CSV and JSON are written too, under B's own names (the
plots show both). The files are written by :mod:`scara_tui.runs.saved`, atomically.
:class:`ExportControls` is mixed into :class:`~scara_tui.tui.screens.evaluate.EvaluateScreen`.
"""

from __future__ import annotations

import asyncio
from pathlib import Path
from typing import TYPE_CHECKING

from scara_tui.core.errors import ScaraError
from scara_tui.core.fileio import atomic_write_text
from scara_tui.runs.saved import export_run, free_stem
from scara_tui.workspace.files import plain_reason

if TYPE_CHECKING:
    from scara_tui.runs.evaluation_view import RunView
    from scara_tui.tui.screens.base import ScaraScreen

    _Base = ScaraScreen
else:
    _Base = object

#: Seconds to wait after switching views before an SVG screenshot (a few frames).
SCREENSHOT_SETTLE_S = 0.25


class ExportControls(_Base):
    """Export (x) the run shown (and B) to the workspace's results folder."""

    view: str
    run_index: int | None
    compare_index: int | None
    exported: list[Path]

    if TYPE_CHECKING:              # provided by EvaluateScreen
        @property
        def run(self) -> RunView | None: ...
        @property
        def compare(self) -> RunView | None: ...
        def refresh_all(self) -> None: ...

    async def action_export(self) -> None:
        """Write the run's data (CSV, JSON) and SVG screenshots of its plots to results/; with a
        comparison shown, run B's CSV and JSON too (under B's own names)."""
        if self.run_index is None or self.run is None:
            self.notify("No run to export.", severity="warning")
            return
        record = self.session.runs[self.run_index]
        try:
            folder = self.session.workspace.export_folder()   # never a results/ linked outside
        except ScaraError as exc:
            self.notify(f"cannot export: {exc}", severity="error", timeout=10)
            return
        compared = self.session.runs[self.compare_index] if self.compare is not None else None
        try:
            csv_path, json_path = export_run(record, folder)
            written = [csv_path, json_path]
            if compared is not None:            # B too, under its own names
                written.extend(export_run(compared, folder))
        except OSError as exc:
            self.notify(f"cannot export to {folder.name}/: {plain_reason(exc)}", severity="error", timeout=10)
            return
        stem = free_stem(folder, csv_path.stem, ("-joints.svg", "-world.svg"))
        previous = self.view
        for view in ("joints", "world"):
            self.view = view
            self.refresh_all()
            await asyncio.sleep(SCREENSHOT_SETTLE_S)     # let the switched view lay out and draw
            path = folder / f"{stem}-{view}.svg"
            try:
                atomic_write_text(path, self.app.export_screenshot(title=f"{record.name} — {view}"))
            except OSError as exc:
                self.notify(f"cannot write {path.name}: {plain_reason(exc)}", severity="error")
            else:
                written.append(path)
        self.view = previous
        self.refresh_all()
        self.exported = written
        both = " (A and B; the plots show both)" if compared is not None else ""
        self.notify(f"Exported{both} to {folder.name}/: " + ", ".join(p.name for p in written), timeout=8)

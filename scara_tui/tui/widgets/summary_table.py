"""EVALUATE's tables: the summary of one run (or two side by side) and the events list."""

from __future__ import annotations

from rich.text import Text
from textual.message import Message
from textual.widgets import DataTable

from scara_tui.runs.evaluation_view import EventRow, RunView, comparison_rows, event_rows, summary_rows


def summary_text(run: RunView | None, compare: RunView | None = None, ascii_only: bool = False) -> str:
    """The summary's every row in full, one a line (``figure: A | B | B - A`` with a
    comparison), for F12's full-text panel; "" without a run."""
    if run is None:
        return ""
    if compare is None:
        return "\n".join(f"{row.label}: {row.text}" for row in summary_rows(run, ascii_only))
    lines = [f"A: {run.name}", f"B: {compare.name}"]
    lines += [f"{label}: A {a} | B {b} | B - A {delta}" for label, a, b, delta in comparison_rows(run, compare, ascii_only)]
    return "\n".join(lines)


class SummaryTable(DataTable):
    """Cycle time, errors, path deviation, peak efforts, violations; A and B side by side."""

    def __init__(self, **kwargs) -> None:
        kwargs.setdefault("cursor_type", "row")
        kwargs.setdefault("zebra_stripes", True)
        super().__init__(**kwargs)

    def show(self, run: RunView | None, compare: RunView | None = None, ascii_only: bool = False) -> None:
        self.clear(columns=True)
        if run is None:
            self.add_column("summary")
            self.add_row("no run yet")
            return
        if compare is None:
            self.add_column("figure", width=20)
            self.add_column(run.name, key="a")
            for row in summary_rows(run, ascii_only):
                self.add_row(row.label, row.text)
            return
        self.add_column("figure", width=20)
        self.add_column("A", key="a")
        self.add_column("B", key="b")
        self.add_column("B - A", key="delta")
        for label, a, b, delta in comparison_rows(run, compare, ascii_only):
            self.add_row(label, a, b, delta)


class EventsTable(DataTable):
    """Every warning and limit hit of a run with its time and program line; choosing one
    posts :class:`EventsTable.Chosen` (the screen zooms the plots to it)."""

    class Chosen(Message):
        def __init__(self, event: EventRow) -> None:
            super().__init__()
            self.event = event

    def __init__(self, **kwargs) -> None:
        kwargs.setdefault("cursor_type", "row")
        super().__init__(**kwargs)
        self.rows_shown: list[EventRow] = []

    def show(self, run: RunView | None, title: str = "") -> None:
        self.clear(columns=True)
        self.add_column("t [s]", width=7)
        self.add_column("kind", width=10)
        self.add_column("joint", width=5)
        self.add_column("line", width=4)
        self.add_column("message")
        self.rows_shown = event_rows(run) if run is not None else []
        if not self.rows_shown:
            self.add_row("", "", "", "", Text("no warnings, saturations or limit hits", style="dim"))
            return
        for row in self.rows_shown:
            style = "bold red" if row.kind in ("divergence", "limit") else (
                "yellow" if row.kind in ("saturation", "warning") else "")
            self.add_row("" if row.time is None else f"{row.time:.3f}", Text(row.kind, style=style),
                         "" if row.joint is None else str(row.joint),
                         "" if row.line is None else str(row.line), row.message)

    def on_data_table_row_selected(self, event: DataTable.RowSelected) -> None:
        event.stop()
        if 0 <= event.cursor_row < len(self.rows_shown):
            self.post_message(self.Chosen(self.rows_shown[event.cursor_row]))

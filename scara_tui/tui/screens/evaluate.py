"""EVALUATE: the results of a simulated run (seed §6.3) — joint space (Fig. 11), world
coordinates (Fig. 12), the clearance to the workcell over time (k: planned and simulated, the
margin line), a summary with every warning and limit hit, and a comparison with the
same program run under a changed controller model (:mod:`~scara_tui.tui.screens.evaluate_compare`,
a thread worker that posts messages); export to results/ in
:mod:`~scara_tui.tui.screens.evaluate_export`.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Iterable

from rich.text import Text
from textual.app import ComposeResult, SystemCommand
from textual.binding import Binding
from textual.containers import Grid, Horizontal, Vertical
from textual.widgets import ContentSwitcher, Footer, Header, ProgressBar, Static

from scara_tui.runs.clearance_plot import NO_CLEARANCE, clearance_plot
from scara_tui.runs.evaluation_view import (
    QUANTITIES,
    RunView,
    TimeWindow,
    deviation_plot,
    export_stem,
    height_plot,
    joint_label,
    joint_plot,
    parse_time_range,
    path_plot,
    run_view,
)
from scara_tui.runs.record import RunRecord
from scara_tui.runs.saved import load_run
from scara_tui.tui.screens.base import ScaraScreen
from scara_tui.tui.screens.dialogs import PromptScreen
from scara_tui.tui.screens.evaluate_compare import ComparisonControls
from scara_tui.tui.screens.evaluate_export import ExportControls
from scara_tui.tui.screens.picker import RunPickerScreen
from scara_tui.tui.widgets.plots import EvaluationPlot
from scara_tui.tui.widgets.summary_table import EventsTable, SummaryTable, summary_text

VIEWS = ("joints", "world", "clearance", "summary")
#: Joint view layouts: one plot; the four joints of one quantity; the four quantities of one joint.
LAYOUTS = ("single", "joints", "quantities")


def load_saved_run(path: Path, workspace) -> RunRecord | None:
    """A saved run (results/*.json with its CSV) as a RunRecord, or None (FILES' show)."""
    return load_run(path, workspace)


_RUN_NAME = re.compile(r"^(?P<program>.*?) #\d+ \((?P<controller>.*)\)(?P<rest>.*)$")


def run_labels(a: str, b: str | None) -> tuple[str, str]:
    """Short labels of run A and run B for the one-line status.

    Names like ``demo.prg #3 (payload unknown, no H)``: alone, A keeps its program and
    controller (``demo.prg (ideal)``); compared, the same program is said once, so the labels
    are just the controllers (``ideal`` and ``payload unknown, no H``).
    """
    match_a = _RUN_NAME.match(a)
    match_b = _RUN_NAME.match(b) if b is not None else None
    if match_a is None:
        return a, b or ""
    label_a = f"{match_a['program']} ({match_a['controller']}){match_a['rest']}"
    if b is None:
        return label_a, ""
    if match_b is None:
        return label_a, b
    if match_a["program"] == match_b["program"]:
        return (f"{match_a['controller']}{match_a['rest']}", f"{match_b['controller']}{match_b['rest']}")
    return label_a, f"{match_b['program']} ({match_b['controller']}){match_b['rest']}"


class EvaluateScreen(ComparisonControls, ExportControls, ScaraScreen):
    """Plots and tables of the session's runs (the rerun with a changed controller:
    :class:`ComparisonControls`; export: :class:`ExportControls`)."""

    CSS_PATH = "evaluate.tcss"
    BINDINGS = [
        Binding("j", "view('joints')", "Joints", id="evaluate.joints"),
        Binding("w", "view('world')", "World", id="evaluate.world"),
        Binding("k", "view('clearance')", "Clearance", show=False, id="evaluate.clearance"),
        Binding("s", "view('summary')", "Summary", id="evaluate.summary"),
        Binding("1", "joint(0)", "θ1", show=False, id="evaluate.joint1"),
        Binding("2", "joint(1)", "θ2", show=False, id="evaluate.joint2"),
        Binding("3", "joint(2)", "d3", show=False, id="evaluate.joint3"),
        Binding("4", "joint(3)", "θ4", show=False, id="evaluate.joint4"),
        Binding("a", "layout('joints')", "All joints", show=False, id="evaluate.all_joints"),
        Binding("o", "layout('quantities')", "Overview", show=False, id="evaluate.overview"),
        Binding("p", "quantity('position')", "Position", show=False, id="evaluate.position"),
        Binding("v", "quantity('velocity')", "Velocity", show=False, id="evaluate.velocity"),
        Binding("e", "quantity('error')", "Error", show=False, id="evaluate.error"),
        Binding("t", "quantity('effort')", "Torque", show=False, id="evaluate.effort"),
        Binding("plus,equals_sign", "zoom(2.0)", "Zoom in", show=False, key_display="+",
                id="evaluate.zoom_in"),
        Binding("minus", "zoom(0.5)", "Zoom out", show=False, key_display="-", id="evaluate.zoom_out"),
        Binding("left", "pan(-0.25)", "Earlier", show=False, id="evaluate.pan_left"),
        Binding("right", "pan(0.25)", "Later", show=False, id="evaluate.pan_right"),
        Binding("0", "reset_zoom", "All time", show=False, id="evaluate.reset_zoom"),
        Binding("escape", "back", "Back", show=False, id="evaluate.back"),
        Binding("z", "time_range", "Range", show=False, id="evaluate.range"),
        Binding("r", "pick_run", "Run", show=False, id="evaluate.pick_run"),
        Binding("b", "pick_compare", "Compare", id="evaluate.pick_compare"),
        Binding("c", "compare_controller", "Ctrl", tooltip="compare with a changed controller",
                id="evaluate.compare_controller"),
        Binding("x", "export", "Export", id="evaluate.export"),
        Binding("X", "export_full_rate", "Export full rate", show=False, id="evaluate.export_full_rate"),
        Binding("question_mark", "keys", "Keys", key_display="?", id="evaluate.keys"),
    ]

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.view = "joints"
        self.layout_mode = "single"
        self.joint = 0
        self.quantity = "position"
        self.run_index: int | None = None
        self.compare_index: int | None = None
        self.window: TimeWindow | None = None
        self.running = False
        self._comparison = 0              # the number of the latest comparison run
        self._seen_runs = 0
        self._views: dict[int, RunView] = {}
        self.exported: list[Path] = []

    # ---------------------------------------------------------------- layout
    def compose(self) -> ComposeResult:
        yield Header()
        yield Static("", id="eval-status")
        with ContentSwitcher(initial="eval-joints", id="eval-views"):
            with Grid(id="eval-joints", classes="-single"):
                for index in range(4):
                    yield EvaluationPlot(id=f"joint-plot-{index}", classes="joint-plot")
            with Horizontal(id="eval-world"):
                yield EvaluationPlot(id="world-path")
                with Vertical(id="eval-world-right"):
                    yield EvaluationPlot(id="world-height")
                    yield EvaluationPlot(id="world-deviation")
            with Vertical(id="eval-clearance"):
                yield EvaluationPlot(id="clearance-plot")
            with Vertical(id="eval-summary"):
                yield SummaryTable(id="eval-summary-table")
                yield EventsTable(id="eval-events")
        yield ProgressBar(total=1.0, show_eta=False, id="eval-progress")
        yield Footer(compact=True)      # every shown key fits 80 columns; ? lists the rest

    def on_mount(self) -> None:
        self.ascii_mode_changed(self.session.ascii_mode)
        self._take_new_runs()
        self.refresh_all()

    def on_screen_resume(self) -> None:
        self._take_new_runs()
        self.refresh_all()

    def ascii_mode_changed(self, flag: bool) -> None:
        for plot in self.query(EvaluationPlot):
            plot.set_ascii(flag)
        if self.is_mounted:
            self.refresh_all()

    def _take_new_runs(self) -> None:
        """Show the newest run when runs were added since the screen last looked."""
        runs = self.session.runs
        if len(runs) > self._seen_runs:
            self.run_index = len(runs) - 1
            if self.compare_index is not None and self.compare_index >= len(runs):
                self.compare_index = None
            self.window = None
        self._seen_runs = len(runs)
        if self.run_index is not None and self.run_index >= len(runs):
            self.run_index = len(runs) - 1 if runs else None

    # ------------------------------------------------------------------ data
    def _view_of(self, index: int | None) -> RunView | None:
        if index is None or not 0 <= index < len(self.session.runs):
            return None
        record = self.session.runs[index]
        key = id(record)
        if key not in self._views:
            self._views[key] = run_view(record)
        return self._views[key]

    @property
    def run(self) -> RunView | None:
        return self._view_of(self.run_index)

    @property
    def compare(self) -> RunView | None:
        return self._view_of(self.compare_index) if self.compare_index != self.run_index else None

    def _window(self, run: RunView) -> TimeWindow:
        duration = max(run.duration, self.compare.duration if self.compare else 0.0)
        if self.window is None or abs(self.window.duration - duration) > 1e-12:
            self.window = TimeWindow.full(duration)
        return self.window

    # --------------------------------------------------------------- drawing
    def refresh_all(self) -> None:
        """Redraw the current view and the status line."""
        if not self.is_mounted:
            return
        self.query_one("#eval-views", ContentSwitcher).current = f"eval-{self.view}"
        run = self.run
        if run is None:
            message = "no runs yet: run a program in PROGRAM (F4)"
            for plot in self.query(EvaluationPlot):
                plot.show(None, message)
        else:
            self._draw(run)
        self._draw_tables(run)
        self._update_status()

    def _draw(self, run: RunView) -> None:
        window = self._window(run)
        compare = self.compare
        ascii_only = self.session.ascii_mode
        grid = self.query_one("#eval-joints", Grid)
        grid.set_class(self.layout_mode == "single", "-single")
        plots = [self.query_one(f"#joint-plot-{i}", EvaluationPlot) for i in range(4)]
        if self.view == "joints":
            if self.layout_mode == "single":
                plots[0].show(joint_plot(run, self.joint, self.quantity, window, compare, ascii_only))
            elif self.layout_mode == "joints":
                for j, plot in enumerate(plots):
                    plot.show(joint_plot(run, j, self.quantity, window, compare, ascii_only))
            else:
                for plot, quantity in zip(plots, QUANTITIES):
                    plot.show(joint_plot(run, self.joint, quantity, window, compare, ascii_only))
        elif self.view == "world":
            robot = self.session.robot
            self.query_one("#world-path", EvaluationPlot).show(
                path_plot(run, window, compare, self._workcell(), robot.reach * 1000.0))
            self.query_one("#world-height", EvaluationPlot).show(height_plot(run, window, compare))
            self.query_one("#world-deviation", EvaluationPlot).show(deviation_plot(run, window, compare))
        elif self.view == "clearance":
            self.query_one("#clearance-plot", EvaluationPlot).show(clearance_plot(run, window, compare), NO_CLEARANCE)

    def _draw_tables(self, run: RunView | None) -> None:
        if self.view != "summary":
            return
        ascii_only = self.session.ascii_mode
        self.query_one(SummaryTable).show(run, self.compare, ascii_only)
        self.query_one(EventsTable).show(run)

    def _workcell(self):
        """The session's workcell (loaded once; None when its file is broken)."""
        return self.session.cell.workcell

    def _update_status(self) -> None:
        status = self.query_one("#eval-status", Static)
        run = self.run
        if run is None:
            status.update("EVALUATE  no runs yet: run a program in PROGRAM (F4)")
            return
        ascii_only = self.session.ascii_mode
        compare = self.compare
        a_label, b_label = run_labels(run.name, compare.name if compare is not None else None)
        parts = [f"A #{(self.run_index or 0) + 1} {a_label}"]
        if compare is not None:
            parts.append(f"B #{(self.compare_index or 0) + 1} {b_label}")
        if self.window is not None:
            parts.append(f"{self.window.start:.2f}-{self.window.end:.2f} s" if ascii_only
                         else f"{self.window.start:.2f}–{self.window.end:.2f} s")
        if self.view == "joints":
            joint = joint_label(self.joint, ascii_only)
            if self.layout_mode == "single":
                parts.append(f"{joint} {self.quantity}")
            elif self.layout_mode == "joints":
                parts.append(f"all joints {self.quantity}")
            else:
                parts.append(f"{joint} overview")
        if self.running:
            parts.append("running the comparison ...")
        status.update(Text((" | " if ascii_only else " · ").join(parts), no_wrap=True, overflow="ellipsis"))

    # --------------------------------------------------------------- actions
    def action_view(self, view: str) -> None:
        if view in VIEWS:
            self.view = view
            self.refresh_all()

    def action_joint(self, joint: int) -> None:
        self.joint = joint
        if self.layout_mode == "joints":
            self.layout_mode = "single"
        self.view = "joints"
        self.refresh_all()

    def action_quantity(self, quantity: str) -> None:
        self.quantity = quantity
        if self.layout_mode == "quantities":
            self.layout_mode = "single"
        self.view = "joints"
        self.refresh_all()

    def action_layout(self, layout: str) -> None:
        self.layout_mode = "single" if self.layout_mode == layout else layout
        self.view = "joints"
        self.refresh_all()

    def action_zoom(self, factor: float) -> None:
        if self.window is not None:
            self.window = self.window.zoom(factor)
            self.refresh_all()

    def action_pan(self, fraction: float) -> None:
        if self.window is not None:
            self.window = self.window.pan(fraction)
            self.refresh_all()

    def action_reset_zoom(self) -> None:
        if self.window is not None:
            self.window = self.window.reset()
            self.refresh_all()

    def action_back(self) -> None:
        """Esc: back out one step — of a zoom (plots over time), then of a comparison, then of
        the summary or world view and of a layout of several plots; the screen stays."""
        if self.window is not None and not self.window.is_full and self.view != "summary":
            self.action_reset_zoom()
        elif self.compare is not None:
            self.set_compare(None)
        elif self.view != "joints":
            self.action_view("joints")
        elif self.layout_mode != "single":
            self.action_layout(self.layout_mode)

    def action_time_range(self) -> None:
        if self.window is None:
            return
        duration = self.window.duration

        def answered(text: str | None) -> None:
            if not text:
                return
            try:
                self.window = parse_time_range(text, duration)
            except ValueError as exc:
                self.notify(str(exc), severity="error")
                return
            self.refresh_all()

        self.app.push_screen(PromptScreen(f"Show which time range? (0–{duration:.2f} s, e.g. 0.5-1.2)",
                                          f"{self.window.start:.2f}-{self.window.end:.2f}"), answered)

    def set_window(self, start: float, end: float) -> None:
        """Zoom the plots to [start, end] (s)."""
        run = self.run
        if run is None:
            return
        self.window = self._window(run).clipped(start, end)
        self.refresh_all()

    def on_events_table_chosen(self, message: EventsTable.Chosen) -> None:
        """Jump to an event: its joint's plot, zoomed around its time."""
        event = message.event
        run = self.run
        if run is None:
            return
        if event.time is not None:
            span = max(run.duration / 8, 0.2)
            self.set_window(event.time - span / 2, event.time + span / 2)
        if event.joint is not None:
            self.joint = event.joint - 1
            self.quantity = "effort" if event.kind == "saturation" else "position"
            self.layout_mode = "single"
        self.view = "joints"
        self.refresh_all()

    # ------------------------------------------------------------------ runs
    def _run_names(self) -> list[str]:
        return [r.name for r in self.session.runs]

    def action_pick_run(self) -> None:
        if not self.session.runs:
            self.notify("No runs yet: run a program in PROGRAM (F4).", severity="warning")
            return

        def picked(index: int | None) -> None:
            if index is not None and index >= 0:
                self.run_index = index
                self.window = None
                self.refresh_all()

        self.app.push_screen(RunPickerScreen("Evaluate which run?", self._run_names(), self.run_index), picked)

    def action_pick_compare(self) -> None:
        if len(self.session.runs) < 2:
            self.notify("Only one run: press c to run it again with a changed controller.",
                        severity="warning")
            return

        def picked(index: int | None) -> None:
            if index is None:
                return
            self.compare_index = None if index < 0 else index
            self.window = None
            self.refresh_all()

        self.app.push_screen(RunPickerScreen("Compare with which run?", self._run_names(),
                                             self.compare_index, allow_none=True), picked)

    def set_compare(self, index: int | None) -> None:
        """Overlay run ``index`` (None: no comparison)."""
        self.compare_index = index
        self.window = None
        self.refresh_all()

    def action_keys(self) -> None:
        """Show (or hide) the panel listing every key of this screen."""
        if self.query("HelpPanel"):
            self.app.action_hide_help_panel()
        else:
            self.app.action_show_help_panel()

    def full_texts(self) -> list[tuple[str, str]]:
        """F12: the summary's every row in full (A and B with a comparison)."""
        text = summary_text(self.run, self.compare, self.session.ascii_mode)
        return [("summary", text)] if text else []

    # --------------------------------------------------------------- palette
    def palette_commands(self) -> Iterable[SystemCommand]:
        yield SystemCommand("Evaluate: joint plots", "desired vs actual per joint (j)", lambda: self.action_view("joints"))
        yield SystemCommand("Evaluate: world plots", "path from above, height, deviation (w)", lambda: self.action_view("world"))
        yield SystemCommand("Evaluate: clearance", "the nearest body over time, planned and simulated, the margin (k)",
                            lambda: self.action_view("clearance"))
        yield SystemCommand("Evaluate: summary", "figures, warnings and limit hits (s)", lambda: self.action_view("summary"))
        yield SystemCommand("Evaluate: compare with a changed controller", "run again and overlay (c)",
                            self.action_compare_controller)
        yield SystemCommand("Evaluate: choose the comparison run", "overlay another run (b)", self.action_pick_compare)
        yield SystemCommand("Evaluate: time range", "zoom to a time range (z)", self.action_time_range)
        yield SystemCommand("Evaluate: export", "compact CSV, JSON, SVG (and PNG) plots to results/ (x)",
                            self.action_export)
        yield SystemCommand("Evaluate: export at full rate", "as x, the CSV with every simulated step (X)",
                            self.action_export_full_rate)
        yield SystemCommand("Evaluate: choose the run", "the run A shown (r)", self.action_pick_run)
        yield SystemCommand("Evaluate: keys", "list every key of this screen (?)", self.action_keys)
        for key, quantity in (("p", "position"), ("v", "velocity"), ("e", "error"), ("t", "effort")):
            yield SystemCommand(f"Evaluate: plot {quantity}", f"joint plots of the {quantity} ({key})",
                                lambda quantity=quantity: self.action_quantity(quantity))
        yield SystemCommand("Evaluate: all joints", "the four joints of one quantity (a)",
                            lambda: self.action_layout("joints"))
        yield SystemCommand("Evaluate: overview", "the four quantities of one joint (o)",
                            lambda: self.action_layout("quantities"))
        yield SystemCommand("Evaluate: zoom in", "halve the time range (+)", lambda: self.action_zoom(2.0))
        yield SystemCommand("Evaluate: zoom out", "double the time range (-)", lambda: self.action_zoom(0.5))
        yield SystemCommand("Evaluate: all time", "show the whole run (0)", self.action_reset_zoom)


__all__ = ["EvaluateScreen", "export_stem", "load_saved_run"]

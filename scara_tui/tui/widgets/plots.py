"""A plot of the evaluation, drawn by plotext (textual-plotext) with real axes and a legend.

The widget takes a :class:`~scara_tui.runs.evaluation_view.PlotData` (display units, already cut
to the time window) and thins it to its own width when it renders, so resizing keeps every
peak visible. Colour and Braille by default; distinct ASCII markers in ASCII mode and under
NO_COLOR so desired, actual and the comparison can still be told apart.
"""

from __future__ import annotations

import numpy as np
from textual_plotext import PlotextPlot

from scara_tui.runs.evaluation_view import (
    ACTUAL,
    COMMANDED,
    DESIRED,
    EFFORT,
    ERROR,
    LIMIT,
    OUTLINE,
    VIA,
    PlotData,
    Series,
)

#: (role, run) -> (colour, plain marker)
_STYLES = {
    (DESIRED, 0): ("blue+", "."), (ACTUAL, 0): ("red+", "*"),
    (DESIRED, 1): ("cyan", ":"), (ACTUAL, 1): ("green+", "+"),
    (ERROR, 0): ("red+", "*"), (ERROR, 1): ("green+", "+"),
    (EFFORT, 0): ("red+", "*"), (EFFORT, 1): ("green+", "+"),
    (COMMANDED, 0): ("blue+", "."), (COMMANDED, 1): ("cyan", ":"),
    (LIMIT, 0): ("yellow", "-"), (VIA, 0): ("magenta+", "o"), (OUTLINE, 0): ("gray", "~"),
}

#: Rows of a plotext plot that are not data (title, frame, x ticks, x label).
_FRAME_ROWS = 5
#: Columns left of the data (y tick labels and frame).
_FRAME_COLUMNS = 8


def series_style(series: Series, plain: bool) -> tuple[str, str]:
    """(marker, colour) of a series; ``plain`` picks one ASCII marker per role and run."""
    colour, marker = _STYLES.get((series.role, series.run), _STYLES.get((series.role, 0), ("white", "*")))
    if plain:
        return marker, colour
    if series.role == VIA:
        return "o", colour
    return "braille", colour


def square_ranges(x_range: tuple[float, float], y_range: tuple[float, float], columns: int, rows: int
                  ) -> tuple[tuple[float, float], tuple[float, float]]:
    """Widen one range so a millimetre is as long across as down (a cell is twice as tall as wide)."""
    (x0, x1), (y0, y1) = x_range, y_range
    columns, rows = max(columns, 1), max(rows, 1)
    x_per_cell, y_per_cell = (x1 - x0) / columns, (y1 - y0) / (2 * rows)
    if x_per_cell < y_per_cell:
        grow = (y_per_cell * columns - (x1 - x0)) / 2
        x0, x1 = x0 - grow, x1 + grow
    else:
        grow = (x_per_cell * 2 * rows - (y1 - y0)) / 2
        y0, y1 = y0 - grow, y1 + grow
    return (x0, x1), (y0, y1)


def _visible(series: Series, x_range: tuple[float, float] | None,
             y_range: tuple[float, float] | None) -> bool:
    """Whether any point of ``series`` falls inside the plotted ranges."""
    if series.x.size == 0:
        return False
    inside = np.isfinite(series.x) & np.isfinite(series.y)
    if x_range is not None:
        inside &= (series.x >= x_range[0]) & (series.x <= x_range[1])
    if y_range is not None:
        inside &= (series.y >= y_range[0]) & (series.y <= y_range[1])
    return bool(inside.any())


class EvaluationPlot(PlotextPlot):
    """One evaluation plot."""

    DEFAULT_CSS = """
    EvaluationPlot { width: 1fr; height: 1fr; min-height: 6; }
    """

    def __init__(self, *, id: str | None = None, classes: str | None = None) -> None:  # noqa: A002
        super().__init__(id=id, classes=classes)
        self._data: PlotData | None = None
        self._message = "no run to show"
        self.ascii_mode = False

    @property
    def data(self) -> PlotData | None:
        return self._data

    def show(self, data: PlotData | None, message: str = "no run to show") -> None:
        """Plot ``data`` (None: show ``message`` instead)."""
        self._data = data
        self._message = message
        self.refresh()

    def set_ascii(self, flag: bool) -> None:
        self.ascii_mode = flag
        self.refresh()

    def render(self):
        plt = self.plt
        plt.clear_figure()
        data = self._data
        if data is None:
            plt.title(self._message)
            return super().render()
        columns = max(self.size.width - _FRAME_COLUMNS, 4)
        rows = max(self.size.height - _FRAME_ROWS, 2)
        plain = self.ascii_mode or self.app.no_color
        thinned = data.thinned(columns * 2)
        x_range, y_range = data.x_range, data.y_range
        if data.equal_aspect and x_range is not None and y_range is not None:
            x_range, y_range = square_ranges(x_range, y_range, columns, rows)
        carried: dict[tuple[str, int], str] = {}    # a hidden series' label, for its next kin
        for series in thinned.series:
            key = (series.role, series.run)
            if not _visible(series, x_range, y_range):
                if series.label:    # (plotext's legend also fails on a labelled series it cannot show)
                    carried.setdefault(key, series.label)
                continue
            label = series.label or carried.pop(key, "")
            marker, colour = series_style(series, plain)
            draw = plt.scatter if series.scatter else plt.plot
            draw(series.x.tolist(), series.y.tolist(), marker=marker, color=colour, label=label or None)
        title = data.title + (f"  ({data.note})" if data.note else "")
        plt.title(title)
        plt.xlabel(data.x_label)
        if x_range is not None and x_range[1] > x_range[0]:
            plt.xlim(*x_range)
        if y_range is not None and y_range[1] > y_range[0]:
            plt.ylim(*y_range)
        return super().render()

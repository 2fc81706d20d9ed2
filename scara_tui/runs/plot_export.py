"""Plots worth exporting: real vector SVG figures (and PNG where matplotlib is installed) of a
run's evaluation, with axes, ticks, units and a legend.

A figure is a grid of :class:`~scara_tui.runs.evaluation_view.PlotData` panels, the same
plots EVALUATE shows (:func:`joints_figure`: each joint's position and torque/force;
:func:`world_figure`: the path from above, the height and the path deviation). The SVG is
written here, as paths (each series thinned by :func:`~scara_tui.runs.evaluation_view.decimate`
to at most 2 points a pixel column, every peak kept); the PNG is drawn by matplotlib, an
optional extra (``pip install 'scara-tui[plots]'``): without it :func:`figure_png` raises
:class:`PlotsUnavailable` saying so.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from dataclasses import dataclass
from xml.sax.saxutils import escape

import numpy as np
from numpy.typing import NDArray

from scara_tui.core.errors import ScaraError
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
    RunView,
    Series,
    TimeWindow,
    decimate,
    deviation_plot,
    height_plot,
    joint_plot,
    path_plot,
)

#: How to install what PNG export needs.
PNG_INSTALL_HINT = "PNG plots need matplotlib: pip install 'scara-tui[plots]'"


class PlotsUnavailable(ScaraError):
    """A PNG was asked for and matplotlib is not installed."""


@dataclass(frozen=True)
class LineStyle:
    """How one series is drawn: colour (``#rrggbb``), dash pattern (SVG ``stroke-dasharray``,
    "" for solid) and line width (px); ``marker`` for points drawn as circles."""

    colour: str
    dash: str = ""
    width: float = 1.5
    marker: bool = False


#: (role, run) -> style; run 1 is the comparison (B).
STYLES: dict[tuple[str, int], LineStyle] = {
    (DESIRED, 0): LineStyle("#1f77b4", "6 3"), (ACTUAL, 0): LineStyle("#d62728"),
    (DESIRED, 1): LineStyle("#17becf", "6 3"), (ACTUAL, 1): LineStyle("#2ca02c"),
    (ERROR, 0): LineStyle("#d62728"), (ERROR, 1): LineStyle("#2ca02c"),
    (EFFORT, 0): LineStyle("#d62728"), (EFFORT, 1): LineStyle("#2ca02c"),
    (COMMANDED, 0): LineStyle("#1f77b4", "6 3"), (COMMANDED, 1): LineStyle("#17becf", "6 3"),
    (LIMIT, 0): LineStyle("#ff7f0e", "2 3", 1.2), (VIA, 0): LineStyle("#9467bd", marker=True),
    (OUTLINE, 0): LineStyle("#7f7f7f", "", 1.0),
}

#: One panel's size and margins (px).
PANEL_W, PANEL_H = 520, 280
LEFT, RIGHT, TOP, BOTTOM = 72, 16, 28, 46
#: The figure's title band (px).
TITLE_H = 34


def style_of(series: Series) -> LineStyle:
    """The drawing style of a series (by its role and run)."""
    return STYLES.get((series.role, series.run)) or STYLES.get((series.role, 0)) or LineStyle("#000000")


# ------------------------------------------------------------------------------- figures
def joints_figure(run: RunView, compare: RunView | None = None) -> list[PlotData]:
    """Each joint's position and torque/force (desired against actual, ±limit), rows by joint:
    eight panels for a figure of two columns."""
    window = TimeWindow.full(float(run.result.t[-1]))
    return [joint_plot(run, joint, quantity, window, compare)
            for joint in range(4) for quantity in ("position", "effort")]


def world_figure(run: RunView, compare: RunView | None = None, workcell: object = None,
                 reach_mm: float | None = None) -> list[PlotData]:
    """The tool's path from above (with the workcell and the reach), its height and its
    deviation from the desired path."""
    window = TimeWindow.full(float(run.result.t[-1]))
    return [path_plot(run, window, compare, workcell, reach_mm), height_plot(run, window, compare),
            deviation_plot(run, window, compare)]


# --------------------------------------------------------------------------------- ticks
def nice_ticks(low: float, high: float, target: int = 6) -> NDArray[np.float64]:
    """Round tick values (1, 2 or 5 times a power of ten apart) covering [low, high]: the
    multiples of the step inside the range, about ``target`` of them."""
    if not (math.isfinite(low) and math.isfinite(high)) or high <= low:
        return np.array([low]) if math.isfinite(low) else np.array([0.0])
    raw = (high - low) / max(target - 1, 1)
    power = 10.0 ** math.floor(math.log10(raw))
    step = next(m * power for m in (1.0, 2.0, 5.0, 10.0) if m * power >= raw * (1 - 1e-9))
    first = math.ceil(low / step - 1e-9) * step
    ticks = np.arange(first, high + step * 1e-9, step)
    return np.where(np.abs(ticks) < step * 1e-9, 0.0, ticks)


def tick_text(value: float, ticks: NDArray[np.float64]) -> str:
    """A tick's label with as many decimals as the step between ticks needs (never ``-0``)."""
    step = float(np.min(np.diff(ticks))) if ticks.size > 1 else 1.0
    decimals = max(0, -math.floor(math.log10(step) + 1e-9)) if step > 0 else 0
    text = f"{value:.{decimals}f}"
    return text[1:] if text.startswith("-") and float(text) == 0 else text


def _data_range(plot: PlotData) -> tuple[tuple[float, float], tuple[float, float]]:
    xs = [s.x[np.isfinite(s.x)] for s in plot.series if s.x.size]
    ys = [s.y[np.isfinite(s.y)] for s in plot.series if s.y.size]
    x_all = np.concatenate(xs) if xs else np.zeros(1)
    y_all = np.concatenate(ys) if ys else np.zeros(1)
    x_range = plot.x_range or (float(x_all.min()), float(x_all.max()))
    if plot.y_range is not None:
        y_range = plot.y_range
    else:
        lo, hi = float(y_all.min()), float(y_all.max())
        pad = 0.05 * (hi - lo) if hi > lo else max(abs(hi) * 0.05, 1.0)
        y_range = (lo - pad, hi + pad)
    if x_range[1] <= x_range[0]:
        x_range = (x_range[0] - 1.0, x_range[0] + 1.0)
    return x_range, y_range


def _square(x_range: tuple[float, float], y_range: tuple[float, float], width: float, height: float
            ) -> tuple[tuple[float, float], tuple[float, float]]:
    """Widen one range so a unit is as long across as down."""
    (x0, x1), (y0, y1) = x_range, y_range
    per_px = max((x1 - x0) / width, (y1 - y0) / height)
    xc, yc = (x0 + x1) / 2, (y0 + y1) / 2
    return (xc - per_px * width / 2, xc + per_px * width / 2), (yc - per_px * height / 2, yc + per_px * height / 2)


def panel_ranges(plot: PlotData) -> tuple[tuple[float, float], tuple[float, float]]:
    """The x and y ranges a panel of :data:`PANEL_W` x :data:`PANEL_H` shows."""
    x_range, y_range = _data_range(plot)
    if plot.equal_aspect:
        x_range, y_range = _square(x_range, y_range, PANEL_W - LEFT - RIGHT, PANEL_H - TOP - BOTTOM)
    return x_range, y_range


def axis_title(plot: PlotData) -> str:
    """The y axis's title with its unit: the plot's y label when it names one, else its title."""
    return plot.y_label if "[" in plot.y_label else plot.title


# ----------------------------------------------------------------------------------- SVG
def _path(x: NDArray[np.float64], y: NDArray[np.float64]) -> str:
    """SVG path data through the points, a new subpath after each gap (NaN)."""
    parts: list[str] = []
    pen_up = True
    for px, py in zip(x.tolist(), y.tolist()):
        if not (math.isfinite(px) and math.isfinite(py)):
            pen_up = True
            continue
        parts.append(f"{'M' if pen_up else 'L'}{px:.2f},{py:.2f}")
        pen_up = False
    return " ".join(parts)


def _panel_svg(plot: PlotData, number: int, ox: float, oy: float) -> list[str]:
    (x0, x1), (y0, y1) = panel_ranges(plot)
    width, height = PANEL_W - LEFT - RIGHT, PANEL_H - TOP - BOTTOM
    left, top = ox + LEFT, oy + TOP

    def sx(v: NDArray[np.float64] | float) -> NDArray[np.float64] | float:
        return left + (np.asarray(v, dtype=float) - x0) / (x1 - x0) * width

    def sy(v: NDArray[np.float64] | float) -> NDArray[np.float64] | float:
        return top + height - (np.asarray(v, dtype=float) - y0) / (y1 - y0) * height

    clip = f"panel{number}"
    out = ['<g class="panel">', f'<clipPath id="{clip}"><rect x="{left:.1f}" y="{top:.1f}" '
           f'width="{width}" height="{height}"/></clipPath>',
           f'<text class="title" x="{left + width / 2:.1f}" y="{oy + 18:.1f}" text-anchor="middle">'
           f'{escape(plot.title)}</text>']
    xt, yt = nice_ticks(x0, x1), nice_ticks(y0, y1)
    for value in xt:
        px = float(sx(value))
        out.append(f'<line class="grid" x1="{px:.2f}" y1="{top:.1f}" x2="{px:.2f}" y2="{top + height:.1f}"/>')
        out.append(f'<text class="tick" x="{px:.2f}" y="{top + height + 15:.1f}" text-anchor="middle">'
                   f'{tick_text(value, xt)}</text>')
    for value in yt:
        py = float(sy(value))
        out.append(f'<line class="grid" x1="{left:.1f}" y1="{py:.2f}" x2="{left + width:.1f}" y2="{py:.2f}"/>')
        out.append(f'<text class="tick" x="{left - 5:.1f}" y="{py + 4:.2f}" text-anchor="end">'
                   f'{tick_text(value, yt)}</text>')
    out.append(f'<rect class="frame" x="{left:.1f}" y="{top:.1f}" width="{width}" height="{height}"/>')
    out.append(f'<text class="axis" x="{left + width / 2:.1f}" y="{top + height + 36:.1f}" '
               f'text-anchor="middle">{escape(plot.x_label)}</text>')
    out.append(f'<text class="axis" transform="translate({ox + 16:.1f},{top + height / 2:.1f}) rotate(-90)" '
               f'text-anchor="middle">{escape(axis_title(plot))}</text>')
    out.append(f'<g clip-path="url(#{clip})">')
    for series in plot.series:
        style = style_of(series)
        x, y = series.x, series.y
        if not series.scatter and series.role != OUTLINE:
            x, y = decimate(x, y, width)
        if series.scatter or style.marker:
            for px, py in zip(np.atleast_1d(sx(x)).tolist(), np.atleast_1d(sy(y)).tolist()):
                if math.isfinite(px) and math.isfinite(py):
                    out.append(f'<circle cx="{px:.2f}" cy="{py:.2f}" r="3" fill="none" stroke="{style.colour}"/>')
            continue
        dash = f' stroke-dasharray="{style.dash}"' if style.dash else ""
        label = f' data-label="{escape(series.label, {chr(34): "&quot;"})}"' if series.label else ""
        out.append(f'<path class="series"{label} d="{_path(np.atleast_1d(sx(x)), np.atleast_1d(sy(y)))}" '
                   f'stroke="{style.colour}" stroke-width="{style.width}"{dash}/>')
    out.append("</g>")
    out.extend(_legend_svg(plot, left + width, top))
    out.append("</g>")
    return out


def _legend_svg(plot: PlotData, right: float, top: float) -> list[str]:
    entries = [s for s in plot.series if s.label]
    if not entries:
        return []
    box_w = 28 + 6.5 * max(len(s.label) for s in entries)
    x, y = right - box_w - 6, top + 6
    out = [f'<g class="legend"><rect x="{x:.1f}" y="{y:.1f}" width="{box_w:.1f}" height="{8 + 15 * len(entries)}" '
           f'fill="white" fill-opacity="0.85" stroke="#bbbbbb"/>']
    for i, series in enumerate(entries):
        style = style_of(series)
        ly = y + 12 + 15 * i
        if series.scatter or style.marker:
            out.append(f'<circle cx="{x + 14:.1f}" cy="{ly:.1f}" r="3" fill="none" stroke="{style.colour}"/>')
        else:
            dash = f' stroke-dasharray="{style.dash}"' if style.dash else ""
            out.append(f'<line x1="{x + 5:.1f}" y1="{ly:.1f}" x2="{x + 23:.1f}" y2="{ly:.1f}" '
                       f'stroke="{style.colour}" stroke-width="{style.width}"{dash}/>')
        out.append(f'<text class="legend" x="{x + 27:.1f}" y="{ly + 4:.1f}">{escape(series.label)}</text>')
    out.append("</g>")
    return out


def figure_svg(plots: Sequence[PlotData], title: str, columns: int = 1) -> str:
    """An SVG document of ``plots`` in a grid of ``columns`` (rows filled left to right), under
    ``title``: each panel with its title, a frame, grid lines, round ticks labelled on both
    axes, the axes' titles with units, the series as paths and a legend."""
    columns = max(1, min(columns, len(plots) or 1))
    rows = max(1, math.ceil(len(plots) / columns))
    width, height = PANEL_W * columns, TITLE_H + PANEL_H * rows
    out = ['<?xml version="1.0" encoding="UTF-8"?>',
           f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'viewBox="0 0 {width} {height}" font-family="DejaVu Sans, Arial, sans-serif">',
           "<style>.title{font-size:13px;font-weight:bold}.tick{font-size:10px;fill:#333}"
           ".axis{font-size:11px}.legend{font-size:10px}.grid{stroke:#e5e5e5;stroke-width:1}"
           ".frame{fill:none;stroke:#333;stroke-width:1}.series{fill:none;stroke-linejoin:round}</style>",
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text class="title" x="{width / 2:.1f}" y="22" text-anchor="middle" font-size="15">{escape(title)}</text>']
    for number, plot in enumerate(plots):
        row, col = divmod(number, columns)
        out.extend(_panel_svg(plot, number, col * PANEL_W, TITLE_H + row * PANEL_H))
    out.append("</svg>")
    return "\n".join(out) + "\n"


# ----------------------------------------------------------------------------------- PNG
def figure_png(plots: Sequence[PlotData], title: str, columns: int = 1, dpi: int = 100) -> bytes:
    """The figure of :func:`figure_svg` as a PNG image drawn by matplotlib.

    Raises
    ------
    PlotsUnavailable
        When matplotlib is not installed (:data:`PNG_INSTALL_HINT`).
    """
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        raise PlotsUnavailable(PNG_INSTALL_HINT) from None
    columns = max(1, min(columns, len(plots) or 1))
    rows = max(1, math.ceil(len(plots) / columns))
    figure = Figure(figsize=(PANEL_W * columns / dpi, (TITLE_H + PANEL_H * rows) / dpi), dpi=dpi)
    FigureCanvasAgg(figure)
    figure.suptitle(title)
    for number, plot in enumerate(plots):
        axes = figure.add_subplot(rows, columns, number + 1)
        for series in plot.series:
            style = style_of(series)
            if series.scatter or style.marker:
                axes.plot(series.x, series.y, "o", mfc="none", color=style.colour, label=series.label or None)
                continue
            dashes = tuple(float(v) for v in style.dash.split()) if style.dash else ()
            line, = axes.plot(series.x, series.y, color=style.colour, linewidth=style.width,
                              label=series.label or None)
            if dashes:
                line.set_dashes(dashes)
        (x0, x1), (y0, y1) = panel_ranges(plot)
        axes.set_xlim(x0, x1)
        axes.set_ylim(y0, y1)
        if plot.equal_aspect:
            axes.set_aspect("equal", adjustable="box")     # the ranges are squared already
        axes.set_title(plot.title, fontsize=10)
        axes.set_xlabel(plot.x_label)
        axes.set_ylabel(axis_title(plot))
        axes.grid(True, color="#e5e5e5")
        if any(s.label for s in plot.series):
            axes.legend(fontsize=8, loc="upper right")
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png")
    return buffer.getvalue()


def png_available() -> bool:
    """True when matplotlib is installed (PNG export works)."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return False
    return True

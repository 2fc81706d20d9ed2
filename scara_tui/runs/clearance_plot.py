"""EVALUATE's clearance-versus-time plot (no Textual here): the planned and the simulated
path's smallest clearance (mm) over time, the cell's margin as a line, zero, and each contact as
a marker at its depth, from a run's :class:`~scara_tui.runs.clearance.RunClearance`."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from scara_tui.core.units import MM_PER_M
from scara_tui.runs.clearance_view import all_contacts
from scara_tui.runs.evaluation_view import ACTUAL, DESIRED, LIMIT, VIA, PlotData, RunView, Series, TimeWindow

#: The plot's y axis ends at most this far above the margin line (mm), so the margin stays readable.
TOP_ABOVE_MARGIN_MM = 100.0
#: What the plot says for a run without clearances (saved before they were checked).
NO_CLEARANCE = "no clearance recorded for this run"


def _finite_in(times: NDArray[np.float64], values: NDArray[np.float64], window: TimeWindow
               ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    t = np.asarray(times, dtype=float)
    v = np.asarray(values, dtype=float)
    keep = np.isfinite(v) & (t >= window.start) & (t <= window.end)
    return t[keep], v[keep] * MM_PER_M


def clearance_plot(run: RunView, window: TimeWindow, compare: RunView | None = None) -> PlotData | None:
    """Smallest clearance (mm) over time in ``window``: planned and simulated (and the
    comparison run's simulated), the margin line, zero, the contacts at their depth.

    Returns None when ``run`` has no clearance recorded.
    """
    clearance = run.clearance
    if clearance is None:
        return None
    series: list[Series] = []
    lows, highs = [0.0], []
    views = [run] + ([compare] if compare is not None and compare.clearance is not None else [])
    for index, view in enumerate(views):
        tag = "" if len(views) == 1 else (" A" if index == 0 else " B")
        paths = [("planned", view.clearance.planned, DESIRED)] if index == 0 else []
        if view.clearance.simulated is not None:
            paths.append(("simulated", view.clearance.simulated, ACTUAL))
        for label, path, role in paths:
            t, mm = _finite_in(path.times, path.clearances, window)
            if t.size:
                series.append(Series(f"{label}{tag}", t, mm, role, index))
                lows.append(float(mm.min()))
                highs.append(float(mm.max()))
    contacts = [c for c in all_contacts(clearance) if window.start <= c.time <= window.end]
    if contacts:
        depths = np.array([-c.depth * MM_PER_M for c in contacts])
        series.append(Series("contacts", np.array([c.time for c in contacts]), depths, VIA, scatter=True))
        lows.append(float(depths.min()))
    margin = float(clearance.margin) * MM_PER_M
    ends = np.array([window.start, window.end])
    if margin > 0:
        series.append(Series(f"margin {margin:g} mm", ends, np.full(2, margin), LIMIT))
    series.append(Series("", ends, np.zeros(2), LIMIT))
    top = max(min(max(highs, default=margin), margin + TOP_ABOVE_MARGIN_MM), margin)
    bottom = min(lows)
    pad = max(1.0, 0.05 * (top - bottom))
    cell = clearance.workcell or "no workcell"
    note = cell if window.is_full else f"{cell}, {window.describe()}"
    return PlotData("clearance [mm]", "t [s]", "mm", tuple(series), (window.start, window.end),
                    (bottom - pad, top + pad), note=note)


__all__ = ["NO_CLEARANCE", "TOP_ABOVE_MARGIN_MM", "clearance_plot"]

"""What the screens show of a run's clearance (no Textual here): the smallest clearance per
motion for EVALUATE's summary, the contacts for its events table, and how long each contact
lasts, for PROGRAM's highlight of the bodies in contact during playback; and EDIT's F8 check of
a plan against the cell (:func:`plan_diagnostics`).

The data is a run record's :class:`~scara_tui.runs.clearance.RunClearance` (SI); values become
millimetres here, once. The rows are plain tuples that :mod:`scara_tui.runs.evaluation_view`
turns into its summary rows and events; the clearance-versus-time plot is
:mod:`scara_tui.runs.clearance_plot`. A run saved before clearances were checked has none: no rows.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from scara_tui.core.units import MM_PER_M
from scara_tui.engine.collision import CollisionWorld
from scara_tui.engine.workcell import Workcell
from scara_tui.language.diagnostics import Diagnostic
from scara_tui.language.plan import Plan
from scara_tui.runs.clearance import RunClearance, check_plan, clearance_warnings, collision_error

#: Most per-motion rows in the summary.
MAX_MOTION_ROWS = 200

#: A summary row: label, text, value in display units (NaN: none), unit.
Row = tuple[str, str, float, str]
#: An event row: time (s), kind, joint (None), program line, message.
Event = tuple[float, str, None, "int | None", str]


def all_contacts(clearance: Any) -> list[Any]:
    """The planned and the simulated path's contacts (ContactNote), in time order."""
    simulated = clearance.simulated.contacts if clearance.simulated is not None else ()
    return sorted([*clearance.planned.contacts, *simulated], key=lambda c: c.time)


def mm_text(value: float) -> str:
    """``12.3 mm``, or ``nothing near`` for an infinite clearance (m)."""
    return f"{value * MM_PER_M:.1f} mm" if math.isfinite(value) else "nothing near"


def _pair(bodies: tuple[str, str]) -> str:
    return "-".join(b for b in bodies if b)


def _mm_value(value: float) -> float:
    return value * MM_PER_M if math.isfinite(value) else math.nan


def clearance_rows(clearance: Any) -> list[Row]:
    """The summary's clearance rows of a :class:`~scara_tui.runs.clearance.RunClearance`
    (None: no rows): the smallest clearance of the planned and the simulated path with its
    bodies and line, the number of contacts, then each motion's smallest clearance (planned,
    and simulated where recorded), marked ``CONTACT`` below zero and ``< margin`` below the
    cell's margin, with the bodies at the minimum."""
    if clearance is None:
        return []
    rows: list[Row] = []
    for label, path in (("min clearance plan", clearance.planned), ("min clearance sim", clearance.simulated)):
        if path is None:
            continue
        worst = path.worst
        where = f" {_pair(worst.bodies)}" if worst is not None and worst.bodies[0] else ""
        where += f" (line {worst.line})" if worst is not None and worst.line else ""
        rows.append((label, mm_text(path.min_clearance) + where, _mm_value(path.min_clearance), "mm"))
    contacts = len(all_contacts(clearance))
    rows.append(("contacts", str(contacts), float(contacts), ""))
    simulated = clearance.simulated.motions if clearance.simulated is not None else ()
    motions = clearance.planned.motions
    for number, motion in enumerate(motions[:MAX_MOTION_ROWS], start=1):
        sim = simulated[number - 1] if number - 1 < len(simulated) else None
        text = mm_text(motion.min_clearance)
        if sim is not None:
            text += f" / sim {mm_text(sim.min_clearance)}"
        worst = sim if sim is not None and sim.min_clearance < motion.min_clearance else motion
        if worst.min_clearance < 0:
            text += " CONTACT"
        elif worst.below_margin:
            text += " < margin"
        if worst.bodies[0]:
            text += f" {_pair(worst.bodies)}"
        line = f" line {motion.line}" if motion.line else ""
        rows.append((f"motion {number}{line}", text, _mm_value(motion.min_clearance), "mm"))
    if len(motions) > MAX_MOTION_ROWS:
        rows.append((f"+{len(motions) - MAX_MOTION_ROWS} motions", "not listed", math.nan, ""))
    return rows


def contact_events(clearance: Any) -> list[Event]:
    """Each contact as an event at its first instant: the simulated arm's, or the plan's when
    the run was not simulated past them (None: no events)."""
    if clearance is None:
        return []
    simulated = clearance.simulated
    if simulated is not None and (simulated.contacts or not clearance.planned.contacts):
        return [(float(c.time), "contact", None, c.line, c.describe()) for c in simulated.contacts]
    return [(float(c.time), "contact", None, c.line, f"planned: {c.describe()}") for c in clearance.planned.contacts]


def plan_diagnostics(plan: Plan, world: CollisionWorld, cell: Workcell | None) -> list[Diagnostic]:
    """EDIT's F8 check of a plan against the cell, as ``scara-tui check`` makes it: each
    collision a located error at its statement (with the bodies, time, depth, pose and the
    hint), each motion whose clearance is below the cell's margin a warning at its line."""
    path = check_plan(plan, world, cell)
    collided = collision_error(plan, path, world)
    if collided is not None:
        return list(collided.diagnostics)
    margin = cell.margin if cell is not None else 0.0
    warnings = clearance_warnings(RunClearance(cell.name if cell is not None else None, margin, path))
    return [Diagnostic(plan.file, w.line or 0, 0, w.text, severity="warning") for w in warnings]


@dataclass(frozen=True)
class ContactSpan:
    """When a contact lasts on a checked path: from its first instant ``start`` to ``end`` (s),
    the first sample after it where the path is clear again (``inf`` if it never is), and its
    ``bodies`` (robot body, cell body)."""

    start: float
    end: float
    bodies: tuple[str, str]


def contact_spans(path: Any) -> tuple[ContactSpan, ...]:
    """The contacts of a :class:`~scara_tui.runs.clearance.PathClearance` (None: none) with how
    long each lasts, from the path's clearance samples."""
    if path is None:
        return ()
    times = np.asarray(path.times, dtype=float)
    clear = np.asarray(path.clearances, dtype=float) >= 0.0
    spans = []
    for contact in path.contacts:
        after = np.flatnonzero((times > contact.time) & clear)
        end = float(times[after[0]]) if after.size else math.inf
        spans.append(ContactSpan(float(contact.time), end, tuple(contact.bodies)))
    return tuple(spans)


def bodies_at(spans: Sequence[ContactSpan], time: float) -> frozenset[str]:
    """The bodies in contact at ``time`` (s) (a carried payload's contact shows on the tool too)."""
    bodies = {b for span in spans if span.start <= time <= span.end for b in span.bodies if b}
    if "payload" in bodies:
        bodies.add("tool")
    return frozenset(bodies)


__all__ = ["MAX_MOTION_ROWS", "ContactSpan", "all_contacts", "bodies_at", "clearance_rows", "contact_events",
           "contact_spans", "mm_text", "plan_diagnostics"]

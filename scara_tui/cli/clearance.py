"""How ``scara-tui run`` and ``check`` print clearances: the smallest of each path, with its
bodies and line."""

from __future__ import annotations

import math
from collections.abc import Sequence

from scara_tui.cli.output import Output
from scara_tui.core.units import MM_PER_M
from scara_tui.engine.workcell import Workcell
from scara_tui.language.plan import Plan
from scara_tui.runs.clearance import PathClearance


def clearance_text(path: PathClearance | None) -> str:
    """``12.345 mm (tool – table, line 14, t = 1.234 s)``, or ``nothing near`` / ``not checked``."""
    if path is None:
        return "not checked"
    worst = path.worst
    if worst is None or not math.isfinite(worst.min_clearance):
        return "nothing near"
    line = f"line {worst.line}, " if worst.line else ""
    return (f"{worst.min_clearance * MM_PER_M:.3f} mm ({worst.bodies[0]} – {worst.bodies[1]}, "
            f"{line}t = {worst.time:.3f} s)")


def print_clearance(out: Output, cell: Workcell | None, paths: Sequence[PathClearance | None]) -> None:
    """The ``clearance`` lines of ``run``'s results: planned and simulated minimum, and the
    cell's margin."""
    planned, simulated = (tuple(paths) + (None, None))[:2]
    margin = f"; margin {cell.margin * MM_PER_M:g} mm" if cell is not None else "; no workcell"
    out.line(f"  clearance min    planned {clearance_text(planned)}{margin}")
    if simulated is not None:
        out.line(f"                   simulated {clearance_text(simulated)}")


def limz_auto_text(plan: Plan) -> str | None:
    """``LIMZ AUTO 4 JUMPs at 182.5 … 230.0 mm, 0.321 s faster than at their fixed LIMZ``
    (None when no JUMP chose its height)."""
    auto = [t for t in plan.targets if t.auto_limz is not None and t.limz_mm is not None]
    if not auto:
        return None
    heights = sorted(t.limz_mm for t in auto)  # type: ignore[type-var]
    span = f"{heights[0]:.1f}" if heights[0] == heights[-1] else f"{heights[0]:.1f} … {heights[-1]:.1f}"
    count = f"{len(auto)} JUMP{'s' if len(auto) > 1 else ''}"
    return (f"LIMZ AUTO {count} at {span} mm, {plan.limz_saving:.3f} s faster than at "
            f"{'their' if len(auto) > 1 else 'its'} fixed LIMZ")

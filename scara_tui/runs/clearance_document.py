"""A run's clearance checks as JSON documents (mm, s, degrees), and back: for the run report,
``scara-tui check --json`` and saved runs (:mod:`scara_tui.runs.saved`).

Reading is forgiving, as for the rest of a saved run: a malformed or missing block is None
(a run saved before clearances were checked loads without them), never an exception.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from scara_tui.core.units import MM_PER_M
from scara_tui.runs.clearance import ContactNote, MotionClearance, PathClearance, RunClearance

#: Most clearance-versus-time samples a saved run keeps per path: the smallest of each of this
#: many equal runs of samples (a plot of a screen's width loses nothing, the minimum is kept).
MAX_SAVED_SAMPLES = 2000


def _mm(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else value * MM_PER_M


def motion_dict(motion: MotionClearance) -> dict[str, Any]:
    """``{line, kind, start_s, end_s, min_clearance_mm, bodies, clearance_time_s, margin_mm, limz_mm}``
    (``min_clearance_mm`` and ``bodies`` null when nothing was near; ``limz_mm`` null but for a
    JUMP)."""
    near = math.isfinite(motion.min_clearance)
    return {"line": motion.line, "kind": motion.kind, "start_s": motion.start, "end_s": motion.end,
            "min_clearance_mm": _mm(motion.min_clearance), "bodies": list(motion.bodies) if near else None,
            "clearance_time_s": motion.time if near else None, "margin_mm": _mm(motion.margin),
            "limz_mm": _mm(motion.limz)}


def contact_dict(contact: ContactNote) -> dict[str, Any]:
    """``{line, time_s, bodies, depth_mm, pose {x_mm, y_mm, z_mm, roll_deg}, q}``."""
    x, y, z, roll = contact.pose_mm_deg
    return {"line": contact.line, "time_s": contact.time, "bodies": list(contact.bodies),
            "depth_mm": contact.depth * MM_PER_M, "pose": {"x_mm": x, "y_mm": y, "z_mm": z, "roll_deg": roll},
            "q": list(contact.q)}


def path_summary(path: PathClearance) -> dict[str, Any]:
    """``{min_clearance_mm, bodies, line, time_s}`` of the path's closest motion (nulls when
    nothing was near)."""
    worst = path.worst
    if worst is None or not math.isfinite(worst.min_clearance):
        return {"min_clearance_mm": None, "bodies": None, "line": None, "time_s": None}
    return {"min_clearance_mm": _mm(worst.min_clearance), "bodies": list(worst.bodies), "line": worst.line,
            "time_s": worst.time}


def path_document(path: PathClearance) -> dict[str, Any]:
    """The whole path: summary, ``motions[]``, ``collisions[]`` and the (thinned) samples
    ``samples {time_s[], clearance_mm[]}``."""
    times, values = thinned(path.times, path.clearances, MAX_SAVED_SAMPLES)
    return {**path_summary(path), "motions": [motion_dict(m) for m in path.motions],
            "collisions": [contact_dict(c) for c in path.contacts],
            "samples": {"time_s": times.tolist(), "clearance_mm": (values * MM_PER_M).tolist()}}


def run_clearance_document(clearance: RunClearance) -> dict[str, Any]:
    """``{workcell, margin_mm, planned, simulated}`` (each path a :func:`path_document`)."""
    return {"workcell": clearance.workcell, "margin_mm": clearance.margin * MM_PER_M,
            "planned": path_document(clearance.planned),
            "simulated": path_document(clearance.simulated) if clearance.simulated is not None else None}


def thinned(times: NDArray[np.float64], values: NDArray[np.float64], most: int
            ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """At most ``most`` samples: of each of ``most`` equal runs of samples, the smallest value
    (at its time), so the minimum and every dip of a plot survive."""
    times, values = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    if times.size <= most:
        return times, values
    edges = np.linspace(0, times.size, most + 1).astype(np.int64)
    picks = np.array([start + int(np.argmin(values[start:stop])) for start, stop in zip(edges[:-1], edges[1:])])
    return times[picks], values[picks]


# ------------------------------------------------------------------- reading
def _float(value: Any, scale: float = 1.0, default: float | None = None) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return default
    return float(value) / scale if math.isfinite(value) else default


def _line(value: Any) -> int | None:
    return value if isinstance(value, int) and not isinstance(value, bool) else None


def _bodies(value: Any) -> tuple[str, str]:
    if isinstance(value, list) and len(value) == 2 and all(isinstance(v, str) for v in value):
        return (value[0], value[1])
    return ("", "")


def _motion(item: Any) -> MotionClearance | None:
    if not isinstance(item, dict):
        return None
    start, end = _float(item.get("start_s")), _float(item.get("end_s"))
    if start is None or end is None:
        return None
    clearance = _float(item.get("min_clearance_mm"), MM_PER_M, math.inf)
    time = _float(item.get("clearance_time_s"), default=start)
    margin = _float(item.get("margin_mm"), MM_PER_M, 0.0)
    return MotionClearance(line=_line(item.get("line")), kind=str(item.get("kind") or ""), start=start, end=end,
                           min_clearance=clearance, bodies=_bodies(item.get("bodies")), time=time,  # type: ignore[arg-type]
                           margin=margin, limz=_float(item.get("limz_mm"), MM_PER_M))  # type: ignore[arg-type]


def _contact(item: Any) -> ContactNote | None:
    if not isinstance(item, dict):
        return None
    time, depth = _float(item.get("time_s")), _float(item.get("depth_mm"), MM_PER_M)
    pose, q = item.get("pose"), item.get("q")
    if time is None or depth is None or not isinstance(pose, dict):
        return None
    values = [_float(pose.get(key)) for key in ("x_mm", "y_mm", "z_mm", "roll_deg")]
    joints = [_float(v) for v in q] if isinstance(q, list) and len(q) == 4 else [None] * 4
    if any(v is None for v in values + joints):
        return None
    return ContactNote(_line(item.get("line")), time, _bodies(item.get("bodies")), depth,
                       tuple(joints), tuple(values))  # type: ignore[arg-type]


def path_from_document(data: Any) -> PathClearance | None:
    """A :func:`path_document` read back (None when ``data`` is not one)."""
    if not isinstance(data, dict) or not isinstance(data.get("motions"), list):
        return None
    motions = [_motion(m) for m in data["motions"]]
    contacts = [_contact(c) for c in data.get("collisions") or []] if isinstance(data.get("collisions"), list) else []
    samples = data.get("samples") if isinstance(data.get("samples"), dict) else {}
    try:
        times = np.array(samples.get("time_s") or [], dtype=float)
        values = np.array(samples.get("clearance_mm") or [], dtype=float) / MM_PER_M
    except (TypeError, ValueError):
        times = values = np.zeros(0)
    if times.ndim != 1 or times.shape != values.shape:
        times = values = np.zeros(0)
    return PathClearance(tuple(m for m in motions if m is not None), tuple(c for c in contacts if c is not None),
                         times, values)


def run_clearance_from_document(data: Any) -> RunClearance | None:
    """A :func:`run_clearance_document` read back (None when absent or malformed: a run saved
    before clearances were checked)."""
    if not isinstance(data, dict):
        return None
    planned = path_from_document(data.get("planned"))
    if planned is None:
        return None
    workcell = data.get("workcell")
    return RunClearance(workcell if isinstance(workcell, str) else None,
                        _float(data.get("margin_mm"), MM_PER_M, 0.0),  # type: ignore[arg-type]
                        planned, path_from_document(data.get("simulated")))

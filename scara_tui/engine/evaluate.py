"""Evaluation of a simulated run (seed §6.3): joint-space tracking, world-space path deviation,
effort against the actuator limits, and every violation with its time.

Arrays on :class:`Evaluation` are SI (rad, m, rad/s, m/s, N·m, N); path deviation is in mm as
its name says. :meth:`Evaluation.to_dict` converts to human units and names them in the keys.
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from scara_tui.core.fileio import atomic_write_text
from scara_tui.core.json_text import json_text
from scara_tui.core.units import DEG_PER_RAD, EFFORT_IDS, EFFORT_NAMES, JOINT_IDS, JOINT_SCALE, JOINT_UNITS, MM_PER_M
from scara_tui.engine.kinematics import wrap_angle
from scara_tui.engine.result import Event, SimulationResult

SCHEMA = "scara-tui/evaluation/1"
#: Which event kinds count as violations.
VIOLATION_KINDS = ("saturation", "limit", "divergence")


def _rms(values: NDArray[np.float64], axis: int = 0) -> NDArray[np.float64]:
    return np.sqrt(np.mean(values ** 2, axis=axis))


@dataclass(frozen=True, eq=False)
class Evaluation:
    """Figures of merit of one run.

    Attributes
    ----------
    position_error_max, position_error_rms : ndarray, shape (4,)
        |q_d − q| (rad, rad, m, rad).
    velocity_error_max, velocity_error_rms : ndarray, shape (4,)
        |q̇_d − q̇| (rad/s, rad/s, m/s, rad/s).
    path_deviation_max_mm, path_deviation_rms_mm : float
        Distance between the actual and desired tool centre point (mm).
    roll_deviation_max : float
        Largest tool-angle deviation (rad).
    cycle_time : float
        Duration of the motion (s): the trajectory's planned duration (the simulation grid may
        end up to one step after it).
    peak_effort, effort_limit, peak_effort_pct : ndarray, shape (4,)
        Largest commanded |τ| (before clipping: what the motion asked of the actuator)
        (N·m, N·m, N, N·m), the actuator limits, and their ratio in % (over 100 when the
        actuator saturated).
    peak_applied_effort : ndarray, shape (4,)
        Largest applied |τ| (after clipping; at most the limit when the controller clips).
    violations : tuple of Event
        Saturations, limit hits and divergence, in time order.
    diverged_at : float or None
        Time (s) the run diverged (a batch row keeps running NaN after it), else None. The
        figures are then over the samples before the divergence.
    result : SimulationResult
        The run evaluated (for the time-series export).
    """

    position_error_max: NDArray[np.float64]
    position_error_rms: NDArray[np.float64]
    velocity_error_max: NDArray[np.float64]
    velocity_error_rms: NDArray[np.float64]
    path_deviation_max_mm: float
    path_deviation_rms_mm: float
    roll_deviation_max: float
    cycle_time: float
    peak_effort: NDArray[np.float64]
    effort_limit: NDArray[np.float64]
    peak_effort_pct: NDArray[np.float64]
    peak_applied_effort: NDArray[np.float64]
    violations: tuple[Event, ...]
    result: SimulationResult
    diverged_at: float | None = None

    def to_dict(self) -> dict[str, object]:
        """JSON-ready summary in mm, degrees, N·m, N and % (units in the key names)."""
        joints = {}
        for j in range(4):
            unit, scale, effort, eunit = JOINT_UNITS[j], JOINT_SCALE[j], EFFORT_NAMES[j], EFFORT_IDS[j]
            joints[f"j{j + 1}"] = {
                "name": JOINT_IDS[j],
                f"max_position_error_{unit}": float(self.position_error_max[j] * scale),
                f"rms_position_error_{unit}": float(self.position_error_rms[j] * scale),
                f"max_velocity_error_{unit}_s": float(self.velocity_error_max[j] * scale),
                f"rms_velocity_error_{unit}_s": float(self.velocity_error_rms[j] * scale),
                f"peak_{effort}_{eunit}": float(self.peak_effort[j]),
                f"peak_applied_{effort}_{eunit}": float(self.peak_applied_effort[j]),
                f"{effort}_limit_{eunit}": float(self.effort_limit[j]),
                f"peak_{effort}_pct_of_limit": float(self.peak_effort_pct[j]),
            }
        res = self.result
        return {
            "schema": SCHEMA,
            "robot": res.robot.name,
            "payload_kg": res.robot.payload.mass,
            "dt_s": res.dt,
            "samples": int(res.t.size),
            "diverged": self.diverged_at is not None,
            "diverged_at_s": self.diverged_at,
            "cycle_time_s": self.cycle_time,
            "max_path_deviation_mm": self.path_deviation_max_mm,
            "rms_path_deviation_mm": self.path_deviation_rms_mm,
            "max_roll_deviation_deg": self.roll_deviation_max * DEG_PER_RAD,
            "joints": joints,
            "violation_count": len(self.violations),
            "violations": [e.to_dict() for e in self.violations],
            "events": [e.to_dict() for e in res.events],
            "controller": res.controller.to_dict(),
        }

    def to_json(self) -> str:
        """:meth:`to_dict` as indented JSON text."""
        return json_text(self.to_dict())

    def write_json(self, path: str | os.PathLike[str]) -> None:
        """Write :meth:`to_json` atomically."""
        atomic_write_text(path, self.to_json())

    def csv_text(self) -> str:
        """The run's time series as CSV, one row per sample, units in the header."""
        res = self.result
        columns: list[tuple[str, NDArray[np.float64]]] = [("t_s", res.t), ("segment", res.segment.astype(float))]
        for j in range(4):
            name, unit, scale = JOINT_IDS[j], JOINT_UNITS[j], JOINT_SCALE[j]
            effort, eunit = EFFORT_NAMES[j], EFFORT_IDS[j]
            columns += [
                (f"{name}_desired_{unit}", res.q_d[:, j] * scale), (f"{name}_{unit}", res.q[:, j] * scale),
                (f"{name}_error_{unit}", res.error[:, j] * scale),
                (f"{name}_rate_desired_{unit}_s", res.qd_d[:, j] * scale), (f"{name}_rate_{unit}_s", res.qd[:, j] * scale),
                (f"{name}_{effort}_{eunit}", res.tau[:, j]),
                (f"{name}_{effort}_commanded_{eunit}", res.commanded_effort[:, j]),
            ]
        for prefix, pose in (("desired_", res.x_d), ("", res.x)):
            columns += [(f"{prefix}{axis}_mm", pose[:, i] * MM_PER_M) for i, axis in enumerate("xyz")]
            columns.append((f"{prefix}roll_deg", pose[:, 3] * DEG_PER_RAD))
        columns.append(("path_deviation_mm", path_deviation(res) * MM_PER_M))
        table = np.column_stack([values for _, values in columns])
        buffer = io.StringIO()
        np.savetxt(buffer, table, fmt="%.9g", delimiter=",", header=",".join(n for n, _ in columns), comments="")
        return buffer.getvalue()

    def write_csv(self, path: str | os.PathLike[str]) -> None:
        """Write :meth:`csv_text` atomically."""
        atomic_write_text(path, self.csv_text())


def path_deviation(result: SimulationResult) -> NDArray[np.float64]:
    """Distance (m) between the actual and desired tool centre point per sample, shape (N,)."""
    return np.linalg.norm(result.x[:, :3] - result.x_d[:, :3], axis=1)


def evaluate(result: SimulationResult) -> Evaluation:
    """Compute the figures of merit of ``result`` (see :class:`Evaluation`).

    A diverged run (a batch row: NaN after the divergence) is evaluated over its finite samples
    and flagged with :attr:`Evaluation.diverged_at`.
    """
    error = np.abs(result.q_d - result.q)
    rate_error = np.abs(result.qd_d - result.qd)
    deviation = path_deviation(result)
    roll = np.abs(wrap_angle(result.x_d[:, 3] - result.x[:, 3]))
    limit = result.robot.effort_max
    commanded, applied = np.abs(result.commanded_effort), np.abs(result.tau)
    diverged_at = _divergence_time(result)
    if diverged_at is not None:
        error, rate_error, commanded, applied = (_finite_rows(a) for a in (error, rate_error, commanded, applied))
        keep = np.isfinite(deviation) & np.isfinite(roll)
        deviation, roll = deviation[keep], roll[keep]
    peak = np.max(commanded, axis=0)
    peak_applied = np.max(applied, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        pct = np.where(limit > 0, 100.0 * peak / limit, np.inf)
    return Evaluation(
        position_error_max=error.max(axis=0), position_error_rms=_rms(error),
        velocity_error_max=rate_error.max(axis=0), velocity_error_rms=_rms(rate_error),
        path_deviation_max_mm=float(deviation.max() * MM_PER_M),
        path_deviation_rms_mm=float(_rms(deviation) * MM_PER_M),
        roll_deviation_max=float(roll.max()), cycle_time=result.cycle_time,
        peak_effort=peak, effort_limit=limit, peak_effort_pct=pct, peak_applied_effort=peak_applied,
        violations=tuple(e for e in result.events if e.kind in VIOLATION_KINDS), result=result,
        diverged_at=diverged_at)


def _finite_rows(values: NDArray[np.float64]) -> NDArray[np.float64]:
    return values[np.all(np.isfinite(values), axis=1)]


def _divergence_time(result: SimulationResult) -> float | None:
    """When the run diverged: its "divergence" event, else its first non-finite sample; or None."""
    for event in result.events:
        if event.kind == "divergence":
            return float(event.time)
    finite = (np.all(np.isfinite(result.q), axis=1) & np.all(np.isfinite(result.qd), axis=1)
              & np.all(np.isfinite(result.x), axis=1))
    if np.all(finite):
        return None
    return float(result.t[int(np.argmin(finite))])

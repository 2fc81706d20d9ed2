"""Saved runs: EVALUATE's export (CSV time series + JSON evaluation) and loading them back
(no Textual here).

A saved run is two files in the workspace's ``results/`` folder::

    results/demo_1_ideal.csv    the time series (Evaluation.csv_text: mm, degrees, N·m, N)
    results/demo_1_ideal.json   the evaluation (schema scara-tui/evaluation/1) plus
                                "run": {"name", "program", "segment_lines", "warnings", "csv"}

``scara-tui run --report R.json --csv R.csv`` writes the same pair (the report nests the
evaluation), so FILES can show headless results in EVALUATE too.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from scara_tui.core.errors import ScaraError
from scara_tui.core.fileio import atomic_write_text
from scara_tui.core.units import joints_from_human, pose_from_human
from scara_tui.engine.control import ControllerConfig
from scara_tui.engine.evaluate import SCHEMA as EVALUATION_SCHEMA
from scara_tui.engine.evaluate import evaluate
from scara_tui.engine.result import Event, SimulationResult
from scara_tui.runs.evaluation_view import export_stem
from scara_tui.runs.record import RunRecord

_NAMES = ("theta1", "theta2", "d3", "theta4")
_UNITS = ("deg", "deg", "mm", "deg")
_EFFORT = ("torque_nm", "torque_nm", "force_n", "torque_nm")
_EFFORT_COMMANDED = ("torque_commanded_nm", "torque_commanded_nm", "force_commanded_n", "torque_commanded_nm")


def free_stem(folder: Path, stem: str, suffixes: tuple[str, ...]) -> str:
    """``stem``, or ``stem-2``, ``stem-3``... so that no ``stem<suffix>`` file exists yet."""
    candidate, number = stem, 1
    while any((folder / f"{candidate}{suffix}").exists() for suffix in suffixes):
        number += 1
        candidate = f"{stem}-{number}"
    return candidate


def export_run(record: RunRecord, folder: Path, stem: str | None = None) -> tuple[Path, Path]:
    """Write a run's CSV and JSON into ``folder`` (created if needed), never overwriting.

    Returns
    -------
    (csv_path, json_path)

    Raises
    ------
    OSError
        When the folder or the files cannot be written.
    """
    evaluation = record.evaluation if record.evaluation is not None else evaluate(record.result)
    folder.mkdir(parents=True, exist_ok=True)
    stem = free_stem(folder, stem or export_stem(record.name), (".csv", ".json"))
    csv_path, json_path = folder / f"{stem}.csv", folder / f"{stem}.json"
    atomic_write_text(csv_path, evaluation.csv_text())
    document = evaluation.to_dict()
    document["run"] = {
        "name": record.name,
        "program": record.program.name if record.program is not None else None,
        "segment_lines": list(record.extra.get("segment_lines", ())),
        "warnings": [w for w in record.extra.get("warnings", ()) if isinstance(w, dict)],
        "csv": csv_path.name,
    }
    for key in START_KEYS:
        if key in record.extra:
            document["run"][key] = record.extra[key]
    atomic_write_text(json_path, json.dumps(document, indent=2, ensure_ascii=False) + "\n")
    return csv_path, json_path


#: RunRecord extra keys telling where a run started (PROGRAM writes them), kept in saved runs.
START_KEYS = ("start_q", "start_pose_mm_deg", "start_hand", "start_is_home")


def _evaluation_document(data: Any) -> dict[str, Any] | None:
    if not isinstance(data, dict):
        return None
    if data.get("schema") == EVALUATION_SCHEMA:
        return data
    nested = data.get("evaluation")
    if isinstance(nested, dict) and nested.get("schema") == EVALUATION_SCHEMA:
        return nested
    return None


def _controller(data: Any) -> ControllerConfig:
    if not isinstance(data, dict):
        return ControllerConfig()
    mapping = {"bandwidth_rad_s": "bandwidth", "kp_1_s2": "kp", "kv_1_s": "kv"}
    fields = {}
    for key, value in data.items():
        name = mapping.get(key, key)
        if name in ControllerConfig.__dataclass_fields__:
            fields[name] = value
    try:
        return ControllerConfig(**fields)
    except (TypeError, ValueError, ScaraError):
        return ControllerConfig()


def _events(items: Any) -> tuple[Event, ...]:
    events = []
    for item in items if isinstance(items, list) else []:
        if not isinstance(item, dict):
            continue
        try:
            events.append(Event(float(item["time_s"]), str(item["kind"]),
                                None if item.get("joint") is None else int(item["joint"]),
                                str(item.get("message", "")), int(item.get("segment", -1)),
                                None if item.get("end_s") is None else float(item["end_s"])))
        except (KeyError, TypeError, ValueError):
            continue
    return tuple(sorted(events, key=lambda e: e.time))


def _columns(text: str, name: str) -> dict[str, np.ndarray]:
    reader = csv.reader(io.StringIO(text))
    try:
        header = next(reader)
    except StopIteration:
        raise ScaraError(f"{name}: the CSV file is empty") from None
    try:
        table = np.array([[float(v) for v in row] for row in reader if row], dtype=float)
    except ValueError:
        raise ScaraError(f"{name}: the CSV file holds something that is not a number") from None
    if table.ndim != 2 or table.shape[1] != len(header) or table.shape[0] < 2:
        raise ScaraError(f"{name}: the CSV file has no time series")
    return {column: table[:, i] for i, column in enumerate(header)}


def _commanded_effort(columns: dict[str, np.ndarray]) -> np.ndarray | None:
    """The commanded (before clipping) effort columns, shape (N, 4); None in files from before
    they were written (the applied effort then stands for it)."""
    names = [f"{n}_{e}" for n, e in zip(_NAMES, _EFFORT_COMMANDED)]
    if not all(name in columns for name in names):
        return None
    return np.column_stack([columns[name] for name in names])


def _robot(robot: Any, payload_kg: Any) -> Any:
    """The workspace's robot with the run's payload mass (the file keeps no payload inertia)."""
    mass = _positive_float(payload_kg)
    return robot if mass is None else robot.with_payload(mass)


def _positive_float(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value) if np.isfinite(value) and value > 0 else None


def load_run(json_path: Path, workspace: Any) -> RunRecord | None:
    """A saved run as a RunRecord (None when ``json_path`` is not a saved evaluation).

    Raises
    ------
    ScaraError
        When it is one but its CSV is missing or malformed.
    """
    try:
        data = json.loads(Path(json_path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError):
        return None
    document = _evaluation_document(data)
    if document is None:
        return None
    meta = data.get("run") if isinstance(data.get("run"), dict) else {}
    csv_name = meta.get("csv") or Path(json_path).with_suffix(".csv").name
    csv_path = workspace.resolve((Path(json_path).parent / csv_name).relative_to(workspace.folder))
    try:
        columns = _columns(csv_path.read_text(encoding="utf-8"), csv_path.name)
    except OSError:
        raise ScaraError(f"{Path(json_path).name}: its time series {csv_path.name} cannot be read") from None
    try:
        t = columns["t_s"]
        stack = lambda fmt: np.column_stack([columns[fmt.format(n=n, u=u)] for n, u in zip(_NAMES, _UNITS)])  # noqa: E731
        q_d = joints_from_human(stack("{n}_desired_{u}"))
        q = joints_from_human(stack("{n}_{u}"))
        qd_d = joints_from_human(stack("{n}_rate_desired_{u}_s"))
        qd = joints_from_human(stack("{n}_rate_{u}_s"))
        tau = np.column_stack([columns[f"{n}_{e}"] for n, e in zip(_NAMES, _EFFORT)])
        x_d = pose_from_human(np.column_stack([columns[f"desired_{a}"] for a in ("x_mm", "y_mm", "z_mm", "roll_deg")]))
        x = pose_from_human(np.column_stack([columns[a] for a in ("x_mm", "y_mm", "z_mm", "roll_deg")]))
        segment = columns["segment"].astype(np.int64)
    except KeyError as exc:
        raise ScaraError(f"{csv_path.name}: column {exc.args[0]} is missing") from None
    dt = float(document.get("dt_s") or (t[1] - t[0]))
    result = SimulationResult(t=t, q_d=q_d, qd_d=qd_d, qdd_d=np.zeros_like(q_d), q=q, qd=qd, tau=tau,
                              x_d=x_d, x=x, segment=segment, events=_events(document.get("events")),
                              robot=_robot(workspace.robot, document.get("payload_kg")),
                              controller=_controller(document.get("controller")), dt=dt, tau_cmd=_commanded_effort(columns),
                              planned_duration=_positive_float(document.get("cycle_time_s")))
    lines = meta.get("segment_lines")
    if not isinstance(lines, list):
        segments = (data.get("plan") or {}).get("segments") if isinstance(data.get("plan"), dict) else None
        lines = [s.get("line") for s in segments] if isinstance(segments, list) else []
    name = meta.get("name") or f"saved {Path(json_path).stem}"
    program = meta.get("program")
    return RunRecord(name=f"{name} [saved]", program=workspace.folder / program if isinstance(program, str) else None,
                     result=result, evaluation=evaluate(result),
                     extra={"segment_lines": lines, "saved_from": str(json_path),
                            "warnings": [w for w in meta.get("warnings") or () if isinstance(w, dict)],
                            **{key: meta[key] for key in START_KEYS if key in meta}})

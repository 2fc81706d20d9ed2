"""``scara-tui run PROGRAM``: plan, simulate and evaluate a robot program without a screen.

Prints a readable summary (cycle time, tracking and path errors, peak efforts against the
limits, warnings), optionally writes the full evaluation as JSON (``--report``, schema
``scara-tui/run-report/1``, documented in docs/headless.md) and the time series as CSV
(``--csv``), and gates CI: each ``--max-*`` bound that is exceeded fails the run.

Exit codes (:mod:`scara_tui.cli.exitcodes`): 0 every gate passed; 1 a gate failed; 2 the
program, a points/robot file or an argument is wrong (or the simulation diverged);
3 an internal error.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time as clock
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from scara_tui import __version__
from scara_tui.cli import exitcodes
from scara_tui.cli.options import (
    ArgumentProblem,
    add_input_options,
    check_output,
    in_range,
    limits_from,
    workcell_text,
)
from scara_tui.cli.output import Output, Progress, guarded
from scara_tui.core.fileio import atomic_write_text
from scara_tui.core.json_text import json_text
from scara_tui.core.units import JOINT_NAMES, JOINT_SCALE, JOINT_SUFFIXES, JOINT_UNITS
from scara_tui.engine import ControllerConfig
from scara_tui.engine.evaluate import Evaluation
from scara_tui.engine.result import SimulationResult
from scara_tui.language.plan import Plan
from scara_tui.language.points import Point
from scara_tui.runs.describe import describe_controller
from scara_tui.runs.inputs import LoadedProgram, load_program
from scara_tui.runs.runner import run_plan
from scara_tui.runs.saved import record_document

HELP = "plan, simulate and evaluate a robot program headless (for CI)"
SCHEMA = "scara-tui/run-report/1"
#: Show a progress bar (on a terminal) when a run has more steps than this.
PROGRESS_STEPS = 5000


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("program", metavar="PROGRAM", help="program file (.prg)")
    add_input_options(parser)
    sim = parser.add_argument_group("simulation and the controller's model")
    sim.add_argument("--dt", type=float, default=1e-3, metavar="S", help="integration step in seconds (default 0.001)")
    sim.add_argument("--bandwidth", type=float, default=None, metavar="RAD_S",
                     help=f"controller bandwidth ω in rad/s: Kp = ω², Kv = 2ω "
                          f"(default {ControllerConfig().bandwidth:g})")
    sim.add_argument("--payload-unknown", action="store_true", help="the controller's model never sees the payload")
    sim.add_argument("--mass-error", type=float, default=0.0, metavar="PCT",
                     help="error of the model's masses in percent (e.g. 10 or -10)")
    sim.add_argument("--inertia-error", type=float, default=0.0, metavar="PCT",
                     help="error of the model's moments of inertia in percent")
    sim.add_argument("--no-inertia-comp", action="store_true", help="switch off inertia compensation (Fig. 8 block 1)")
    sim.add_argument("--no-bias-comp", action="store_true",
                     help="switch off Coriolis/centrifugal compensation (block 2)")
    sim.add_argument("--no-gravity-comp", action="store_true", help="switch off gravity compensation (block 3)")
    sim.add_argument("--no-saturation", action="store_true", help="do not clip efforts at the actuator limits")
    gates = parser.add_argument_group("gates (exit code 1 when one is exceeded)")
    gates.add_argument("--max-path-dev", type=float, metavar="MM", help="largest tool path deviation in mm")
    gates.add_argument("--max-joint-error", type=float, metavar="DEG_OR_MM",
                       help="largest joint tracking error: degrees for θ1, θ2, θ4, mm for d3")
    gates.add_argument("--max-cycle-time", type=float, metavar="S", help="longest cycle time in seconds")
    gates.add_argument("--max-torque-pct", type=float, metavar="PCT",
                       help="largest peak effort of any joint in percent of its limit")
    gates.add_argument("--fail-on-warning", action="store_true",
                       help="fail the run on any warning (saturation, joint limit, program warning)")
    output = parser.add_argument_group("output")
    output.add_argument("--report", metavar="FILE.json", help="write the full evaluation as JSON (scara-tui/run-report/1)")
    output.add_argument("--csv", metavar="FILE", help="write the simulated time series as CSV")
    output.add_argument("--frames", choices=("none", "ascii", "braille"), default="none",
                        help="at each DISPLAY, also print a wireframe frame of the robot (default none)")
    output.add_argument("-q", "--quiet", action="store_true", help="print only warnings, gate failures and the result line")


@dataclass(frozen=True)
class Gate:
    """One CI bound and its outcome."""

    name: str
    option: str
    limit: float
    value: float
    unit: str

    @property
    def passed(self) -> bool:
        return self.value <= self.limit

    def to_dict(self) -> dict[str, object]:
        return {"name": self.name, "option": self.option, "limit": self.limit, "value": self.value,
                "unit": self.unit, "passed": self.passed}


def execute(args: argparse.Namespace) -> int:
    return guarded(lambda out, err: _run(args, out, err))


def controller_from(args: argparse.Namespace) -> ControllerConfig:
    """The ControllerConfig the options describe."""
    kwargs: dict[str, object] = {}
    if args.bandwidth is not None:
        kwargs["bandwidth"] = args.bandwidth
    return ControllerConfig(compensate_inertia=not args.no_inertia_comp, compensate_bias=not args.no_bias_comp,
                            compensate_gravity=not args.no_gravity_comp, mass_error_pct=args.mass_error,
                            inertia_error_pct=args.inertia_error, payload_known=not args.payload_unknown,
                            saturate=not args.no_saturation, **kwargs)  # type: ignore[arg-type]


#: Largest --bandwidth (rad/s): far above any servo loop, and ω² still a plain number.
MAX_BANDWIDTH = 10_000.0
#: Largest --mass-error / --inertia-error (%): a model ten times off is already absurd.
MAX_MODEL_ERROR_PCT = 1000.0


def _check_arguments(args: argparse.Namespace) -> None:
    if not (math.isfinite(args.dt) and 0.0 < args.dt <= 0.1):
        raise ArgumentProblem(f"--dt must be a time step in seconds, more than 0 and at most 0.1, got {args.dt:g}")
    for option in ("max_path_dev", "max_joint_error", "max_cycle_time", "max_torque_pct"):
        value = getattr(args, option)
        if value is not None and not (math.isfinite(value) and value >= 0.0):
            raise ArgumentProblem(f"--{option.replace('_', '-')} must be a number of 0 or more, got {value:g}")
    in_range("--bandwidth", args.bandwidth, 0.0, MAX_BANDWIDTH, "rad/s", low_open=True)
    in_range("--mass-error", args.mass_error, -100.0, MAX_MODEL_ERROR_PCT, "%", low_open=True)
    in_range("--inertia-error", args.inertia_error, -100.0, MAX_MODEL_ERROR_PCT, "%", low_open=True)
    inputs = (args.program, args.robot, args.points, args.workcell, Path(args.program).parent / "points.yaml",
              Path(args.program).parent / "robot.yaml", Path(args.program).parent / "workcell.yaml")
    for option in ("report", "csv"):
        check_output(f"--{option}", getattr(args, option), inputs)
    if args.report and args.csv and os.path.realpath(args.report) == os.path.realpath(args.csv):
        raise ArgumentProblem(f"--report and --csv name the same file ({args.csv}); name two files")


def _run(args: argparse.Namespace, out: Output, err: Output) -> int:
    _check_arguments(args)
    limits = limits_from(args)
    controller = controller_from(args)
    loaded = load_program(args.program, args.robot, args.points, limits, workcell_file=args.workcell,
                          use_workcell=not args.no_workcell)
    plan = loaded.interpreter.execute_program(loaded.text, loaded.name)
    if not args.quiet:
        _print_header(out, loaded, plan)
    steps = plan.duration / args.dt
    progress = Progress("simulating", sys.stderr, enabled=steps > PROGRESS_STEPS)
    started = clock.perf_counter()
    try:
        outcome = run_plan(plan, loaded.name, loaded.path.resolve(), controller, dt=args.dt, limits=limits,
                           progress=progress)
    finally:
        progress.close()
    elapsed = clock.perf_counter() - started
    result, evaluation = outcome.result, outcome.evaluation
    warnings = _warnings(plan, evaluation)
    gates = _gates(args, evaluation)
    failed = [g for g in gates if not g.passed]
    warned_fail = bool(args.fail_on_warning and warnings)
    code = exitcodes.GATE_FAILED if failed or warned_fail else exitcodes.OK
    if not args.quiet:
        _print_events(out, plan, result, loaded, args.frames)
        out.line(f"simulated {result.t.size} samples at dt = {args.dt * 1000:g} ms in {elapsed:.2f} s "
                 f"({describe_controller(controller, complete=True)})", "dim")
        _print_summary(out, evaluation)
    _print_warnings(out, warnings, args.quiet)
    _print_gates(out, gates, args.quiet)
    if args.report:
        report = run_report(loaded, plan, evaluation, warnings, gates, code)
        csv_name = os.path.relpath(Path(args.csv).resolve(), Path(args.report).resolve().parent) if args.csv else None
        name = f"{loaded.path.name} ({describe_controller(controller)})"
        report["run"] = record_document(outcome.record(name), csv_name)
        _write(args.report, json_text(report))
    if args.csv:
        try:
            evaluation.write_csv(args.csv)              # streamed block by block, atomically
        except OSError as exc:
            raise ArgumentProblem(f"cannot write {args.csv}: {exc.strerror or exc}") from None
    verdict = out.style("PASS", "green", "bold") if code == exitcodes.OK else out.style("FAIL", "red", "bold")
    reason = ""
    if failed:
        reason = f" ({len(failed)} gate{'s' if len(failed) > 1 else ''} failed)"
    elif warned_fail:
        reason = f" ({len(warnings)} warning{'s' if len(warnings) > 1 else ''} with --fail-on-warning)"
    out.line(f"{loaded.name}: {verdict}{reason}: cycle time {evaluation.cycle_time:.3f} s, "
             f"path deviation {evaluation.path_deviation_max_mm:.3f} mm, "
             f"peak effort {float(np.max(evaluation.peak_effort_pct)):.0f}% of limit")
    return code


def _write(path: str, text: str) -> None:
    try:
        atomic_write_text(path, text)
    except OSError as exc:
        raise ArgumentProblem(f"cannot write {path}: {exc.strerror or exc}") from None


# ------------------------------------------------------------------ printing
def _print_header(out: Output, loaded: LoadedProgram, plan: Plan) -> None:
    out.line(f"program  {loaded.name}", "bold")
    out.line(f"robot    {loaded.robot.name} ({loaded.robot_source})")
    out.line(f"points   {loaded.points_source}")
    out.line(f"workcell {workcell_text(loaded)}")
    out.line(f"plan     {plan.statements} statements, {plan.motions} motions, "
             f"planned cycle time {plan.duration:.3f} s")


def _print_events(out: Output, plan: Plan, result: SimulationResult, loaded: LoadedProgram, frames: str) -> None:
    entries: list[tuple[float, int, int, object]] = []
    entries += [(e.time, e.line, 0, e) for e in plan.log]
    entries += [(d.time, d.line, 1, d) for d in plan.displays]
    scene = _scene(loaded) if frames != "none" and plan.displays else None
    for t, line, kind, item in sorted(entries, key=lambda e: (e[0], e[1], e[2])):
        if kind == 0:
            out.line(f"PRINT    t = {t:8.3f} s  line {line}: {item.text}")  # type: ignore[attr-defined]
            continue
        k = int(min(result.t.size - 1, max(0, round(t / result.dt))))
        deviation = float(np.linalg.norm(result.x[k, :3] - result.x_d[k, :3]) * 1000.0)
        position = item.position  # type: ignore[attr-defined]
        out.line(f"DISPLAY  t = {t:8.3f} s  line {line}: {item.motions} motion(s) so far, "  # type: ignore[attr-defined]
                 f"tool at {position.describe()}, deviation {deviation:.3f} mm")
        if scene is not None:
            out.line(_frame(scene, result, k, frames))


def _scene(loaded: LoadedProgram) -> object:
    from scara_tui.graphics import Scene

    return Scene(loaded.robot, loaded.workcell)


def _frame(scene: object, result: SimulationResult, k: int, mode: str) -> str:
    from scara_tui.graphics import Camera, render_frame

    scene.set_configuration(result.q[k])  # type: ignore[attr-defined]
    scene.set_trace(desired=result.x_d[:k + 1, :3], actual=result.x[:k + 1, :3])  # type: ignore[attr-defined]
    return render_frame(scene, Camera(), 72, 20, mode=mode).text()  # type: ignore[arg-type]


def _print_summary(out: Output, ev: Evaluation) -> None:
    out.line("results", "bold")
    out.line(f"  cycle time       {ev.cycle_time:.3f} s")
    out.line(f"  path deviation   max {ev.path_deviation_max_mm:.3f} mm, rms {ev.path_deviation_rms_mm:.3f} mm")
    errors = "  ".join(f"{JOINT_NAMES[j]} {ev.position_error_max[j] * JOINT_SCALE[j]:.3f}{JOINT_SUFFIXES[j]}"
                       for j in range(4))
    out.line(f"  joint error max  {errors}")
    efforts = "  ".join(f"{JOINT_NAMES[j]} {ev.peak_effort_pct[j]:.0f}%" for j in range(4))
    out.line(f"  peak effort      {efforts} of limit")


@dataclass(frozen=True)
class RunWarning:
    """A warning of the run: from the program or from the simulation."""

    source: str
    message: str
    line: int | None
    time: float | None

    def to_dict(self) -> dict[str, object]:
        return {"source": self.source, "line": self.line, "time_s": self.time, "message": self.message}


def _warnings(plan: Plan, ev: Evaluation) -> list[RunWarning]:
    found = [RunWarning("program", w.message, w.line, None) for w in plan.warnings]
    lines = plan.segment_lines()
    for event in ev.violations:
        line = lines[event.segment] if 0 <= event.segment < len(lines) else None
        found.append(RunWarning("simulation", event.message, line, event.time))
    return found


def _print_warnings(out: Output, warnings: list[RunWarning], quiet: bool) -> None:
    if not warnings:
        if not quiet:
            out.line("warnings none")
        return
    out.line(f"warnings {len(warnings)}", "bold", "yellow")
    for w in warnings:
        where = f"line {w.line}: " if w.line else ""
        out.line(f"  {where}{w.message}", "yellow")


def _gates(args: argparse.Namespace, ev: Evaluation) -> list[Gate]:
    gates = []
    if args.max_path_dev is not None:
        gates.append(Gate("path deviation", "--max-path-dev", args.max_path_dev, ev.path_deviation_max_mm, "mm"))
    if args.max_joint_error is not None:
        scaled = ev.position_error_max * JOINT_SCALE
        worst = int(np.argmax(scaled))
        unit = JOINT_UNITS[worst]
        gates.append(Gate(f"joint error ({JOINT_NAMES[worst]})", "--max-joint-error", args.max_joint_error,
                          float(scaled[worst]), unit))
    if args.max_cycle_time is not None:
        gates.append(Gate("cycle time", "--max-cycle-time", args.max_cycle_time, ev.cycle_time, "s"))
    if args.max_torque_pct is not None:
        worst = int(np.argmax(ev.peak_effort_pct))
        gates.append(Gate(f"peak effort ({JOINT_NAMES[worst]})", "--max-torque-pct", args.max_torque_pct,
                          float(ev.peak_effort_pct[worst]), "%"))
    return gates


def _print_gates(out: Output, gates: list[Gate], quiet: bool) -> None:
    if not gates:
        return
    shown = [g for g in gates if not quiet or not g.passed]
    if not shown:
        return
    out.line("gates", "bold")
    for g in shown:
        verdict = out.style("pass", "green") if g.passed else out.style("FAIL", "red", "bold")
        out.line(f"  {g.name:<22} {g.value:10.3f} {g.unit:<3} <= {g.limit:g} {g.unit}  {verdict}")


# -------------------------------------------------------------------- report
def _point_dict(p: Point) -> dict[str, object]:
    return {"x_mm": p.x, "y_mm": p.y, "z_mm": p.z, "roll_deg": p.roll, "hand": p.hand}


def run_report(loaded: LoadedProgram, plan: Plan, ev: Evaluation, warnings: list[RunWarning],
               gates: list[Gate], exit_code: int) -> dict[str, object]:
    """The ``--report`` document (schema ``scara-tui/run-report/1``, see docs/headless.md)."""
    segments = []
    if plan.trajectory is not None:
        segments = [{"start_s": s.start, "end_s": s.end, "kind": s.kind,
                     "line": s.label if isinstance(s.label, int) else None} for s in plan.trajectory.segments]
    return {
        "schema": SCHEMA,
        "scara_tui_version": __version__,
        "program": {"file": loaded.name, "robot": loaded.robot.name, "robot_file": loaded.robot_source,
                    "points_file": loaded.points_source},
        "plan": {
            "statements": plan.statements,
            "motions": plan.motions,
            "cycle_time_s": plan.duration,
            "start_payload_kg": plan.robot.payload.mass,
            "segments": segments,
            "payload_changes": [{"time_s": c.time, "line": c.line, "mass_kg": c.mass, "izz_kgm2": c.izz}
                                for c in plan.payload_changes],
            "displays": [{"time_s": d.time, "line": d.line, "motions": d.motions,
                          "position": _point_dict(d.position)} for d in plan.displays],
            "log": [{"time_s": e.time, "line": e.line, "text": e.text} for e in plan.log],
        },
        "evaluation": ev.to_dict(),
        "warnings": [w.to_dict() for w in warnings],
        "gates": [g.to_dict() for g in gates],
        "passed": exit_code == exitcodes.OK,
        "exit_code": exit_code,
    }

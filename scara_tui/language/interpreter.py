"""The interpreter: one engine for program files, the TUI's command line and headless runs.

An :class:`Interpreter` holds a robot, the taught points, the program's variables and motion
settings and the robot's current joints. :meth:`Interpreter.execute_program` compiles a whole
program to a :class:`Plan` — a trajectory built with the engine's planners, whose segments are
labelled with source line numbers, plus the payload schedule, DISPLAY markers and PRINT log —
and :func:`simulate_plan` runs a plan through the engine's dynamic simulation.
:meth:`Interpreter.execute_line` does the same for one line typed at a command prompt,
continuing from the robot's current state (a REPL: points, variables and settings persist).

Every error a program can cause is a :class:`~scara_tui.language.diagnostics.ProgramError`
whose diagnostics name the file, the statement's line and column and what to do. A failed
``execute_*`` leaves the interpreter's state as it was.
"""

from __future__ import annotations

import copy
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from scara_tui.core.errors import ScaraError
from scara_tui.engine.errors import PlanningError, UnreachableError
from scara_tui.engine.robot import Robot
from scara_tui.engine.trajectory import Trajectory, concatenate, dwell, joint_move, linear_path
from scara_tui.language import ast
from scara_tui.language.diagnostics import Diagnostic, ProgramError, closest
from scara_tui.language.expressions import EvaluationError, Value, describe_value, integer, number, point
from scara_tui.language.limits import OPTION_OF, Limits
from scara_tui.language.parser import parse
from scara_tui.language.points import DEFAULT_POINTS_FILE, Point, format_number, load_points

#: Default motion settings (a program starts with these).
DEFAULT_SPEED_PCT = 50.0
DEFAULT_ACCEL_PCT = 50.0
DEFAULT_SPEEDS_MM_S = 250.0
DEFAULT_ACCELS_MM_S2 = 1000.0
#: Sanity bounds of SPEEDS / ACCELS (the planners check the joints' own limits).
MAX_SPEEDS_MM_S = 5000.0
MAX_ACCELS_MM_S2 = 100_000.0
MAX_PAYLOAD_KG = 1000.0
#: Coordinates beyond these are refused before any kinematics (mm, degrees).
MAX_COORDINATE_MM = 100_000.0
MAX_ROLL_DEG = 100_000.0

_REASON_HINTS = {
    "outer_reach": "move the point closer to the base axis",
    "inner_dead_zone": "move the point away from the base axis",
    "stroke": "change the point's z",
    "joint_limit": "try the other hand (/L or /R) or another roll",
}


@dataclass(frozen=True)
class DisplayMarker:
    """A DISPLAY statement: where the animation of the motion so far should be shown.

    Attributes
    ----------
    time : float
        Planned time (s) at which DISPLAY was reached.
    line : int
        Its source line.
    motions : int
        Motions planned before it.
    position : Point
        Where the tool is at ``time`` (mm, degrees, hand).
    """

    time: float
    line: int
    motions: int
    position: Point


@dataclass(frozen=True)
class MotionTarget:
    """Where a motion statement sends the tool: a MOVE via point, a GO, JUMP or HOME target.

    Attributes
    ----------
    line : int
        The statement's source line.
    name : str or None
        The point's name when the target was written as one (``GO P1``), else None.
    position : Point
        The target (mm, degrees, hand).
    """

    line: int
    name: str | None
    position: Point


@dataclass(frozen=True)
class LogEntry:
    """A PRINT: its planned time (s), source line and text."""

    time: float
    line: int
    text: str


@dataclass(frozen=True)
class PayloadChange:
    """A PAYLOAD statement: from ``time`` (s) the tool carries ``mass`` kg, ``izz`` kg·m²."""

    time: float
    line: int
    mass: float
    izz: float


@dataclass(frozen=True, eq=False)
class Plan:
    """A compiled program (or command line), ready to simulate.

    Attributes
    ----------
    file : str
        The program's name as given.
    source : str
        The program's text.
    trajectory : Trajectory or None
        The whole motion (None when the program moves nothing); each segment's ``label`` is
        the source line of the statement that planned it.
    robot : Robot
        The robot with the payload it carries at t = 0.
    q_start, q_end : ndarray (4,)
        Joints at the start and at the end (SI).
    payload_changes : tuple of PayloadChange
        Every PAYLOAD after t = 0 (one at t = 0 is folded into ``robot``).
    displays : tuple of DisplayMarker
    log : tuple of LogEntry
    warnings : tuple of Diagnostic
    statements : int
        Statements executed (loop iterations counted).
    motions : int
        Motions planned (each MOVE via point, GO, JUMP, HOME).
    targets : tuple of MotionTarget
        The target of every motion, in program order.
    """

    file: str
    source: str
    trajectory: Trajectory | None
    robot: Robot
    q_start: NDArray[np.float64]
    q_end: NDArray[np.float64]
    payload_changes: tuple[PayloadChange, ...]
    displays: tuple[DisplayMarker, ...]
    log: tuple[LogEntry, ...]
    warnings: tuple[Diagnostic, ...]
    statements: int
    motions: int
    targets: tuple[MotionTarget, ...] = ()

    @property
    def duration(self) -> float:
        """Planned cycle time (s)."""
        return 0.0 if self.trajectory is None else float(self.trajectory.duration)

    @property
    def payload_schedule(self) -> tuple[tuple[float, float, float], ...]:
        """(t s, mass kg, izz kg·m²) for :func:`scara_tui.engine.simulate`."""
        return tuple((c.time, c.mass, c.izz) for c in self.payload_changes)

    def line_at(self, time: float) -> int | None:
        """The source line whose motion is under way at ``time`` (s), or None."""
        if self.trajectory is None:
            return None
        for seg in self.trajectory.segments:
            if seg.start <= time <= seg.end and isinstance(seg.label, int):
                return seg.label
        return None

    def segment_lines(self) -> tuple[int | None, ...]:
        """Source line of each trajectory segment (index = ``SimulationResult.segment``)."""
        if self.trajectory is None:
            return ()
        return tuple(s.label if isinstance(s.label, int) else None for s in self.trajectory.segments)


@dataclass
class _State:
    """Everything a program changes; copied so a failed run changes nothing."""

    q: NDArray[np.float64]
    values: dict[str, tuple[str, Value]] = field(default_factory=dict)   # KEY -> (name, value)
    file_points: set[str] = field(default_factory=set)                   # keys from points files
    points_source: str | None = None
    points_error: str | None = None
    speed_pct: float = DEFAULT_SPEED_PCT
    accel_pct: float = DEFAULT_ACCEL_PCT
    speeds_mm_s: float = DEFAULT_SPEEDS_MM_S
    accels_mm_s2: float = DEFAULT_ACCELS_MM_S2
    limz_mm: float | None = None
    cp: bool = False
    payload: tuple[float, float] = (0.0, 0.0)
    pallets: dict[int, tuple[Point, Point, Point, int, int]] = field(default_factory=dict)


class Interpreter:
    """Compiles robot programs and command lines into motion plans.

    Parameters
    ----------
    robot : Robot
        The robot (its payload is the payload at the start of a program).
    folder : path-like, optional
        The workspace / program folder: POINTS files are resolved in it, never outside it,
        and its ``points.yaml`` (if any) is loaded at the start of every program.
    points : mapping of str to Point, optional
        Points to use instead of the folder's ``points.yaml`` (e.g. ``--points FILE``).
    points_source : str, optional
        How to name where ``points`` came from in messages.
    q : array_like (4,), optional
        The robot's current joints (default: its home configuration).
    limits : Limits, optional
        Runaway bounds.
    """

    def __init__(self, robot: Robot, *, folder: str | os.PathLike[str] | None = None,
                 points: Mapping[str, Point] | None = None, points_source: str | None = None,
                 q: Sequence[float] | NDArray[np.float64] | None = None,
                 limits: Limits = Limits()) -> None:
        self.robot = robot
        self.folder = Path(folder).resolve() if folder is not None else None
        self.limits = limits
        self._given_points = dict(points) if points is not None else None
        self._given_source = points_source
        start_q = robot.home() if q is None else np.asarray(q, dtype=float).copy()
        self._state = self._fresh_state(start_q)

    # ------------------------------------------------------------------ state
    @property
    def q(self) -> NDArray[np.float64]:
        """The robot's current joints (SI), shape (4,)."""
        return self._state.q.copy()

    @q.setter
    def q(self, value: Sequence[float] | NDArray[np.float64]) -> None:
        self._state.q = np.asarray(value, dtype=float).copy()

    @property
    def points(self) -> dict[str, Point]:
        """Every point currently defined (from points files and assignments), by name."""
        return {name: v for name, v in self._state.values.values() if isinstance(v, Point)}

    @property
    def variables(self) -> dict[str, float]:
        """Every numeric variable, by name."""
        return {name: v for name, v in self._state.values.values() if not isinstance(v, Point)}

    @property
    def settings(self) -> dict[str, object]:
        """The motion settings in the language's units (for a status line)."""
        s = self._state
        return {"SPEED": s.speed_pct, "ACCEL": s.accel_pct, "SPEEDS": s.speeds_mm_s,
                "ACCELS": s.accels_mm_s2, "LIMZ": self._limz(s), "CP": s.cp,
                "PAYLOAD": s.payload}

    def reset(self, q: Sequence[float] | NDArray[np.float64] | None = None) -> None:
        """Forget variables and settings; reload the points; keep (or set) the joints."""
        self._state = self._fresh_state(self._state.q if q is None else np.asarray(q, dtype=float))

    def _fresh_state(self, q: NDArray[np.float64]) -> _State:
        state = _State(q=np.asarray(q, dtype=float).copy(),
                       payload=(self.robot.payload.mass, self.robot.payload.izz))
        if self._given_points is not None:
            self._define_points(state, self._given_points, self._given_source or "points")
        elif self.folder is not None and (self.folder / DEFAULT_POINTS_FILE).exists():
            try:
                loaded = load_points(self.folder / DEFAULT_POINTS_FILE)
            except ScaraError as exc:
                # Reported at the first statement that needs a point (see _undefined).
                state.points_source = DEFAULT_POINTS_FILE
                state.points_error = str(exc)
            else:
                self._define_points(state, loaded, DEFAULT_POINTS_FILE)
        return state

    @staticmethod
    def _define_points(state: _State, points: Mapping[str, Point], source: str) -> None:
        for name, p in points.items():
            state.values[name.upper()] = (name, p)
            state.file_points.add(name.upper())
        state.points_source = source

    def _limz(self, state: _State) -> float:
        top = self.robot.z_range[1] * 1000.0
        return top if state.limz_mm is None else state.limz_mm

    # -------------------------------------------------------------- execute
    def execute_program(self, text: str, file: str = "<program>") -> Plan:
        """Compile a whole program, starting from the current joints with fresh settings.

        Variables and settings start at their defaults and the points are reloaded; after a
        successful run the interpreter's state is the program's final state (joints,
        points, variables, settings), so command lines can continue from it.

        Raises
        ------
        ProgramError
            Every syntax error of the file, or the first planning/run-time error.
        """
        program = parse(text, file)
        state = self._fresh_state(self._state.q)
        plan, state = self._compile(program, state)
        self._state = state
        return plan

    def execute_line(self, text: str, file: str = "<command>") -> Plan:
        """Compile one command line from the current state, keeping points and settings.

        Raises
        ------
        ProgramError
            As :meth:`execute_program`; the state is unchanged on error.
        """
        program = parse(text, file)
        state = copy.deepcopy(self._state)
        plan, state = self._compile(program, state)
        self._state = state
        return plan

    def check_program(self, text: str, file: str = "<program>") -> Plan:
        """Parse and plan a program without changing the interpreter's state."""
        program = parse(text, file)
        plan, _ = self._compile(program, self._fresh_state(self._state.q))
        return plan

    def _compile(self, program: ast.Program, state: _State) -> tuple[Plan, _State]:
        run = _Compilation(self, program, state)
        try:
            with np.errstate(all="ignore"):
                run.block(program.statements)
                run.flush(None)
        except _Fail as failure:
            raise ProgramError([failure.diag], program.source) from None
        return run.plan(), run.state


class _Fail(Exception):
    def __init__(self, diag: Diagnostic) -> None:
        self.diag = diag


@dataclass
class _PendingPath:
    """Consecutive MOVEs collected under CP ON, planned as one blended path at the flush."""

    poses: list[NDArray[np.float64]]
    lines: list[int]
    hand: str
    first: ast.Statement
    last_point: Point


class _Compilation:
    """One execution of a program's statements into trajectory pieces."""

    def __init__(self, interpreter: Interpreter, program: ast.Program, state: _State) -> None:
        self.interp = interpreter
        self.robot = interpreter.robot
        self.limits = interpreter.limits
        self.program = program
        self.file = program.file
        self.state = state
        self.q_start = state.q.copy()
        self.start_payload = state.payload
        self.pieces: list[Trajectory] = []
        self.time = 0.0
        self.pending: _PendingPath | None = None
        self.pending_logs: list[int] = []
        self.log: list[LogEntry] = []
        self.displays: list[DisplayMarker] = []
        self.payloads: list[PayloadChange] = []
        self.warnings: list[Diagnostic] = []
        self.statements = 0
        self.motions = 0
        self.targets: list[MotionTarget] = []

    # ------------------------------------------------------------ results
    def plan(self) -> Plan:
        trajectory = None
        if self.pieces:
            trajectory = self.pieces[0] if len(self.pieces) == 1 else concatenate(self.pieces)
        mass, izz = self.start_payload
        start_robot = self.robot.with_payload(mass, izz)
        changes = tuple(self.payloads)
        if changes and changes[0].time <= 0.0:
            first_at_zero = [c for c in changes if c.time <= 0.0][-1]
            start_robot = self.robot.with_payload(first_at_zero.mass, first_at_zero.izz)
            changes = tuple(c for c in changes if c.time > 0.0)
        return Plan(self.file, self.program.source, trajectory, start_robot, self.q_start,
                    self.state.q.copy(), changes, tuple(self.displays), tuple(self.log),
                    tuple(self.warnings), self.statements, self.motions, tuple(self.targets))

    # ---------------------------------------------------------- utilities
    def fail(self, node: ast.Node, message: str, hint: str | None = None, length: int = 1) -> _Fail:
        return _Fail(Diagnostic(self.file, node.line, node.column, message, hint, length=length))

    def hand(self) -> str:
        return self.robot.hand_of(self.state.q)

    def here(self, node: ast.Here | None = None) -> Point:
        if self.pending is not None:
            return self.pending.last_point
        pose = self.robot.fk(self.state.q)
        q = self.state.q
        pose[3] = q[0] + q[1] - q[3]
        return Point.from_pose_si(pose, self.hand())  # type: ignore[arg-type]

    # Environment protocol of expressions.evaluate
    def lookup(self, node: ast.Name) -> Value:
        entry = self.state.values.get(node.key)
        if entry is None:
            raise self._undefined(node)
        return entry[1]

    def pallet_point(self, node: ast.Call, number_: int, column: int, row: int | None) -> Point:
        pallet = self.state.pallets.get(number_)
        if pallet is None:
            raise EvaluationError(node, f"pallet {number_} is not defined",
                                  f"define it first with PALLET {number_}, first, row_end, column_end, columns, rows")
        first, row_end, column_end, columns, rows = pallet
        if row is None:
            if column > columns * rows:
                raise EvaluationError(node, f"pallet {number_} has {columns * rows} places "
                                            f"({columns} x {rows}); place {column} does not exist")
            col_index, row_index = (column - 1) % columns, (column - 1) // columns
        else:
            if column > columns or row > rows:
                raise EvaluationError(node, f"pallet {number_} has {columns} columns and {rows} rows; "
                                            f"column {column}, row {row} does not exist")
            col_index, row_index = column - 1, row - 1
        fa = col_index / (columns - 1) if columns > 1 else 0.0
        fb = row_index / (rows - 1) if rows > 1 else 0.0
        coords = [f + fa * (r - f) + fb * (c - f) for f, r, c in
                  zip(first.coordinates(), row_end.coordinates(), column_end.coordinates())]
        return Point(*coords, first.hand)

    def _undefined(self, node: ast.Name) -> EvaluationError:
        names = [name for name, _ in self.state.values.values()]
        guess = closest(node.name, names)
        source = self.state.points_source
        if self.state.points_error is not None:
            return EvaluationError(node, f"'{node.name}' is not defined: the points file could not be read: "
                                         f"{self.state.points_error}", "fix the points file")
        if guess:
            hint = f"did you mean {guess}?"
        elif source is None:
            where = self.interp.folder / DEFAULT_POINTS_FILE if self.interp.folder else DEFAULT_POINTS_FILE
            hint = f"no points file was loaded ({where} does not exist); define it with {node.name} = XY(x, y, z, u)"
        else:
            hint = f"it is not in {source}; teach it or define it with {node.name} = XY(x, y, z, u)"
        return EvaluationError(node, f"'{node.name}' is not defined", hint)

    def evaluating(self, fn: Callable[[], object]) -> object:
        try:
            return fn()
        except EvaluationError as exc:
            raise _Fail(Diagnostic(self.file, exc.node.line, exc.node.column, exc.message, exc.hint)) from None

    def num(self, expr: ast.Expr, what: str) -> float:
        return self.evaluating(lambda: number(expr, self, what))  # type: ignore[return-value]

    def pt(self, expr: ast.Expr, what: str) -> Point:
        value: Point = self.evaluating(lambda: point(expr, self, what))  # type: ignore[assignment]
        if max(abs(value.x), abs(value.y), abs(value.z)) > MAX_COORDINATE_MM or abs(value.roll) > MAX_ROLL_DEG:
            raise self.fail(expr, f"{what} {value.describe()} is far outside any robot's workspace",
                            f"coordinates are in mm (at most {format_number(MAX_COORDINATE_MM)}) and degrees")
        return value

    def count_statement(self, node: ast.Node) -> None:
        self.statements += 1
        if self.statements > self.limits.max_statements:
            raise self.fail(node, f"the program executes more than {self.limits.max_statements} statements "
                                  f"(a runaway loop?)",
                            f"raise the bound with {OPTION_OF['max_statements']} if this is intended")

    def count_motion(self, node: ast.Node, count: int = 1) -> None:
        self.motions += count
        if self.motions > self.limits.max_moves:
            raise self.fail(node, f"the program plans more than {self.limits.max_moves} motions",
                            f"raise the bound with {OPTION_OF['max_moves']} if this is intended")

    def add_target(self, st: ast.Statement, node: ast.Expr | None, target: Point) -> None:
        name = node.name if isinstance(node, ast.Name) else None
        self.targets.append(MotionTarget(st.line, name, target))

    def add_piece(self, node: ast.Node, piece: Trajectory) -> None:
        self.pieces.append(piece)
        self.time += float(piece.duration)
        self.state.q = piece.end_q()
        if self.time > self.limits.max_motion_time:
            raise self.fail(node, f"the program plans more than {format_number(self.limits.max_motion_time)} s "
                                  f"of motion ({self.time:.1f} s by this statement)",
                            f"raise the bound with {OPTION_OF['max_motion_time']} if this is intended")

    def planning(self, node: ast.Statement, what: str, fn: Callable[[], Trajectory]) -> Trajectory:
        try:
            return fn()
        except UnreachableError as exc:
            raise self.fail(node, f"{what}: {exc}", _REASON_HINTS.get(exc.reason), length=len(what.split()[0]))
        except PlanningError as exc:
            raise self.fail(node, f"{what}: {exc}", _planning_hint(str(exc), what.startswith("MOVE")),
                            length=len(what.split()[0]))

    def ik(self, node: ast.Statement, what: str, target: Point, hand: str) -> NDArray[np.float64]:
        try:
            return self.robot.ik(target.pose_si(), hand, q_ref=self.state.q)  # type: ignore[arg-type]
        except UnreachableError as exc:
            hint = _REASON_HINTS.get(exc.reason)
            raise self.fail(node, f"{what}: {target.describe()} cannot be reached: {exc}", hint,
                            length=len(what.split()[0])) from None

    # ---------------------------------------------------------- execution
    def block(self, statements: Sequence[ast.Statement]) -> None:
        for st in statements:
            self.count_statement(st)
            self.execute(st)

    def execute(self, st: ast.Statement) -> None:
        method = getattr(self, "do_" + type(st).__name__)
        method(st)

    def warn(self, node: ast.Node, message: str, hint: str | None = None, length: int = 1) -> None:
        if len(self.warnings) < 100 and not any(w.line == node.line and w.message == message for w in self.warnings):
            self.warnings.append(Diagnostic(self.file, node.line, node.column, message, hint, "warning", length))

    def do_Assign(self, st: ast.Assign) -> None:
        value = self.evaluating(lambda: _evaluate(st.value, self))
        if st.key in self.state.file_points:
            self.state.file_points.discard(st.key)
            taught = self.state.values[st.key][0]
            self.warn(st, f"{st.name} = ... replaces the taught point {taught} from {self.state.points_source}",
                      "give the computed point another name", length=len(st.name))
        self.state.values[st.key] = (st.name, value)  # type: ignore[assignment]

    def do_Move(self, st: ast.Move) -> None:
        targets = [self.pt(t, "a MOVE target") for t in st.targets]
        self.count_motion(st, len(targets))
        hand = self.pending.hand if self.pending is not None else self.hand()
        for node, target in zip(st.targets, targets):
            if target.hand is not None and target.hand != hand:
                raise self.fail(node, f"MOVE cannot change the arm from the {hand} hand to the {target.hand} "
                                      f"hand on a straight line",
                                "use GO or JUMP to change hands, then MOVE")
            if not (self.robot.ik_mask(target.pose_si(), hand)[1] == 0):
                self.ik(st, "MOVE", target, hand)
        poses = [t.pose_si() for t in targets]
        if self.pending is None:
            start = self.robot.fk(self.state.q)
            self.pending = _PendingPath([start], [], hand, st, targets[-1])
        self.pending.poses.extend(poses)
        self.pending.lines.extend([st.line] * len(poses))
        self.pending.last_point = targets[-1].with_hand(hand)  # type: ignore[arg-type]
        for node, target in zip(st.targets, targets):
            self.add_target(st, node, target.with_hand(hand))  # type: ignore[arg-type]
        if not self.state.cp:
            self.flush(st)

    def flush(self, st: ast.Statement | None) -> None:
        """Plan the MOVEs collected so far (one blended path)."""
        pending = self.pending
        if pending is None:
            return
        self.pending = None
        s = self.state
        first_line = pending.first.line
        last_line = pending.lines[-1]
        what = "MOVE" if first_line == last_line else f"MOVE (the blended path of lines {first_line}-{last_line})"
        piece = self.planning(pending.first, what, lambda: linear_path(
            self.robot, np.array(pending.poses), hand=pending.hand, q_start=s.q,
            speed=s.speeds_mm_s / 1000.0, accel=s.accels_mm_s2 / 1000.0, label=list(pending.lines)))
        self.add_piece(pending.first, piece)
        for index in self.pending_logs:
            entry = self.log[index]
            self.log[index] = LogEntry(self.time, entry.line, entry.text)
        self.pending_logs.clear()

    def do_Go(self, st: ast.Go) -> None:
        self.flush(st)
        target = self.pt(st.target, "the GO target")
        self.count_motion(st)
        hand = target.hand or self.hand()
        q_goal = self.ik(st, "GO", target, hand)
        s = self.state
        self.add_target(st, st.target, target.with_hand(hand))  # type: ignore[arg-type]
        self.add_piece(st, self.planning(st, "GO", lambda: joint_move(
            self.robot, s.q, q_goal, speed_fraction=s.speed_pct / 100.0,
            accel_fraction=s.accel_pct / 100.0, label=st.line)))

    def do_Jump(self, st: ast.Jump) -> None:
        from scara_tui.engine.trajectory import jump_move  # lands with the trajectory package

        self.flush(st)
        target = self.pt(st.target, "the JUMP target")
        s = self.state
        limz = self.num(st.limz, "LIMZ") if st.limz is not None else self._limz_value()
        self.count_motion(st)
        hand = target.hand or self.hand()
        self.ik(st, "JUMP", target, hand)
        here = self.here()
        top = self.robot.z_range[1] * 1000.0
        if limz > top + 1e-6:
            raise self.fail(st.limz or st, f"LIMZ {format_number(limz)} mm is above the top of the quill's "
                                           f"stroke ({format_number(top)} mm)", f"use LIMZ {format_number(top)} or lower")
        highest = max(here.z, target.z)
        if limz < highest - 1e-6:
            which = "the start" if here.z >= target.z else "the target"
            raise self.fail(st.limz or st, f"LIMZ {format_number(limz)} mm is below {which} "
                                           f"(z = {format_number(highest)} mm); JUMP rises to LIMZ first",
                            f"raise LIMZ to at least {format_number(highest)} or use GO")
        self.add_target(st, st.target, target.with_hand(hand))  # type: ignore[arg-type]
        self.add_piece(st, self.planning(st, "JUMP", lambda: jump_move(
            self.robot, s.q, target.pose_si(), hand=hand, clearance_z=limz / 1000.0,
            speed_fraction=s.speed_pct / 100.0, accel_fraction=s.accel_pct / 100.0, label=st.line)))

    def _limz_value(self) -> float:
        return self.interp._limz(self.state)

    def do_Home(self, st: ast.Home) -> None:
        self.flush(st)
        self.count_motion(st)
        s = self.state
        home = self.robot.home()
        home_pose = self.robot.fk(home)
        home_pose[3] = home[0] + home[1] - home[3]
        self.add_target(st, None, Point.from_pose_si(home_pose, self.robot.hand_of(home)))
        self.add_piece(st, self.planning(st, "HOME", lambda: joint_move(
            self.robot, s.q, home, speed_fraction=s.speed_pct / 100.0,
            accel_fraction=s.accel_pct / 100.0, label=st.line)))

    def do_Setting(self, st: ast.Setting) -> None:
        value = self.num(st.value, st.setting)
        s = self.state
        if st.setting in ("SPEED", "ACCEL"):
            if not 0.0 < value <= 100.0:
                raise self.fail(st.value, f"{st.setting} is a percentage of the robot's limits: more than 0, "
                                          f"at most 100, got {format_number(value)}")
            if st.setting == "SPEED":
                s.speed_pct = value
            else:
                s.accel_pct = value
        elif st.setting in ("SPEEDS", "ACCELS"):
            bound = MAX_SPEEDS_MM_S if st.setting == "SPEEDS" else MAX_ACCELS_MM_S2
            unit = "mm/s" if st.setting == "SPEEDS" else "mm/s²"
            if not 0.0 < value <= bound:
                raise self.fail(st.value, f"{st.setting} must be more than 0 and at most {format_number(bound)} "
                                          f"{unit}, got {format_number(value)}")
            self.flush(st)
            if st.setting == "SPEEDS":
                s.speeds_mm_s = value
            else:
                s.accels_mm_s2 = value
        else:
            lo, hi = (v * 1000.0 for v in self.robot.z_range)
            if not lo - 1e-6 <= value <= hi + 1e-6:
                raise self.fail(st.value, f"LIMZ {format_number(value)} mm is outside the quill's stroke "
                                          f"({format_number(lo)} .. {format_number(hi)} mm)")
            s.limz_mm = value

    def do_Delay(self, st: ast.Delay) -> None:
        seconds = self.num(st.seconds, "DELAY")
        if seconds < 0:
            raise self.fail(st.seconds, f"DELAY needs a time of 0 s or more, got {format_number(seconds)}")
        if seconds > self.limits.max_motion_time:
            raise self.fail(st.seconds, f"DELAY {format_number(seconds)} s is longer than the "
                                        f"{format_number(self.limits.max_motion_time)} s a program may run",
                            f"raise the bound with {OPTION_OF['max_motion_time']} if this is intended")
        self.flush(st)
        if seconds > 0:
            self.add_piece(st, self.planning(st, "DELAY", lambda: dwell(
                self.state.q, seconds, robot=self.robot, label=st.line)))

    def do_Print(self, st: ast.Print) -> None:
        parts = []
        for item in st.items:
            if isinstance(item, ast.Text):
                parts.append(item.value)
            else:
                parts.append(describe_value(self.evaluating(lambda: _evaluate(item, self))))  # type: ignore[arg-type]
        if self.pending is not None:
            self.pending_logs.append(len(self.log))
        self.log.append(LogEntry(self.time, st.line, "".join(parts)))

    def do_Display(self, st: ast.Display) -> None:
        self.flush(st)
        if not self.pieces:
            self.warn(st, "DISPLAY before any motion has nothing to show", length=7)
        self.displays.append(DisplayMarker(self.time, st.line, self.motions, self.here()))

    def do_Payload(self, st: ast.Payload) -> None:
        mass = self.num(st.mass, "the payload mass")
        izz = self.num(st.izz, "the payload inertia") if st.izz is not None else 0.0
        if not 0.0 <= mass <= MAX_PAYLOAD_KG:
            raise self.fail(st.mass, f"the payload mass must be from 0 to {format_number(MAX_PAYLOAD_KG)} kg, "
                                     f"got {format_number(mass)}")
        if not 0.0 <= izz <= 100.0:
            raise self.fail(st.izz or st, f"the payload inertia must be from 0 to 100 kg·m², got {format_number(izz)}")
        self.flush(st)
        self.state.payload = (mass, izz)
        self.payloads.append(PayloadChange(self.time, st.line, mass, izz))

    def do_ContinuousPath(self, st: ast.ContinuousPath) -> None:
        if not st.on:
            self.flush(st)
        self.state.cp = st.on

    def do_PointsFile(self, st: ast.PointsFile) -> None:
        folder = self.interp.folder
        if folder is None:
            raise self.fail(st, "POINTS needs a program folder; this program has none",
                            "run the program from a file in its workspace")
        relative = Path(st.path)
        if not st.path or relative.is_absolute() or ".." in relative.parts:
            raise self.fail(st, f"POINTS \"{st.path}\": name a file inside the program's folder "
                                f"(no absolute path, no '..')")
        path = (folder / relative).resolve()
        if path != folder and folder not in path.parents:
            raise self.fail(st, f"POINTS \"{st.path}\" leads outside the program's folder")
        try:
            loaded = load_points(path)
        except ScaraError as exc:
            hint = "check the file name (it is relative to the program's folder)" if not path.exists() else None
            raise self.fail(st, f"POINTS: {exc}", hint, length=6) from None
        for key in self.state.file_points:
            self.state.values.pop(key, None)
        self.state.file_points = set()
        self.state.points_error = None
        self.interp._define_points(self.state, loaded, st.path)

    def do_PalletDef(self, st: ast.PalletDef) -> None:
        n = self.evaluating(lambda: integer(st.number, self, "the pallet number", 1, 16))
        first = self.pt(st.first, "the pallet's first place")
        row_end = self.pt(st.row_end, "the end of the pallet's first row")
        column_end = self.pt(st.column_end, "the end of the pallet's first column")
        columns = self.evaluating(lambda: integer(st.columns, self, "the number of columns", 1, 1000))
        rows = self.evaluating(lambda: integer(st.rows, self, "the number of rows", 1, 1000))
        self.state.pallets[n] = (first, row_end, column_end, columns, rows)  # type: ignore[index]

    def do_For(self, st: ast.For) -> None:
        start = self.num(st.start, "the loop's start")
        stop = self.num(st.stop, "the loop's end")
        step = self.num(st.step, "STEP") if st.step is not None else 1.0
        if step == 0:
            raise self.fail(st.step or st, "STEP 0 would loop forever", "use a positive or negative STEP")
        span = (stop - start) / step   # may overflow to ±inf (never NaN: both are finite)
        remaining = self.limits.max_statements - self.statements
        if span < -1e-9:
            iterations = 0
        elif span >= remaining:   # more than allowed, and maybe too many to count exactly
            raise self.fail(st, f"FOR {st.var} runs {_loop_count(span)} times: more than the "
                                f"{self.limits.max_statements} statements a program may execute",
                            f"raise the bound with {OPTION_OF['max_statements']} if this is intended", length=3)
        else:
            iterations = math.floor(span + 1e-9) + 1
        if iterations * (len(st.body) + 1) > remaining:
            raise self.fail(st, f"FOR {st.var} runs {iterations} times: more than the "
                                f"{self.limits.max_statements} statements a program may execute",
                            f"raise the bound with {OPTION_OF['max_statements']} if this is intended", length=3)
        for k in range(iterations):
            self.state.values[st.key] = (st.var, start + k * step)
            self.block(st.body)
            self.count_statement(st)
        self.state.values[st.key] = (st.var, start + iterations * step)


def _loop_count(span: float) -> str:
    """How many times a loop spanning ``span`` steps runs, as a message says it."""
    if not math.isfinite(span):
        return "too many"
    if span < 1e12:
        return str(math.floor(span + 1e-9) + 1)
    return f"about {span:.3g}"


def _evaluate(expr: ast.Expr, env: _Compilation) -> Value:
    from scara_tui.language.expressions import evaluate

    return evaluate(expr, env)


def _planning_hint(message: str, linear: bool = False) -> str | None:
    low = message.lower()
    if "singular" in low:
        return ("the arm is singular stretched out at the edge of the workspace; keep straight lines "
                "away from the edge, or use GO")
    if "unreachable" in low or "dead zone" in low or "reach" in low:
        return ("the straight line leaves the workspace (the dead zone around the base or beyond the "
                "reach); add a via point around it, or use GO or JUMP")
    if "hand" in low:
        return "use GO or JUMP to change hands, then MOVE"
    if "acceleration" in low:
        if "from the tool's speed" in low:
            return "lower SPEEDS (mm/s): at this speed the arm's turning alone needs too much acceleration"
        return "lower ACCELS (mm/s²) for straight lines, ACCEL (%) for GO and JUMP"
    if "speed" in low or "velocity" in low:
        return "lower SPEEDS (mm/s) for straight lines, SPEED (%) for GO and JUMP"
    if "outside its limits" in low and linear:
        where = " (it passes too close to the base)" if "joint 2" in low else ""
        return (f"the straight line needs a joint beyond its limit on the way{where}; "
                "add a via point around it, or use GO or JUMP")
    if "limit" in low:
        return "move the point or try the other hand (/L or /R)"
    return None

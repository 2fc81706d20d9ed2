"""The syntax tree of a robot program: immutable nodes that know their line and column.

Expressions evaluate to a number or a point (see :mod:`scara_tui.language.expressions`);
statements are executed by :mod:`scara_tui.language.compiler`. Names are kept as written
(``name``) and compared by their upper-case ``key``.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Node:
    """Where a node starts in the source (1-based)."""

    line: int
    column: int


# ------------------------------------------------------------------ expressions
@dataclass(frozen=True)
class Expr(Node):
    """Base class of expressions."""


@dataclass(frozen=True)
class Number(Expr):
    value: float


@dataclass(frozen=True)
class Text(Expr):
    """A double-quoted string (only PRINT and POINTS take one)."""

    value: str


@dataclass(frozen=True)
class Name(Expr):
    """A variable or a point, looked up when evaluated."""

    name: str

    @property
    def key(self) -> str:
        return self.name.upper()


@dataclass(frozen=True)
class Here(Expr):
    """The robot's current position (a point with the current hand)."""


@dataclass(frozen=True)
class Unary(Expr):
    op: str          # "-" or "+"
    operand: Expr


@dataclass(frozen=True)
class Binary(Expr):
    op: str          # "+", "-", "*", "/", "MOD", "^"
    left: Expr
    right: Expr


@dataclass(frozen=True)
class Call(Expr):
    """A function call such as ``XY(300, 0, 200, 0)``, ``Z(20)``, ``SQRT(2)``."""

    function: str    # upper case
    args: tuple[Expr, ...]


@dataclass(frozen=True)
class WithHand(Expr):
    """``point /L`` or ``point /R``."""

    operand: Expr
    hand: str        # "left" | "right"


@dataclass(frozen=True)
class SetCoordinate(Expr):
    """``point :Z(100)``: the point with one coordinate replaced."""

    operand: Expr
    axis: str        # "X" | "Y" | "Z" | "U"
    value: Expr


# ------------------------------------------------------------------- statements
@dataclass(frozen=True)
class Statement(Node):
    """Base class of statements."""


@dataclass(frozen=True)
class Assign(Statement):
    """``name = expression`` (a number or a point)."""

    name: str
    value: Expr

    @property
    def key(self) -> str:
        return self.name.upper()


@dataclass(frozen=True)
class Move(Statement):
    """``MOVE p1 [, p2 ...]``: a straight-line path through the points."""

    targets: tuple[Expr, ...]


@dataclass(frozen=True)
class Go(Statement):
    """``GO p``: joint-interpolated point-to-point motion."""

    target: Expr


@dataclass(frozen=True)
class Auto(Node):
    """``AUTO`` where a LIMZ height is expected: the planner chooses the lowest one that clears."""


@dataclass(frozen=True)
class Jump(Statement):
    """``JUMP p [LIMZ z | LIMZ AUTO]``: up to the clearance height, across, down."""

    target: Expr
    limz: Expr | Auto | None


@dataclass(frozen=True)
class Home(Statement):
    """``HOME``: joint-interpolated motion to the robot's home configuration."""


@dataclass(frozen=True)
class Setting(Statement):
    """``SPEED``, ``ACCEL`` (percent), ``SPEEDS`` (mm/s), ``ACCELS`` (mm/s²), ``LIMZ`` (mm or AUTO)."""

    setting: str
    value: Expr | Auto


@dataclass(frozen=True)
class Delay(Statement):
    seconds: Expr


@dataclass(frozen=True)
class Print(Statement):
    items: tuple[Expr, ...]


@dataclass(frozen=True)
class Display(Statement):
    """Show the animation of the motion so far (a marker in the run)."""


@dataclass(frozen=True)
class Payload(Statement):
    """``PAYLOAD mass_kg [, izz_kgm2]``."""

    mass: Expr
    izz: Expr | None


@dataclass(frozen=True)
class ContinuousPath(Statement):
    """``CP ON`` / ``CP OFF``."""

    on: bool


@dataclass(frozen=True)
class PointsFile(Statement):
    """``POINTS "file.yaml"``."""

    path: str


@dataclass(frozen=True)
class PalletDef(Statement):
    """``PALLET n, first, row_end, column_end, columns, rows``."""

    number: Expr
    first: Expr
    row_end: Expr
    column_end: Expr
    columns: Expr
    rows: Expr


@dataclass(frozen=True)
class For(Statement):
    """``FOR var = start TO stop [STEP step]`` ... ``NEXT [var]``."""

    var: str
    start: Expr
    stop: Expr
    step: Expr | None
    body: tuple[Statement, ...]

    @property
    def key(self) -> str:
        return self.var.upper()


@dataclass(frozen=True)
class Program:
    """A parsed program: its statements and the file it came from."""

    file: str
    statements: tuple[Statement, ...]
    source: str = ""


def iter_statements(statements: tuple[Statement, ...]):
    """Every statement, depth first (loop bodies included)."""
    for st in statements:
        yield st
        if isinstance(st, For):
            yield from iter_statements(st.body)

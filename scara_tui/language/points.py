"""Taught points and the points file (YAML) shared by programs and the teaching screen.

A point is a tool pose in world coordinates as people write it — x, y, z in millimetres,
the tool roll in degrees — and, optionally, the hand (elbow) the arm reaches it with.

The points file (``points.yaml`` in a workspace by default)::

    # scara-tui points: x, y, z in mm, roll in degrees, hand right|left
    format: scara-points/1
    points:
      P1: {x: 350.0, y: 0.0, z: 200.0, roll: 0.0, hand: right}
      pick: {x: 300.0, y: -150.0, z: 150.0, roll: 90.0, hand: right, note: feeder}

One point per line, in the order they were taught, numbers rounded to 0.001, so a diff shows
exactly the points that changed. ``hand`` may be omitted (the arm keeps its current hand);
``note`` is an optional free text. Point names follow the language's name rules (a letter
then letters, digits or ``_``), are unique regardless of case and cannot be keywords.
Coordinates are bounded as the language bounds every point: x, y and z within
±:data:`MAX_COORDINATE_MM` mm, the roll within ±:data:`MAX_ROLL_DEG` degrees.
"""

from __future__ import annotations

import hashlib
import math
import os
import re
import threading
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
import yaml
from numpy.typing import ArrayLike, NDArray

from scara_tui.core.errors import RobotFileError
from scara_tui.core.fileio import UnreadableFile, atomic_write_text, read_bounded
from scara_tui.core.yaml_files import Fields, load_yaml_text
from scara_tui.language.tokens import RESERVED

Hand = Literal["right", "left"]
FORMAT = "scara-points/1"
DEFAULT_POINTS_FILE = "points.yaml"
#: Largest points file read (bytes): some 30 000 points, far more than anyone teaches.
MAX_POINTS_BYTES = 2_000_000
#: Coordinates beyond these are refused (mm, degrees): in a points file, and by the language
#: for any point a program computes, before any kinematics.
MAX_COORDINATE_MM = 100_000.0
MAX_ROLL_DEG = 100_000.0

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_HEADER = "# scara-tui points: x, y, z in mm, roll in degrees, hand right|left\n"


@dataclass(frozen=True)
class Point:
    """A pose as people write it.

    Attributes
    ----------
    x, y, z : float
        Tool centre point in world coordinates (mm).
    roll : float
        Tool angle about the vertical (degrees), ``θ1 + θ2 − θ4``.
    hand : {"right", "left"} or None
        The elbow the arm reaches the point with; None keeps the arm's current hand.
    note : str
        Free text kept in the points file (not used by motion).
    """

    x: float
    y: float
    z: float
    roll: float = 0.0
    hand: Hand | None = None
    note: str = ""

    def pose_si(self) -> NDArray[np.float64]:
        """The pose (x, y, z, roll) in (m, m, m, rad), shape (4,)."""
        return np.array([self.x / 1000.0, self.y / 1000.0, self.z / 1000.0, math.radians(self.roll)])

    @classmethod
    def from_pose_si(cls, pose: ArrayLike, hand: Hand | None = None, note: str = "") -> "Point":
        """A point from an engine pose (m, m, m, rad)."""
        p = np.asarray(pose, dtype=float)
        return cls(float(p[0]) * 1000.0, float(p[1]) * 1000.0, float(p[2]) * 1000.0,
                   math.degrees(float(p[3])), hand, note)

    def coordinates(self) -> tuple[float, float, float, float]:
        """(x, y, z, roll) in mm and degrees."""
        return (self.x, self.y, self.z, self.roll)

    def with_hand(self, hand: Hand | None) -> "Point":
        return replace(self, hand=hand)

    def is_finite(self) -> bool:
        return all(math.isfinite(v) for v in self.coordinates())

    def is_within_bounds(self) -> bool:
        """Within :data:`MAX_COORDINATE_MM` (x, y, z) and :data:`MAX_ROLL_DEG` (roll), the
        bounds of a points file and of the language."""
        return (max(abs(self.x), abs(self.y), abs(self.z)) <= MAX_COORDINATE_MM
                and abs(self.roll) <= MAX_ROLL_DEG)

    def describe(self) -> str:
        """The point in the language's own syntax, e.g. ``XY(350, 0, 200, 0) /R``."""
        body = ", ".join(format_number(v) for v in self.coordinates())
        suffix = {"right": " /R", "left": " /L", None: ""}[self.hand]
        return f"XY({body}){suffix}"


def format_number(value: float) -> str:
    """A number as a person reads it: ``3``, ``2.5``, ``0.333333``."""
    if abs(value) < 5e-7:
        return "0"
    if abs(value) >= 1e15:
        return f"{value:.6g}"
    text = f"{value:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def point_name_problem(name: str) -> str | None:
    """Why ``name`` cannot name a point (None when it can)."""
    if not isinstance(name, str) or not _NAME.match(name):
        return "a point name is a letter or _ followed by letters, digits or _"
    if name.upper() in RESERVED:
        return f"{name.upper()} is a keyword of the language"
    return None


def points_from_mapping(data: object, path: str) -> dict[str, Point]:
    """Validate a parsed points file and return its points in file order.

    Raises
    ------
    RobotFileError
        Naming the file and the key (``points.P3.x``) of the first problem.
    """
    if data is None:
        return {}
    top = Fields(data, path)
    top.reject_unknown({"format", "points"})
    fmt = top.text("format", default=FORMAT)
    if fmt != FORMAT:
        raise top.error("format", f"unsupported format {fmt!r}; this version reads {FORMAT!r}")
    if not top.has("points") or top.data["points"] is None:
        return {}
    table = top.sub("points")
    result: dict[str, Point] = {}
    seen: dict[str, str] = {}
    for raw_name in table.data:
        name = str(raw_name)
        problem = point_name_problem(raw_name) if isinstance(raw_name, str) else \
            "a point name must be text (quote it if it looks like a number)"
        if problem:
            raise table.error(name, problem)
        if name.upper() in seen:
            raise table.error(name, f"duplicate of point {seen[name.upper()]} (names ignore case)")
        seen[name.upper()] = name
        entry = table.sub(name)
        entry.reject_unknown({"x", "y", "z", "roll", "hand", "note"})
        hand = None if entry.data.get("hand") is None else entry.text("hand", choices=("right", "left"))
        note = entry.text("note", default="")
        result[name] = Point(entry.number("x", minimum=-MAX_COORDINATE_MM, maximum=MAX_COORDINATE_MM),
                             entry.number("y", minimum=-MAX_COORDINATE_MM, maximum=MAX_COORDINATE_MM),
                             entry.number("z", minimum=-MAX_COORDINATE_MM, maximum=MAX_COORDINATE_MM),
                             entry.number("roll", default=0.0, minimum=-MAX_ROLL_DEG, maximum=MAX_ROLL_DEG),
                             hand, note)  # type: ignore[arg-type]
    return result


def load_points_text(text: str, path: str = "<points>") -> dict[str, Point]:
    """Parse points-file text (see the module docstring for the format)."""
    return points_from_mapping(load_yaml_text(text, path), path)


def load_points(path: str | os.PathLike[str]) -> dict[str, Point]:
    """Read a points file; a missing or malformed file, one that is not a regular file (a
    device, a FIFO) or one larger than :data:`MAX_POINTS_BYTES` is a :class:`RobotFileError`.

    The file is read every time, but text read before (the same bytes under the same name)
    is not parsed again: a program's points file is parsed once however many times a check,
    a run and the interpreter ask for it. The caller gets its own dictionary.
    """
    name = str(path)
    try:
        data = read_bounded(path, MAX_POINTS_BYTES, "a points file")
    except UnreadableFile as exc:
        raise RobotFileError(name, "", exc.message) from None
    return _PARSED.get(name, data)


class _ParsedPoints:
    """The last few points files parsed, by name and content (a digest of the bytes): the same
    bytes give the same points, or the same error, so the result is kept, never guessed
    from the file's size or time."""

    def __init__(self, size: int) -> None:
        self.size = size
        self._lock = threading.Lock()
        self._entries: OrderedDict[tuple[str, bytes], dict[str, Point] | RobotFileError] = OrderedDict()

    def clear(self) -> None:
        """Forget every file (benchmarks measure a first read with it)."""
        with self._lock:
            self._entries.clear()

    def get(self, name: str, data: bytes) -> dict[str, Point]:
        key = (name, hashlib.blake2b(data, digest_size=32).digest())
        with self._lock:
            found = self._entries.get(key)
            if found is not None:
                self._entries.move_to_end(key)
        if found is None:
            found = self._parse(name, data)
            with self._lock:
                self._entries[key] = found
                while len(self._entries) > self.size:
                    self._entries.popitem(last=False)
        if isinstance(found, RobotFileError):
            raise RobotFileError(found.path, found.key, found.message)
        return dict(found)

    @staticmethod
    def _parse(name: str, data: bytes) -> dict[str, Point] | RobotFileError:
        try:
            try:
                text = data.decode("utf-8")
            except UnicodeDecodeError:
                raise RobotFileError(name, "", "not a UTF-8 text file") from None
            return points_from_mapping(load_yaml_text(text, name), name)
        except RobotFileError as exc:
            return exc


#: Four files: a workspace's points.yaml and the files its programs switch to with POINTS.
_PARSED = _ParsedPoints(4)


def points_to_text(points: Mapping[str, Point]) -> str:
    """The points file's text: one flow mapping per point, in ``points``' order.

    Raises
    ------
    ValueError
        For an invalid or duplicate name, or a non-finite coordinate or one beyond the
        bounds (:meth:`Point.is_within_bounds`) -- a bug in the caller.
    """
    lines = [_HEADER, f"format: {FORMAT}\n"]
    if not points:
        lines.append("points: {}\n")
        return "".join(lines)
    lines.append("points:\n")
    seen: set[str] = set()
    for name, point in points.items():
        problem = point_name_problem(name)
        if problem:
            raise ValueError(f"point name {name!r}: {problem}")
        if name.upper() in seen:
            raise ValueError(f"duplicate point name {name!r} (names ignore case)")
        seen.add(name.upper())
        if not point.is_finite():
            raise ValueError(f"point {name}: coordinates must be finite")
        if not point.is_within_bounds():
            raise ValueError(f"point {name}: coordinates must be within ±{format_number(MAX_COORDINATE_MM)} mm "
                             f"and the roll within ±{format_number(MAX_ROLL_DEG)}°")
        fields = [f"x: {_yaml_number(point.x)}", f"y: {_yaml_number(point.y)}",
                  f"z: {_yaml_number(point.z)}", f"roll: {_yaml_number(point.roll)}"]
        if point.hand is not None:
            fields.append(f"hand: {point.hand}")
        if point.note:
            fields.append(f"note: {_yaml_string(point.note)}")
        lines.append(f"  {_yaml_key(name)}: {{{', '.join(fields)}}}\n")
    return "".join(lines)


def save_points(path: str | os.PathLike[str], points: Mapping[str, Point]) -> None:
    """Write a points file atomically (a crash leaves the old file or the new one)."""
    atomic_write_text(path, points_to_text(points))


def _yaml_number(value: float) -> str:
    """Fixed-point text with at least one decimal (YAML 1.1 reads ``1e+16`` as a string)."""
    text = f"{float(value):.3f}".rstrip("0")
    text = text + "0" if text.endswith(".") else text
    return "0.0" if text == "-0.0" else text


def _yaml_key(name: str) -> str:
    """The name, quoted when YAML 1.1 would read it as something else (``NO``, ``Y``, ``null``)."""
    return name if yaml.safe_load(name) == name else f'"{name}"'


def _yaml_string(text: str) -> str:
    escaped = (text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
               .replace("\r", "\\r").replace("\t", "\\t"))
    escaped = "".join(ch if ch.isprintable() else f"\\u{ord(ch):04x}" if ord(ch) < 0x10000
                      else f"\\U{ord(ch):08x}" for ch in escaped)
    return f'"{escaped}"'


__all__ = [
    "DEFAULT_POINTS_FILE", "FORMAT", "Hand", "MAX_COORDINATE_MM", "MAX_POINTS_BYTES", "MAX_ROLL_DEG",
    "Point", "RobotFileError", "format_number",
    "load_points", "load_points_text", "point_name_problem", "points_from_mapping",
    "points_to_text", "save_points",
]

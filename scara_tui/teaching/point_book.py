"""Taught points: a case-insensitive, ordered name -> point table that knows what is unsaved.

Points are the language's :class:`~scara_tui.language.points.Point` values (mm, degrees, hand);
how they are stored in a file is :mod:`.points_file`'s business.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from scara_tui.engine import Robot, ScaraError
from scara_tui.language.points import Point, point_name_problem

_POINT_DECIMALS = 3                 # the points file's resolution (0.001 mm / 0.001°)


class TeachError(ScaraError):
    """A teaching action the user asked for cannot be done; the message says why."""


# ----------------------------------------------------------------------------- points
def point_from_q(robot: Robot, q: ArrayLike, note: str = "") -> Point:
    """The taught point of joints ``q``: the tool pose at the file's resolution, with its hand."""
    q = np.asarray(q, dtype=float)
    pose = robot.fk(q)
    return rounded_point(Point.from_pose_si(pose, robot.hand_of(q), note))


def rounded_point(point: Point) -> Point:
    """``point`` at the points file's resolution (0.001 mm and 0.001°), with no −0."""
    return replace(point, x=_round(point.x), y=_round(point.y), z=_round(point.z), roll=_round(point.roll))


def q_for_point(robot: Robot, point: Point, q_ref: ArrayLike) -> NDArray[np.float64]:
    """Joints reaching ``point`` with its hand (or the hand of ``q_ref``), θ4 nearest ``q_ref``.

    Raises
    ------
    UnreachableError
        With the inverse kinematics' reason.
    """
    q_ref = np.asarray(q_ref, dtype=float)
    hand = point.hand or robot.hand_of(q_ref)
    return robot.ik(point.pose_si(), hand, q_ref)


def same_point(a: Point, b: Point, tol: float = 1e-6) -> bool:
    """True when two points have the same coordinates (within ``tol``), hand and note."""
    return (a.hand == b.hand and a.note == b.note
            and all(abs(u - v) <= tol for u, v in zip(a.coordinates(), b.coordinates())))


def _round(value: float) -> float:
    rounded = round(value, _POINT_DECIMALS)
    return 0.0 if rounded == 0 else rounded


class PointBook:
    """Taught points in teaching order; names are unique regardless of case.

    The book remembers the content it was last loaded from or saved as (``baseline``), so it
    knows whether it holds unsaved changes and what to merge against.
    """

    def __init__(self, points: Mapping[str, Point] | None = None) -> None:
        self._points: dict[str, Point] = dict(points or {})
        self.baseline: dict[str, Point] = dict(self._points)

    # ---------------------------------------------------------------- reading
    def __len__(self) -> int:
        return len(self._points)

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and self.find(name) is not None

    def __getitem__(self, name: str) -> Point:
        found = self.find(name)
        if found is None:
            raise KeyError(name)
        return self._points[found]

    def names(self) -> list[str]:
        return list(self._points)

    def items(self) -> list[tuple[str, Point]]:
        return list(self._points.items())

    def as_dict(self) -> dict[str, Point]:
        return dict(self._points)

    def find(self, name: str) -> str | None:
        """The stored spelling of ``name`` (names ignore case), or None."""
        upper = name.upper()
        for existing in self._points:
            if existing.upper() == upper:
                return existing
        return None

    @property
    def modified(self) -> bool:
        """True when the points differ from what was last loaded or saved."""
        return not same_tables(self._points, self.baseline)

    def default_name(self, prefix: str = "P") -> str:
        """The first free name ``P1``, ``P2``, ... ."""
        n = 1
        while f"{prefix}{n}" in self:
            n += 1
        return f"{prefix}{n}"

    # ---------------------------------------------------------------- editing
    def record(self, name: str, point: Point, overwrite: bool = False) -> str:
        """Add a point, or replace an existing one when ``overwrite``; returns its stored name.

        Raises
        ------
        TeachError
            For an invalid name, or an existing name without ``overwrite``.
        """
        _check_name(name)
        existing = self.find(name)
        if existing is not None:
            if not overwrite:
                raise TeachError(f"a point named {existing} exists already")
            self._points[existing] = point
            return existing
        self._points[name] = point
        return name

    def rename(self, old: str, new: str) -> str:
        """Rename a point in place (its position in the list is kept); returns the new name."""
        found = self._require(old)
        _check_name(new)
        clash = self.find(new)
        if clash is not None and clash != found:
            raise TeachError(f"a point named {clash} exists already")
        self._points = {(new if key == found else key): value for key, value in self._points.items()}
        return new

    def delete(self, name: str) -> Point:
        """Remove a point; returns it."""
        return self._points.pop(self._require(name))

    def replace_all(self, points: Mapping[str, Point], baseline: Mapping[str, Point] | None = None) -> None:
        """Replace the content (and, when given, the baseline)."""
        self._points = dict(points)
        if baseline is not None:
            self.baseline = dict(baseline)

    def mark_saved(self) -> None:
        self.baseline = dict(self._points)

    def _require(self, name: str) -> str:
        found = self.find(name)
        if found is None:
            raise TeachError(f"there is no point named {name}")
        return found


def _check_name(name: str) -> None:
    problem = point_name_problem(name)
    if problem:
        raise TeachError(f"{name!r} cannot name a point: {problem}")


def same_tables(a: Mapping[str, Point], b: Mapping[str, Point]) -> bool:
    """True when two tables hold the same names in the same order, with the same points."""
    if list(a) != list(b):
        return False
    return all(same_point(a[k], b[k]) for k in a)

"""The teach pendant's logic, free of Textual: jogging, the hand switch and taught points.

Jogging (seed §6.1): one button per axis moves the robot by a step, either one joint at a time
(``"joint"`` mode: θ1, θ2, d3, θ4) or along a world axis (``"world"`` mode: X, Y, Z and the
tool roll R) with the other world coordinates held. A joint jog that would pass a limit stops
at the limit; a world jog stops where the straight line leaves the workspace. Either way the
result carries a message saying what stopped it.

Taught points live in a :class:`PointBook` (an ordered, case-insensitive name -> point table
with a record of what was last loaded or saved); :class:`PointsFile` ties a book to the
workspace's points file through the language's ``load_points``/``save_points`` and notices
when someone else changed the file (mtime + SHA-256), so :func:`merge_points` can merge
instead of overwriting.

All joint vectors are SI (rad, rad, m, rad); people's units (mm, degrees) appear only in
step sizes, points and messages.
"""

from __future__ import annotations

import hashlib
import math
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .engine import Robot, ScaraError, UnreachableError
from .language.points import Point, load_points, point_name_problem, save_points

JogMode = Literal["joint", "world"]
Hand = Literal["right", "left"]

JOINT_AXES = ("θ1", "θ2", "d3", "θ4")
WORLD_AXES = ("X", "Y", "Z", "R")
#: Step sizes offered by the pendant, fine to coarse: mm for lengths, degrees for angles.
STEP_LEVELS = (0.1, 1.0, 5.0, 10.0, 50.0)

_PRISMATIC_JOINT = 2
_LINEAR_WORLD = (True, True, True, False)
_PATH_RESOLUTION_M = 0.001          # a world jog's straight line is checked every 1 mm ...
_PATH_RESOLUTION_RAD = math.radians(1.0)   # ... or every 1° of roll
_POINT_DECIMALS = 3                 # the points file's resolution (0.001 mm / 0.001°)


class TeachError(ScaraError):
    """A teaching action the user asked for cannot be done; the message says why."""


# ----------------------------------------------------------------------------- steps
@dataclass(frozen=True)
class StepSize:
    """One jog increment: ``value`` mm for lengths and ``value`` degrees for angles."""

    value: float

    @property
    def linear(self) -> float:
        """The step for lengths (m)."""
        return self.value / 1000.0

    @property
    def angular(self) -> float:
        """The step for angles (rad)."""
        return math.radians(self.value)

    @property
    def label(self) -> str:
        text = f"{self.value:g}"
        return f"{text} mm/°"


STEPS = tuple(StepSize(v) for v in STEP_LEVELS)


def axis_names(mode: JogMode) -> tuple[str, str, str, str]:
    """The four axis names of a jog mode."""
    return JOINT_AXES if mode == "joint" else WORLD_AXES  # type: ignore[return-value]


def step_increment(mode: JogMode, axis: int, step: StepSize) -> float:
    """The SI increment of one step on ``axis`` (m for d3, X, Y, Z; rad otherwise)."""
    _check_axis(axis)
    linear = axis == _PRISMATIC_JOINT if mode == "joint" else _LINEAR_WORLD[axis]
    return step.linear if linear else step.angular


def step_text(mode: JogMode, axis: int, step: StepSize) -> str:
    """The step on one axis with its unit: ``50 mm`` or ``50°``."""
    linear = axis == _PRISMATIC_JOINT if mode == "joint" else _LINEAR_WORLD[axis]
    return f"{step.value:g} mm" if linear else f"{step.value:g}°"


# ----------------------------------------------------------------------------- formatting
def joint_text(axis: int, value: float) -> str:
    """A joint value as people read it: ``12.3°`` or ``100.0 mm``."""
    if axis == _PRISMATIC_JOINT:
        return f"{value * 1000.0:.1f} mm"
    return f"{math.degrees(value):.1f}°"


def world_text(axis: int, value: float) -> str:
    """A world coordinate as people read it: ``350.0 mm`` or ``90.0°``."""
    if _LINEAR_WORLD[axis]:
        return f"{value * 1000.0:.1f} mm"
    return f"{math.degrees(value):.1f}°"


def limit_fractions(robot: Robot, q: ArrayLike) -> NDArray[np.float64]:
    """Where each joint sits between its limits: 0 at the lower, 1 at the upper, shape (4,)."""
    q = np.asarray(q, dtype=float)
    span = robot.q_upper - robot.q_lower
    return np.clip((q - robot.q_lower) / span, 0.0, 1.0)


# ----------------------------------------------------------------------------- jogging
@dataclass(frozen=True)
class JogResult:
    """What a jog did.

    Attributes
    ----------
    q : ndarray, shape (4,)
        The joints after the jog (SI); equal to the start when nothing moved.
    fraction : float
        Share of the requested step actually made, 0..1.
    message : str or None
        Why the jog stopped short (which limit, or the inverse kinematics' reason); None when
        the whole step was made.
    """

    q: NDArray[np.float64]
    fraction: float
    message: str | None = None

    @property
    def complete(self) -> bool:
        return self.message is None

    @property
    def moved(self) -> bool:
        return self.fraction > 0.0


def jog(robot: Robot, q: ArrayLike, mode: JogMode, axis: int, direction: int, step: StepSize,
        hand: Hand | None = None) -> JogResult:
    """Jog one axis by one step in ``direction`` (+1 or -1); see :func:`jog_joint`, :func:`jog_world`."""
    if mode == "joint":
        return jog_joint(robot, q, axis, direction, step)
    if mode == "world":
        return jog_world(robot, q, axis, direction, step, hand)
    raise ValueError(f"jog mode must be 'joint' or 'world', not {mode!r}")


def jog_joint(robot: Robot, q: ArrayLike, axis: int, direction: int, step: StepSize) -> JogResult:
    """Move one joint by one step, stopping at its limit.

    Parameters
    ----------
    q : array_like, shape (4,)
        Start joints (SI).
    axis : int
        Joint index 0-3 (θ1, θ2, d3, θ4).
    direction : {+1, -1}
    step : StepSize

    Returns
    -------
    JogResult
        With a message naming the limit when the step was cut short.
    """
    _check_axis(axis)
    sign = _sign(direction)
    start = np.asarray(q, dtype=float).copy()
    lower, upper = float(robot.q_lower[axis]), float(robot.q_upper[axis])
    increment = step_increment("joint", axis, step)
    wanted = start[axis] + sign * increment
    reached = min(max(wanted, lower), upper)
    result = start.copy()
    result[axis] = reached
    fraction = abs(reached - start[axis]) / increment if increment > 0 else 0.0
    if reached == wanted:
        return JogResult(result, 1.0)
    name = JOINT_AXES[axis]
    which, limit = ("upper", upper) if sign > 0 else ("lower", lower)
    limit_text = joint_text(axis, limit)
    if fraction <= 1e-12:
        message = f"{name} is at its {which} limit {limit_text}: it cannot jog further {'+' if sign > 0 else '−'}"
        return JogResult(start, 0.0, message)
    message = f"{name}{'+' if sign > 0 else '−'} stopped at the {which} limit of joint {axis + 1}: {limit_text}"
    return JogResult(result, float(min(fraction, 1.0)), message)


def jog_world(robot: Robot, q: ArrayLike, axis: int, direction: int, step: StepSize,
              hand: Hand | None = None) -> JogResult:
    """Move the tool along one world axis (X, Y, Z or roll R), keeping the other three.

    The straight line is followed with the arm's current hand (or ``hand``); where it leaves
    the workspace or would need a joint beyond its limits, the jog stops at the boundary and
    the message gives the inverse kinematics' reason.

    Parameters
    ----------
    q : array_like, shape (4,)
        Start joints (SI).
    axis : int
        0-3 for X, Y, Z, R.
    direction : {+1, -1}
    step : StepSize
    hand : {"right", "left"}, optional
        Default: the hand of ``q``.
    """
    _check_axis(axis)
    sign = _sign(direction)
    start = np.asarray(q, dtype=float).copy()
    hand = hand or robot.hand_of(start)
    increment = step_increment("world", axis, step)
    pose0 = _unwrapped_pose(robot, start)
    delta = np.zeros(4)
    delta[axis] = sign * increment
    resolution = _PATH_RESOLUTION_M if _LINEAR_WORLD[axis] else _PATH_RESOLUTION_RAD
    count = max(1, math.ceil(increment / resolution - 1e-9))
    fractions = np.linspace(0.0, 1.0, count + 1)[1:]
    poses = pose0 + fractions[:, None] * delta
    qs, problems = _path_ik(robot, poses, hand, start)
    bad = np.flatnonzero(problems)
    if bad.size == 0:
        return JogResult(qs[-1], 1.0)
    first = int(bad[0])
    good_fraction = 0.0 if first == 0 else float(fractions[first - 1])
    bad_fraction = float(fractions[first])
    for _ in range(40):
        middle = 0.5 * (good_fraction + bad_fraction)
        _, problem = _path_ik(robot, (pose0 + middle * delta)[None, :], hand, start)
        if problem[0]:
            bad_fraction = middle
        else:
            good_fraction = middle
    reason = _reason(robot, pose0 + bad_fraction * delta, hand, start)
    name = f"{WORLD_AXES[axis]}{'+' if sign > 0 else '−'}"
    if good_fraction * increment < 1e-7:
        return JogResult(start, 0.0, f"{name} cannot move: {reason}")
    q_reached, _ = _path_ik(robot, (pose0 + good_fraction * delta)[None, :], hand, start)
    moved = world_text(axis, good_fraction * increment)
    return JogResult(q_reached[0], float(good_fraction), f"{name} stopped after {moved}: {reason}")


def _unwrapped_pose(robot: Robot, q: NDArray[np.float64]) -> NDArray[np.float64]:
    """The pose of ``q`` with the roll not wrapped (θ1 + θ2 − θ4), so roll jogs are continuous."""
    pose = robot.fk(q)
    pose[3] = q[0] + q[1] - q[3]
    return pose


def _path_ik(robot: Robot, poses: NDArray[np.float64], hand: Hand,
             q_start: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """IK along a path with θ4 kept continuous (no 360° flips); True where a pose fails."""
    qs, code = robot.ik_mask(poses, hand, q_start)
    qs = qs.copy()
    qs[:, 3] = qs[:, 0] + qs[:, 1] - poses[:, 3]
    theta4_bad = (qs[:, 3] < robot.q_lower[3] - 1e-9) | (qs[:, 3] > robot.q_upper[3] + 1e-9)
    return qs, (code != 0) | theta4_bad


def _reason(robot: Robot, pose: NDArray[np.float64], hand: Hand, q_ref: NDArray[np.float64]) -> str:
    """The inverse kinematics' explanation of why ``pose`` cannot be reached."""
    try:
        robot.ik(pose, hand, q_ref)
    except UnreachableError as exc:
        return str(exc)
    q = robot.ik(pose, hand, q_ref)
    theta4 = q[0] + q[1] - pose[3]
    which, limit = ("upper", robot.q_upper[3]) if theta4 > robot.q_upper[3] else ("lower", robot.q_lower[3])
    return f"the roll would take joint 4 (θ4) past its {which} limit {math.degrees(limit):.1f}°"


def other_hand(hand: Hand) -> Hand:
    return "left" if hand == "right" else "right"


def switch_hand(robot: Robot, q: ArrayLike) -> JogResult:
    """The same tool pose reached with the other elbow (hand).

    Returns
    -------
    JogResult
        ``fraction`` 1 and the new joints, or 0 with a message saying why the other hand
        cannot reach the pose (or that the arm is stretched and both hands coincide).
    """
    start = np.asarray(q, dtype=float).copy()
    current = robot.hand_of(start)
    target_hand = other_hand(current)
    if abs(math.sin(start[1])) < 1e-9 and abs(start[1]) < 1.0:
        return JogResult(start, 0.0, "the arm is stretched out (θ2 = 0): both hands are the same pose")
    pose = _unwrapped_pose(robot, start)
    try:
        result = robot.ik(pose, target_hand, start)
    except UnreachableError as exc:
        return JogResult(start, 0.0, f"the {target_hand} hand cannot reach this pose: {exc}")
    return JogResult(result, 1.0)


def ease(s: float) -> float:
    """Smooth 0..1 progress (zero speed at both ends) for animated moves."""
    s = min(max(float(s), 0.0), 1.0)
    return 0.5 - 0.5 * math.cos(math.pi * s)


def interpolate_joints(q_start: ArrayLike, q_goal: ArrayLike, s: float) -> NDArray[np.float64]:
    """Joints a share ``s`` (0..1, eased) of the way from ``q_start`` to ``q_goal``, shape (4,)."""
    a = np.asarray(q_start, dtype=float)
    b = np.asarray(q_goal, dtype=float)
    return a + ease(s) * (b - a)


# ----------------------------------------------------------------------------- points
def point_from_q(robot: Robot, q: ArrayLike, note: str = "") -> Point:
    """The taught point of joints ``q``: the tool pose at the file's resolution, with its hand."""
    q = np.asarray(q, dtype=float)
    pose = robot.fk(q)
    raw = Point.from_pose_si(pose, robot.hand_of(q), note)
    return replace(raw, x=_round(raw.x), y=_round(raw.y), z=_round(raw.z), roll=_round(raw.roll))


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
        return not _same_tables(self._points, self.baseline)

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


def _same_tables(a: Mapping[str, Point], b: Mapping[str, Point]) -> bool:
    if list(a) != list(b):
        return False
    return all(same_point(a[k], b[k]) for k in a)


# ----------------------------------------------------------------------------- merging
@dataclass(frozen=True)
class Conflict:
    """A point both sides changed differently: ours kept under ``name``, theirs as ``theirs_name``.

    ``ours``/``theirs`` is None where that side deleted the point.
    """

    name: str
    theirs_name: str | None
    ours: Point | None
    theirs: Point | None

    def describe(self) -> str:
        if self.ours is None:
            return f"{self.name}: deleted here but changed in the file; kept the file's version"
        if self.theirs is None:
            return f"{self.name}: changed here but deleted in the file; kept this version"
        return f"{self.name}: changed on both sides; kept this one, the file's as {self.theirs_name}"


@dataclass(frozen=True)
class MergeResult:
    """A three-way merge of taught points.

    Attributes
    ----------
    points : dict
        The merged table, in our order, then the file's new points.
    added : list of str
        Points taken from the file (new there, or changed only there).
    removed : list of str
        Points deleted because the file deleted them and we had not changed them.
    conflicts : list of Conflict
    """

    points: dict[str, Point]
    added: list[str] = field(default_factory=list)
    removed: list[str] = field(default_factory=list)
    conflicts: list[Conflict] = field(default_factory=list)

    def summary(self) -> str:
        parts = []
        if self.added:
            parts.append(f"took {len(self.added)} from the file ({', '.join(self.added)})")
        if self.removed:
            parts.append(f"removed {len(self.removed)} deleted in the file ({', '.join(self.removed)})")
        if self.conflicts:
            parts.append(f"{len(self.conflicts)} conflict(s): " + "; ".join(c.describe() for c in self.conflicts))
        return "; ".join(parts) if parts else "nothing to merge: the file had no other changes"


def merge_points(base: Mapping[str, Point], ours: Mapping[str, Point],
                 theirs: Mapping[str, Point]) -> MergeResult:
    """Merge our points with the file's (``theirs``), both descended from ``base``.

    A point changed (or added, or deleted) on one side only takes that side's version. A
    point changed differently on both sides is a conflict: ours stays under its name and
    theirs is kept as ``<name>_theirs`` (``_theirs2``... if taken). A point deleted on one
    side and changed on the other is kept in its changed form. Nothing anyone taught is lost
    without being listed. Names compare regardless of case.
    """
    base_u = {k.upper(): v for k, v in base.items()}
    ours_u = {k.upper(): (k, v) for k, v in ours.items()}
    theirs_u = {k.upper(): (k, v) for k, v in theirs.items()}
    taken = set(ours_u) | set(theirs_u)
    merged: dict[str, Point] = {}
    added: list[str] = []
    removed: list[str] = []
    conflicts: list[Conflict] = []

    def eq(a: Point | None, b: Point | None) -> bool:
        if a is None or b is None:
            return a is None and b is None
        return same_point(a, b)

    def theirs_copy_name(name: str) -> str:
        candidate, n = f"{name}_theirs", 2
        while candidate.upper() in taken:
            candidate, n = f"{name}_theirs{n}", n + 1
        taken.add(candidate.upper())
        return candidate

    order = list(ours_u) + [k for k in theirs_u if k not in ours_u]
    for key in order + [k for k in base_u if k not in ours_u and k not in theirs_u]:
        b = base_u.get(key)
        o_name, o = ours_u.get(key, (None, None))
        t_name, t = theirs_u.get(key, (None, None))
        name = o_name or t_name or key
        if eq(o, t):
            if o is not None:
                merged[name] = o
            continue
        if eq(o, b):                      # only the file changed it
            if t is None:
                removed.append(name)
            else:
                merged[t_name] = t        # type: ignore[index]
                added.append(t_name)      # type: ignore[arg-type]
            continue
        if eq(t, b):                      # only we changed it
            if o is not None:
                merged[name] = o
            continue
        if o is not None and t is not None:
            merged[name] = o
            copy = theirs_copy_name(name)
            merged[copy] = t
            conflicts.append(Conflict(name, copy, o, t))
        elif o is None:
            merged[t_name] = t            # type: ignore[index]
            conflicts.append(Conflict(t_name, None, None, t))  # type: ignore[arg-type]
        else:
            merged[name] = o
            conflicts.append(Conflict(name, None, o, None))
    return MergeResult(merged, added, removed, conflicts)


# ----------------------------------------------------------------------------- the file
@dataclass(frozen=True)
class FileStamp:
    """What a file looked like when we last read or wrote it."""

    exists: bool
    mtime_ns: int = 0
    sha256: str = ""

    def same_content(self, other: "FileStamp") -> bool:
        return self.exists == other.exists and self.sha256 == other.sha256


def file_stamp(path: str | os.PathLike[str]) -> FileStamp:
    """The file's modification time and content hash (``exists=False`` when missing)."""
    target = Path(path)
    try:
        data = target.read_bytes()
        mtime = target.stat().st_mtime_ns
    except FileNotFoundError:
        return FileStamp(False)
    except OSError as exc:
        raise TeachError(f"{target}: cannot be read: {exc.strerror or exc}") from None
    return FileStamp(True, mtime, hashlib.sha256(data).hexdigest())


class PointsChangedOnDisk(TeachError):
    """The points file changed on disk since it was loaded or saved here."""


class PointsFile:
    """A :class:`PointBook` bound to a points file, guarding against concurrent edits.

    Parameters
    ----------
    path : Path
        The points file (``session.workspace.points_path``). A missing file is an empty book.
    load : bool
        Read the file now (default). With False the book starts empty and the file's current
        state counts as seen (for a file that could not be read: only later changes count).
    """

    def __init__(self, path: str | os.PathLike[str], load: bool = True) -> None:
        self.path = Path(path)
        self.book = PointBook()
        self.stamp = FileStamp(False)
        if load:
            self.load()
        else:
            self.stamp = file_stamp(self.path)

    @property
    def name(self) -> str:
        return self.path.name

    def load(self) -> None:
        """(Re)read the file, discarding unsaved changes.

        Raises
        ------
        RobotFileError
            When the file is malformed (the message names the file, line and key).
        """
        stamp = file_stamp(self.path)
        points = load_points(self.path) if stamp.exists else {}
        self.book.replace_all(points, points)
        self.stamp = stamp

    def changed_on_disk(self) -> bool:
        """True when the file's content differs from what we last loaded or saved."""
        return not file_stamp(self.path).same_content(self.stamp)

    def read_theirs(self) -> dict[str, Point]:
        """The points currently in the file (empty if it was deleted)."""
        return load_points(self.path) if self.path.exists() else {}

    def save(self, force: bool = False) -> None:
        """Write the book to the file.

        Raises
        ------
        PointsChangedOnDisk
            When someone else changed the file since we loaded or saved it (unless ``force``).
        """
        if not force and self.changed_on_disk():
            raise PointsChangedOnDisk(f"{self.name} changed on disk since it was loaded here "
                                      "(another session or editor saved it)")
        try:
            save_points(self.path, self.book.as_dict())
        except OSError as exc:
            raise TeachError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        self.book.mark_saved()
        self.stamp = file_stamp(self.path)

    def merge(self) -> MergeResult:
        """Merge the file's current points into the book (unsaved until :meth:`save`).

        Afterwards the file's content is the new baseline, so saving writes the merge.
        """
        stamp = file_stamp(self.path)
        theirs = self.read_theirs()
        result = merge_points(self.book.baseline, self.book.as_dict(), theirs)
        self.book.replace_all(result.points, theirs)
        self.stamp = stamp
        return result


def _check_axis(axis: int) -> None:
    if axis not in (0, 1, 2, 3):
        raise ValueError(f"axis must be 0-3, not {axis!r}")


def _sign(direction: int) -> int:
    if direction not in (1, -1):
        raise ValueError(f"direction must be +1 or -1, not {direction!r}")
    return direction


__all__ = [
    "Conflict", "FileStamp", "JOINT_AXES", "JogMode", "JogResult", "MergeResult", "PointBook",
    "PointsChangedOnDisk", "PointsFile", "STEPS", "STEP_LEVELS", "StepSize", "TeachError",
    "WORLD_AXES", "axis_names", "ease", "file_stamp", "interpolate_joints", "jog", "jog_joint",
    "jog_world", "joint_text", "limit_fractions", "merge_points", "other_hand", "point_from_q",
    "q_for_point", "same_point", "step_increment", "step_text", "switch_hand", "world_text",
]

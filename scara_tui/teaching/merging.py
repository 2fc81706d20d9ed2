"""Three-way merge of taught points, so two people teaching into one file lose nothing."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from scara_tui.language.points import Point
from scara_tui.teaching.point_book import same_point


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

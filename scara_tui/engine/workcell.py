"""Workcell files: the objects around the robot (tables, feeders, pallets, parts), in YAML.

Format ``scara-workcell/1`` (mm and degrees, world coordinates: origin on the floor at the
robot's joint-1 axis, z up); the bundled ``scara_tui/data/default.workcell.yaml`` documents it::

    format: scara-workcell/1
    name: My cell
    margin_mm: 5               # clearance below this is a warning (default 5; per object too)
    objects:
      - name: table            # unique, required
        shape: box             # box | cylinder
        role: table            # table | feeder | pallet | part | fixture | obstacle (default obstacle)
        position_mm: [420, 0, 0]   # centre of the object's BOTTOM face
        size_mm: [400, 900, 100]   # box only: x, y, z extent before the yaw
        yaw_deg: 0             # turn about the vertical (default 0)
        grid: [3, 3]           # box only, optional: rows x columns of pockets drawn on the top
      - name: feeder
        shape: cylinder
        position_mm: [350, 300, 100]
        radius_mm: 60          # cylinder only
        height_mm: 60          # cylinder only
        margin_mm: 10          # optional: this object's margin (default the cell's)
    keep_out:                  # optional: zones no robot body may enter (box or cylinder)
      - name: operator side
        shape: box
        position_mm: [0, -650, 0]
        size_mm: [1200, 300, 1000]

The full description of every key is ``docs/workcell-file.md``.

Errors are :class:`~scara_tui.engine.errors.RobotFileError` naming the file and the key, e.g.
``cell.yaml: objects[1].size_mm: expected 3 numbers``.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from scara_tui.core.errors import RobotFileError
from scara_tui.core.yaml_files import Fields, load_yaml_file, load_yaml_text

FORMAT = "scara-workcell/1"
#: The safety margin (m) of a cell whose file gives no ``margin_mm``.
DEFAULT_MARGIN = 0.005
#: The role of a ``keep_out`` zone (not a role a file can give an object).
KEEP_OUT_ROLE = "keep_out"
DEFAULT_WORKCELL_NAME = "default.workcell.yaml"
SHAPES = ("box", "cylinder")
ROLES = ("table", "feeder", "pallet", "part", "fixture", "obstacle")
_COMMON_KEYS = {"name", "shape", "role", "position_mm", "yaw_deg", "margin_mm"}
_KEEP_OUT_KEYS = {"name", "shape", "position_mm", "yaw_deg", "margin_mm"}
_SHAPE_KEYS = {"box": {"size_mm", "grid"}, "cylinder": {"radius_mm", "height_mm"}}


@dataclass(frozen=True)
class WorkcellObject:
    """One object of the cell (SI units).

    Attributes
    ----------
    position : tuple of 3 floats
        Centre of the bottom face (m).
    size : tuple of 3 floats
        Extent along the object's own x, y and z (m); a cylinder's is (2r, 2r, h).
    yaw : float
        Turn about the vertical (rad).
    grid : tuple (rows, cols) or None
        Pockets drawn on a box's top face.
    margin : float
        Safety margin (m): a robot body nearer than this is a clearance warning.
    keep_out : bool
        A zone no robot body may enter (no allowed contact), not a physical object.
    """

    name: str
    shape: str
    role: str
    position: tuple[float, float, float]
    size: tuple[float, float, float]
    yaw: float = 0.0
    grid: tuple[int, int] | None = None
    margin: float = DEFAULT_MARGIN
    keep_out: bool = False

    @property
    def top(self) -> float:
        """Height (m) of the top face."""
        return self.position[2] + self.size[2]

    @property
    def radius(self) -> float:
        """A cylinder's radius (m) (half the x size for a box)."""
        return self.size[0] / 2.0

    def aabb(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Axis-aligned bounds (lower (3,), upper (3,)) in world coordinates (m)."""
        if self.shape == "cylinder":
            half = np.array([self.radius, self.radius])
        else:
            c, s = abs(math.cos(self.yaw)), abs(math.sin(self.yaw))
            hx, hy = self.size[0] / 2, self.size[1] / 2
            half = np.array([c * hx + s * hy, s * hx + c * hy])
        p = np.asarray(self.position)
        return (np.array([p[0] - half[0], p[1] - half[1], p[2]]),
                np.array([p[0] + half[0], p[1] + half[1], p[2] + self.size[2]]))


@dataclass(frozen=True)
class Workcell:
    """The objects around the robot, and the keep-out zones (``keep_out`` objects, last).

    Attributes
    ----------
    margin : float
        The cell's default safety margin (m), each object's unless it gives its own.
    """

    name: str
    objects: tuple[WorkcellObject, ...]
    source: Path | None = None
    margin: float = DEFAULT_MARGIN

    def object(self, name: str) -> WorkcellObject:
        """The object called ``name`` (KeyError if none)."""
        for obj in self.objects:
            if obj.name == name:
                return obj
        raise KeyError(name)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(o.name for o in self.objects)


def default_workcell_text() -> str:
    """The bundled default workcell file's text."""
    return resources.files("scara_tui.data").joinpath(DEFAULT_WORKCELL_NAME).read_text(encoding="utf-8")


def load_workcell(path: str | os.PathLike[str] | None = None) -> Workcell:
    """Load a workcell file (``None``: the bundled default).

    Raises
    ------
    RobotFileError
        Naming the file and the key of the first problem found.
    """
    if path is None:
        name = f"<builtin>/{DEFAULT_WORKCELL_NAME}"
        return workcell_from_mapping(load_yaml_text(default_workcell_text(), name), name)
    return workcell_from_mapping(load_yaml_file(path), str(path), source=Path(path))


def workcell_from_mapping(data: object, path: str, source: Path | None = None) -> Workcell:
    """Validate a parsed workcell mapping and build a :class:`Workcell` (SI units)."""
    top = Fields(data, path)
    top.reject_unknown({"format", "name", "margin_mm", "objects", "keep_out"})
    fmt = top.text("format", default=FORMAT)
    if fmt != FORMAT:
        raise top.error("format", f"unsupported format {fmt!r}; this version reads {FORMAT!r}")
    name = top.text("name", default="workcell")
    margin = top.number("margin_mm", default=DEFAULT_MARGIN * 1000.0, minimum=0.0, maximum=MAX_MARGIN_MM) / 1000.0
    objects: list[WorkcellObject] = []
    seen: set[str] = set()
    for key in ("objects", "keep_out"):
        raw = top.data.get(key, [])
        if raw is None:
            raw = []
        if not isinstance(raw, list):
            raise top.error(key, f"expected a list of {'objects' if key == 'objects' else 'zones'} "
                                 "(each starting with '- name: ...')")
        for i, item in enumerate(raw):
            obj = _object(Fields(item, path, f"{key}[{i}]"), margin, keep_out=key == "keep_out")
            if obj.name in seen:
                raise RobotFileError(path, f"{key}[{i}].name", f"duplicate object name {obj.name!r}")
            seen.add(obj.name)
            objects.append(obj)
    return Workcell(name=name, objects=tuple(objects), source=source, margin=margin)


#: Largest coordinate or size in a workcell file (mm): a cell is a few metres across.
MAX_CELL_MM = 100_000.0
#: Largest safety margin (mm) a file may give.
MAX_MARGIN_MM = 1_000.0


def _object(f: Fields, cell_margin: float, keep_out: bool) -> WorkcellObject:
    name = f.text("name")
    if not name.strip():
        raise f.error("name", "must not be empty")
    shape = f.text("shape", choices=SHAPES)
    if keep_out:
        f.reject_unknown(_KEEP_OUT_KEYS | (_SHAPE_KEYS[shape] - {"grid"}))
        role = KEEP_OUT_ROLE
    else:
        f.reject_unknown(_COMMON_KEYS | _SHAPE_KEYS[shape])
        role = f.text("role", default="obstacle", choices=ROLES)
    margin = f.number("margin_mm", default=cell_margin * 1000.0, minimum=0.0, maximum=MAX_MARGIN_MM) / 1000.0
    position = tuple(v / 1000.0 for v in f.numbers("position_mm", 3, maximum=MAX_CELL_MM))
    yaw = math.radians(f.number("yaw_deg", default=0.0, minimum=-3600.0, maximum=3600.0))
    grid = None
    if shape == "box":
        size = tuple(v / 1000.0 for v in f.numbers("size_mm", 3, maximum=MAX_CELL_MM, positive=True))
        if f.has("grid"):
            grid = _grid(f)
    else:
        r = f.number("radius_mm", positive=True, maximum=MAX_CELL_MM) / 1000.0
        h = f.number("height_mm", positive=True, maximum=MAX_CELL_MM) / 1000.0
        size = (2 * r, 2 * r, h)
    return WorkcellObject(name=name, shape=shape, role=role, position=position,  # type: ignore[arg-type]
                          size=size, yaw=yaw, grid=grid, margin=margin, keep_out=keep_out)  # type: ignore[arg-type]


def _grid(f: Fields) -> tuple[int, int]:
    raw = f.data["grid"]
    ok = (isinstance(raw, list) and len(raw) == 2
          and all(isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= 100 for v in raw))
    if not ok:
        raise f.error("grid", "expected [rows, columns], two whole numbers from 1 to 100")
    return int(raw[0]), int(raw[1])

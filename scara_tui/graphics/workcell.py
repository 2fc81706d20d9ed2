"""The wire frame of a workcell object (the objects themselves: :mod:`scara_tui.engine.workcell`)."""

from __future__ import annotations

import numpy as np

from scara_tui.engine.workcell import WorkcellObject
from scara_tui.graphics import shapes
from scara_tui.graphics.layers import Layer
from scara_tui.graphics.shapes import Geometry


def object_geometry(obj: WorkcellObject, layer: int = Layer.WORKCELL) -> Geometry:
    """The object's wire frame in world coordinates (m)."""
    if obj.shape == "cylinder":
        local = shapes.cylinder(obj.radius, obj.size[2], layer)
    else:
        local = shapes.box(obj.size, layer)
        if obj.grid is not None:
            local = shapes.merge([local, _pocket_lines(obj.size, obj.grid, layer)])
    place = shapes.translation(*obj.position) @ shapes.rotation_z(obj.yaw)
    return local.transformed(place)


def _pocket_lines(size: tuple[float, float, float], grid: tuple[int, int], layer: int) -> Geometry:
    sx, sy, sz = size
    rows, cols = grid
    xs = [-sx / 2 + sx * i / cols for i in range(1, cols)]
    ys = [-sy / 2 + sy * j / rows for j in range(1, rows)]
    ends = [((x, -sy / 2, sz), (x, sy / 2, sz)) for x in xs] + [((-sx / 2, y, sz), (sx / 2, y, sz)) for y in ys]
    if not ends:
        return Geometry.empty()
    pts = np.array(ends, dtype=float).reshape(-1, 3)
    return Geometry.from_edges(pts, np.arange(len(pts), dtype=np.int32).reshape(-1, 2), layer)

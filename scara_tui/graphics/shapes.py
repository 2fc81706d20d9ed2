"""Wire-frame geometry: vertices and edges, and the primitive shapes the scene is made of.

A :class:`Geometry` is a vertex array (V, 3) in metres with an edge list (E, 2) of vertex
indices and a layer id per edge. Shapes are built in their own frame and moved with 4x4
homogeneous transforms, so a body is built once and placed cheaply every frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

Chain = tuple[int, int, int]  #: (start, stop, layer): vertices[start:stop] joined in order


@dataclass(frozen=True)
class Geometry:
    """Vertices (V, 3) in m, explicit edges (E, 2) int32 into them with a layer each (E,) uint8,
    and chains: runs of vertices joined in order (long polylines such as traces, which the
    renderer thins to the screen's resolution). An edge touching a non-finite vertex is not drawn.
    """

    vertices: NDArray[np.float64]
    edges: NDArray[np.int32]
    layers: NDArray[np.uint8]
    chains: tuple[Chain, ...] = ()

    @classmethod
    def empty(cls) -> "Geometry":
        return cls(np.empty((0, 3)), np.empty((0, 2), dtype=np.int32), np.empty(0, dtype=np.uint8))

    @classmethod
    def from_edges(cls, vertices: ArrayLike, edges: ArrayLike, layer: int) -> "Geometry":
        v = np.asarray(vertices, dtype=float).reshape(-1, 3)
        e = np.asarray(edges, dtype=np.int32).reshape(-1, 2)
        return cls(v, e, np.full(len(e), layer, dtype=np.uint8))

    @classmethod
    def polyline(cls, points: ArrayLike, layer: int, closed: bool = False) -> "Geometry":
        """Explicit edges through ``points`` (K, 3) (for small shapes; see :meth:`chain`)."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        k = len(p)
        if k < 2:
            return cls(p, np.empty((0, 2), dtype=np.int32), np.empty(0, dtype=np.uint8))
        idx = np.arange(k, dtype=np.int32)
        edges = np.column_stack([idx[:-1], idx[1:]])
        if closed:
            edges = np.vstack([edges, [[k - 1, 0]]]).astype(np.int32)
        return cls(p, edges, np.full(len(edges), layer, dtype=np.uint8))

    @classmethod
    def chain(cls, points: ArrayLike, layer: int) -> "Geometry":
        """A long polyline through ``points`` (K, 3); NaN rows break it."""
        p = np.array(points, dtype=float).reshape(-1, 3)
        chains = ((0, len(p), int(layer)),) if len(p) >= 2 else ()
        return cls(p, np.empty((0, 2), dtype=np.int32), np.empty(0, dtype=np.uint8), chains)

    def explicit(self) -> "Geometry":
        """The same drawing with every chain turned into explicit edges and no chains."""
        if not self.chains:
            return self
        edges, layers = [self.edges], [self.layers]
        for start, stop, layer in self.chains:
            idx = np.arange(start, stop, dtype=np.int32)
            edges.append(np.column_stack([idx[:-1], idx[1:]]))
            layers.append(np.full(stop - start - 1, layer, dtype=np.uint8))
        return Geometry(self.vertices, np.concatenate(edges).astype(np.int32), np.concatenate(layers))

    @cached_property
    def vertices_t(self) -> NDArray[np.float64]:
        """The vertices as three contiguous rows x, y, z, shape (3, V) (cached)."""
        return np.ascontiguousarray(self.vertices.T)

    @property
    def segments(self) -> NDArray[np.float64]:
        """Every edge (chains included) whose ends are finite, as end points, shape (E, 2, 3)."""
        g = self.explicit()
        seg = g.vertices[g.edges]
        return seg[np.all(np.isfinite(seg), axis=(1, 2))]

    @property
    def edge_layers(self) -> NDArray[np.uint8]:
        """The layer of each row of :attr:`segments`."""
        g = self.explicit()
        seg = g.vertices[g.edges]
        return g.layers[np.all(np.isfinite(seg), axis=(1, 2))]

    def transformed(self, matrix: ArrayLike) -> "Geometry":
        """This geometry moved by a 4x4 homogeneous transform."""
        m = np.asarray(matrix, dtype=float)
        return Geometry(self.vertices @ m[:3, :3].T + m[:3, 3], self.edges, self.layers, self.chains)

    def with_layer(self, layer: int) -> "Geometry":
        chains = tuple((a, b, int(layer)) for a, b, _ in self.chains)
        return Geometry(self.vertices, self.edges, np.full(len(self.edges), layer, dtype=np.uint8), chains)


def merge(parts: Iterable[Geometry]) -> Geometry:
    """One geometry holding all of ``parts`` (edge and chain indices renumbered)."""
    parts = [p for p in parts if len(p.edges) or p.chains]
    if not parts:
        return Geometry.empty()
    if len(parts) == 1:
        return parts[0]
    offsets = np.cumsum([0] + [len(p.vertices) for p in parts[:-1]])
    vertices = np.concatenate([p.vertices for p in parts])
    edges = np.concatenate([p.edges + np.int32(o) for p, o in zip(parts, offsets)])
    layers = np.concatenate([p.layers for p in parts])
    chains = tuple((a + int(o), b + int(o), layer) for p, o in zip(parts, offsets) for a, b, layer in p.chains)
    return Geometry(vertices, edges.astype(np.int32, copy=False), layers, chains)


# ------------------------------------------------------------------ transforms
def translation(x: float, y: float, z: float) -> NDArray[np.float64]:
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def rotation_z(angle: float) -> NDArray[np.float64]:
    c, s = math.cos(angle), math.sin(angle)
    m = np.eye(4)
    m[:2, :2] = ((c, -s), (s, c))
    return m


# ------------------------------------------------------------------ primitives
def circle_points(radius: float, n: int, z: float = 0.0, start: float = 0.0,
                  stop: float = 2 * math.pi) -> NDArray[np.float64]:
    """``n`` points on a horizontal circle (or arc, end included if not closed), shape (n, 3)."""
    full = math.isclose(stop - start, 2 * math.pi)
    a = np.linspace(start, stop, n, endpoint=not full)
    return np.column_stack([radius * np.cos(a), radius * np.sin(a), np.full(n, z)])


def circle(radius: float, layer: int, n: int = 48, z: float = 0.0) -> Geometry:
    """A horizontal circle about the z axis at height ``z``."""
    return Geometry.polyline(circle_points(radius, n, z), layer, closed=True)


def prism(outline: ArrayLike, z0: float, z1: float, layer: int, verticals: Sequence[int] | None = None) -> Geometry:
    """A vertical prism: a closed horizontal outline (K, 2) at z0 and z1, joined by edges.

    ``verticals`` picks which outline points get a vertical edge (default: all).
    """
    xy = np.asarray(outline, dtype=float).reshape(-1, 2)
    k = len(xy)
    bottom = np.column_stack([xy, np.full(k, z0)])
    top = np.column_stack([xy, np.full(k, z1)])
    idx = np.arange(k, dtype=np.int32)
    ring = np.column_stack([idx, np.roll(idx, -1)])
    cols = np.arange(k, dtype=np.int32) if verticals is None else np.asarray(verticals, dtype=np.int32)
    edges = np.vstack([ring, ring + k, np.column_stack([cols, cols + k])])
    return Geometry.from_edges(np.vstack([bottom, top]), edges, layer)


def box(size: ArrayLike, layer: int) -> Geometry:
    """An axis-aligned box of ``size`` (sx, sy, sz) standing on the origin (bottom face centred)."""
    sx, sy, sz = (float(v) for v in np.asarray(size, dtype=float))
    outline = [(-sx / 2, -sy / 2), (sx / 2, -sy / 2), (sx / 2, sy / 2), (-sx / 2, sy / 2)]
    return prism(outline, 0.0, sz, layer)


def cylinder(radius: float, height: float, layer: int, n: int = 24, verticals: int = 4) -> Geometry:
    """A vertical cylinder standing on the origin, with ``verticals`` silhouette edges."""
    outline = circle_points(radius, n)[:, :2]
    step = max(n // max(verticals, 1), 1)
    return prism(outline, 0.0, height, layer, verticals=list(range(0, n, step))[:verticals])


def stadium_outline(length: float, radius_start: float, radius_end: float, n: int = 10) -> NDArray[np.float64]:
    """Outline (K, 2) of a link: half-discs about (0, 0) and (length, 0) joined by tangent lines."""
    back = np.linspace(math.pi / 2, 3 * math.pi / 2, n)
    front = np.linspace(-math.pi / 2, math.pi / 2, n)
    start = np.column_stack([radius_start * np.cos(back), radius_start * np.sin(back)])
    end = np.column_stack([length + radius_end * np.cos(front), radius_end * np.sin(front)])
    return np.vstack([start, end])


def floor_grid(extent: float, spacing: float, layer: int) -> Geometry:
    """Lines on z = 0 every ``spacing`` m over ``[-extent, extent]²`` (the axis lines left out)."""
    n = max(int(math.floor(extent / spacing + 1e-9)), 0)
    ticks = np.array([i * spacing for i in range(-n, n + 1) if i != 0])
    if ticks.size == 0:
        return Geometry.empty()
    m = len(ticks)
    e = extent
    xs = np.column_stack([ticks, np.full(m, -e), np.zeros(m), ticks, np.full(m, e), np.zeros(m)])
    ys = np.column_stack([np.full(m, -e), ticks, np.zeros(m), np.full(m, e), ticks, np.zeros(m)])
    ends = np.vstack([xs, ys]).reshape(-1, 3)
    edges = np.arange(len(ends), dtype=np.int32).reshape(-1, 2)
    return Geometry.from_edges(ends, edges, layer)


def cross(point: ArrayLike, size: float, layer: int) -> Geometry:
    """A small 3-D cross (three axis-parallel strokes) marking ``point``."""
    p = np.asarray(point, dtype=float).reshape(3)
    d = size / 2
    offsets = np.array([[d, 0, 0], [-d, 0, 0], [0, d, 0], [0, -d, 0], [0, 0, d], [0, 0, -d]])
    return Geometry.from_edges(p + offsets, [[0, 1], [2, 3], [4, 5]], layer)

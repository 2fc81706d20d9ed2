"""One frame from a scene and a camera: project, thin the long chains, clip, rasterize.

The hot path writes into a :class:`~scara_tui.graphics.raster.Workspace` owned by the
:class:`Renderer`, so a frame allocates little; see ``benchmarks/bench_render.py``.
"""

from __future__ import annotations

from typing import Literal, Sequence

import numpy as np
from numpy.typing import NDArray

from .camera import Camera
from .clipping import clip_near, clip_rectangle
from .projection import DEFAULT_CELL_ASPECT, NEAR, Viewport, eye_to_screen, view_matrix
from .raster import Frame, Label, Workspace, empty_frame, rasterize_ascii, rasterize_braille
from .scene import Scene, SceneLabel
from .shapes import Geometry

Mode = Literal["braille", "ascii"]
MODES = ("braille", "ascii")


def project_geometry(parts: Geometry | Sequence[Geometry], camera: Camera, viewport: Viewport,
                     work: Workspace | None = None, exact_chains: bool = True
                     ) -> tuple[NDArray[np.float64], NDArray[np.uint8]]:
    """Project geometry to the viewport: transform, thin chains, clip.

    Vertices are transformed once. Each chain keeps, of every run of consecutive vertices
    inside one dot, only the first and the last (the dropped segments lie inside that dot, so
    the drawing is unchanged). Only edges that cross the plane in front of the eye
    (perspective) or leave the screen are clipped; the rest go straight through.

    Parameters
    ----------
    parts : Geometry or sequence of Geometry
        Drawn together, without being merged.
    exact_chains : bool
        True keeps the first and last vertex of each run (the same dots as the full chain);
        False keeps only the first, so each chain edge spans about one dot and has a clear
        direction (used for ASCII, where the character follows the direction).

    Returns
    -------
    screen : ndarray, shape (M, 4)
        (x0, y0, x1, y1) in dots inside the viewport (may be a view into ``work``).
    layers : ndarray of uint8, shape (M,)
    """
    parts = [parts] if isinstance(parts, Geometry) else list(parts)
    n_vert = sum(len(p.vertices) for p in parts)
    if viewport.width <= 0 or viewport.height <= 0 or n_vert == 0:
        return np.empty((0, 4)), np.empty(0, dtype=np.uint8)
    work = work or Workspace()
    a = view_matrix(camera)
    w, h = float(viewport.width), float(viewport.height)
    perspective = camera.projection == "perspective"

    # ---- vertices: eye coordinates, then dots (SX, SY)
    eye = work.get("eye", n_vert * 3, np.float64).reshape(n_vert, 3)
    offsets = []
    at = 0
    for p in parts:
        offsets.append(at)
        if len(p.vertices):
            np.matmul(p.vertices, a[:3, :3].T, out=eye[at:at + len(p.vertices)])
        at += len(p.vertices)
    eye += a[:3, 3]
    sx, sy = work.get("sx", n_vert, np.float64), work.get("sy", n_vert, np.float64)
    focal = camera.D * viewport.focal_unit
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if perspective:
            np.divide(focal, eye[:, 2], out=sy)
            np.multiply(eye[:, 0], sy, out=sx)
            np.multiply(eye[:, 1], sy, out=sy)
        else:
            np.multiply(eye[:, 0], focal / camera.rho, out=sx)
            np.multiply(eye[:, 1], focal / camera.rho, out=sy)
        sx *= 1.0 / viewport.dot_width
        sx += w / 2.0
        sy *= 1.0 / viewport.dot_height
        sy += h / 2.0
        front = eye[:, 2] >= NEAR if perspective else None

    # ---- edges: explicit ones, then the thinned chains
    chain_edges = [_thinned_chain(start + off, stop + off, sx, sy, front, w, h, exact_chains)
                   for p, off in zip(parts, offsets) for start, stop, _ in p.chains]
    chain_layers = [layer for p in parts for _, _, layer in p.chains]
    n_edge = sum(len(p.edges) for p in parts) + sum(len(c) - 1 for c in chain_edges if len(c) > 1)
    if n_edge == 0:
        return np.empty((0, 4)), np.empty(0, dtype=np.uint8)
    e0, e1 = work.get("e0", n_edge, np.int32), work.get("e1", n_edge, np.int32)
    layers = work.get("layers", n_edge, np.uint8)
    at = 0
    for p, off in zip(parts, offsets):
        n = len(p.edges)
        if n:
            np.add(p.edges[:, 0], off, out=e0[at:at + n])
            np.add(p.edges[:, 1], off, out=e1[at:at + n])
            layers[at:at + n] = p.layers
            at += n
    for kept, layer in zip(chain_edges, chain_layers):
        n = len(kept) - 1
        if n > 0:
            e0[at:at + n] = kept[:-1]
            e1[at:at + n] = kept[1:]
            layers[at:at + n] = layer
            at += n
    rows = work.get("screen", 4 * n_edge, np.float64).reshape(4, n_edge)
    for row, coord, end in ((0, sx, e0), (1, sy, e0), (2, sx, e1), (3, sy, e1)):
        np.take(coord, end, out=rows[row], mode="clip")
    screen = rows.T
    with np.errstate(invalid="ignore"):
        ok = (rows[0] >= 0.0) & (rows[0] < w) & (rows[2] >= 0.0) & (rows[2] < w)
        ok &= (rows[1] >= 0.0) & (rows[1] < h) & (rows[3] >= 0.0) & (rows[3] < h)
    if perspective:
        f0, f1 = front[e0], front[e1]
        ok &= f0 & f1
    if ok.all():
        return screen, layers

    # ---- clip the few edges that need it, written back in place
    valid = ok
    if perspective:
        offscreen = np.flatnonzero(~ok & f0 & f1)
        crossing = np.flatnonzero(f0 != f1)
        if crossing.size:
            seg = np.stack([eye[e0[crossing]], eye[e1[crossing]]], axis=1)
            cut, keep = clip_near(seg, NEAR)
            near_xy = eye_to_screen(cut, camera, viewport).reshape(-1, 4)
            clipped, cindex = clip_rectangle(near_xy, crossing[keep], w, h)
            rows[:, cindex] = clipped.T
            valid[cindex] = True
    else:
        offscreen = np.flatnonzero(~ok)
    if offscreen.size:
        clipped, cindex = clip_rectangle(screen[offscreen], offscreen, w, h)
        rows[:, cindex] = clipped.T
        valid[cindex] = True
    if valid.all():
        return screen, layers
    return np.ascontiguousarray(rows[:, valid]).T, layers[valid]


def _thinned_chain(start: int, stop: int, sx: NDArray[np.float64], sy: NDArray[np.float64],
                   front: NDArray[np.bool_] | None, w: float, h: float, exact: bool) -> NDArray[np.int32]:
    """Vertex indices kept of the chain ``start:stop`` (see :func:`project_geometry`)."""
    if stop - start <= 2:
        return np.arange(start, stop, dtype=np.int32)
    x, y = sx[start:stop], sy[start:stop]
    with np.errstate(invalid="ignore"):
        ok = (x >= 0) & (x < w) & (y >= 0) & (y < h)
    if front is not None:
        ok &= front[start:stop]
    key = y.astype(np.int64, copy=True) if ok.all() else np.where(ok, y, 0).astype(np.int64)
    key *= int(w)
    key += np.where(ok, x, 0).astype(np.int64) if not ok.all() else x.astype(np.int64)
    bad = np.flatnonzero(~ok)
    key[bad] = -1 - bad  # never equal to a neighbour's
    same = key[1:] == key[:-1]
    drop = np.zeros(stop - start, dtype=bool)
    drop[1:-1] = same[:-1] & same[1:] if exact else same[:-1]
    return (np.flatnonzero(~drop) + start).astype(np.int32)


class Renderer:
    """Draws frames, reusing its scratch memory from one frame to the next.

    Parameters
    ----------
    cell_aspect : float
        A terminal cell's height divided by its width (2.0 for most fonts).
    """

    def __init__(self, cell_aspect: float = DEFAULT_CELL_ASPECT) -> None:
        self.cell_aspect = cell_aspect
        self._work = Workspace()

    def viewport(self, cols: int, rows: int, mode: Mode = "braille") -> Viewport:
        return Viewport.for_cells(cols, rows, mode, self.cell_aspect)

    def render(self, geometry: Geometry | Sequence[Geometry], camera: Camera, cols: int, rows: int,
               mode: Mode = "braille", labels: Sequence[SceneLabel] = ()) -> Frame:
        """A frame of ``cols`` x ``rows`` cells of ``geometry`` seen by ``camera``."""
        if mode not in MODES:
            raise ValueError(f"mode must be 'braille' or 'ascii', not {mode!r}")
        cols, rows = max(int(cols), 0), max(int(rows), 0)
        if cols == 0 or rows == 0:
            return empty_frame(cols, rows)
        vp = self.viewport(cols, rows, mode)
        screen, layers = project_geometry(geometry, camera, vp, self._work, exact_chains=mode == "braille")
        placed = _place(labels, camera, vp)
        if mode == "braille":
            return rasterize_braille(screen, layers, cols, rows, placed, work=self._work)
        return rasterize_ascii(screen, layers, cols, rows, placed, vp.dot_width, vp.dot_height, work=self._work)

    def render_scene(self, scene: Scene, camera: Camera, cols: int, rows: int, mode: Mode = "braille") -> Frame:
        """A frame of the scene's geometry and labels."""
        return self.render(scene.parts(), camera, cols, rows, mode, scene.labels())


def _place(labels: Sequence[SceneLabel], camera: Camera, vp: Viewport) -> list[Label]:
    if not labels:
        return []
    pts = np.array([lab.point for lab in labels], dtype=float)
    a = view_matrix(camera)
    eye = pts @ a[:3, :3].T + a[:3, 3]
    xy = eye_to_screen(eye, camera, vp)
    out = []
    for lab, (x, y), z in zip(labels, xy, eye[:, 2]):
        if camera.projection == "perspective" and not z >= NEAR:
            continue
        if np.isfinite(x) and np.isfinite(y) and 0 <= x < vp.width and 0 <= y < vp.height:
            out.append(Label(float(x), float(y), lab.text, lab.layer))
    return out


def render_frame(scene: Scene, camera: Camera, cols: int, rows: int, mode: Mode = "braille",
                 cell_aspect: float = DEFAULT_CELL_ASPECT) -> Frame:
    """One-off convenience: :meth:`Renderer.render_scene` with a fresh renderer."""
    return Renderer(cell_aspect).render_scene(scene, camera, cols, rows, mode)

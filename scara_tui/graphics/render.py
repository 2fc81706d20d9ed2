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
from .scene import Detail, Scene, SceneLabel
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
    w, h = float(viewport.width), float(viewport.height)
    perspective = camera.projection == "perspective"

    # ---- vertices: eye coordinates with Xe, Ye pre-scaled to dots, then SX, SY
    focal = camera.D * viewport.focal_unit
    if not perspective:
        focal /= camera.rho
    a = np.array(view_matrix(camera))
    a[0] *= focal / viewport.dot_width
    a[1] *= focal / viewport.dot_height
    # Eye coordinates as three contiguous rows (3, V): far cheaper than (V, 3) here.
    eye = work.get("eye", n_vert * 3, np.float64).reshape(3, n_vert)
    offsets = []
    at = 0
    for p in parts:
        offsets.append(at)
        n = len(p.vertices)
        if n:
            np.matmul(a[:3, :3], p.vertices_t, out=eye[:, at:at + n])
        at += n
    for k in range(3):
        eye[k] += a[k, 3]
    sx, sy = work.get("sx", n_vert, np.float64), work.get("sy", n_vert, np.float64)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if perspective:
            np.divide(1.0, eye[2], out=sy)
            np.multiply(eye[0], sy, out=sx)
            np.multiply(eye[1], sy, out=sy)
            sx += w / 2.0
            sy += h / 2.0
        else:
            np.add(eye[0], w / 2.0, out=sx)
            np.add(eye[1], h / 2.0, out=sy)
        # on screen (and in front of the eye): drawn as they are
        ok_v = (sx >= 0.0) & (sx < w) & (sy >= 0.0) & (sy < h)
        if perspective:
            front = eye[2] >= NEAR
            ok_v &= front

    # ---- edges: explicit ones, then the thinned chains
    chain_edges = [_thinned_chains(p.chains, off, sx, sy, ok_v, w, exact_chains)
                   for p, off in zip(parts, offsets) if p.chains]
    n_edge = sum(len(p.edges) for p in parts) + sum(len(c[0]) for c in chain_edges)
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
    for c0, c1, clayers in chain_edges:
        n = len(c0)
        e0[at:at + n] = c0
        e1[at:at + n] = c1
        layers[at:at + n] = clayers
        at += n
    rows = work.get("screen", 4 * n_edge, np.float64).reshape(4, n_edge)
    for row, coord, end in ((0, sx, e0), (1, sy, e0), (2, sx, e1), (3, sy, e1)):
        np.take(coord, end, out=rows[row], mode="clip")
    screen = rows.T
    ok = ok_v[e0]
    ok &= ok_v[e1]
    if ok.all():
        return screen, layers

    # ---- clip the few edges that need it, written back in place
    valid = ok
    if perspective:
        f0, f1 = front[e0], front[e1]
        offscreen = np.flatnonzero(~ok & f0 & f1)
        crossing = np.flatnonzero(f0 != f1)
        if crossing.size:
            seg = np.stack([eye[:, e0[crossing]].T, eye[:, e1[crossing]].T], axis=1)
            cut, keep = clip_near(seg, NEAR)
            near_xy = (cut[:, :, :2] / cut[:, :, 2:] + (w / 2.0, h / 2.0)).reshape(-1, 4)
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


def _thinned_chains(chains: Sequence[tuple[int, int, int]], offset: int, sx: NDArray[np.float64],
                    sy: NDArray[np.float64], ok_v: NDArray[np.bool_], w: float, exact: bool
                    ) -> tuple[NDArray[np.int32], NDArray[np.int32], NDArray[np.uint8]]:
    """Edges (e0, e1, layers) of one part's chains after thinning (see :func:`project_geometry`).

    The chains are processed in one pass over the vertex range they cover; a chain's first and
    last vertices are always kept and no edge joins two chains.
    """
    chains = sorted(chains)
    lo, hi = chains[0][0] + offset, chains[-1][1] + offset
    key = np.floor(sy[lo:hi])
    key *= w
    key += np.floor(sx[lo:hi])
    key[~ok_v[lo:hi]] = np.nan          # off screen or behind the eye: equal to nothing
    same = key[1:] == key[:-1]
    starts = np.array([c[0] + offset - lo for c in chains[1:]], dtype=np.intp)
    if starts.size:
        same[starts - 1] = False
        same[np.array([c[1] + offset - lo - 1 for c in chains[:-1]])] = False
    drop = np.zeros(hi - lo, dtype=bool)
    drop[1:-1] = same[:-1] & same[1:] if exact else same[:-1]
    for (_, end, _), (begin, _, _) in zip(chains[:-1], chains[1:]):
        drop[end + offset - lo:begin + offset - lo] = True   # vertices between chains: in none
    kept = np.flatnonzero(~drop).astype(np.int32)
    e0, e1 = kept[:-1], kept[1:]
    if starts.size:
        # the edge ending at a chain's first vertex would join it to the previous chain
        join = np.searchsorted(e1, starts)
        keep = np.ones(len(e1), dtype=bool)
        keep[join[join < len(e1)]] = False
        e0, e1 = e0[keep], e1[keep]
    first = np.array([c[0] + offset - lo for c in chains])
    layers = np.array([c[2] for c in chains], dtype=np.uint8)[np.searchsorted(first, e0, side="right") - 1]
    return e0 + np.int32(lo), e1 + np.int32(lo), layers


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
        """A frame of the scene's geometry and labels, the robot's detail chosen for the picture's
        scale (:meth:`~scara_tui.graphics.scene.Detail.for_view`)."""
        detail = Detail.for_view(camera, self.viewport(max(int(cols), 0), max(int(rows), 0), mode))
        return self.render(scene.parts(detail), camera, cols, rows, mode, scene.labels())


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

"""One frame from a scene and a camera: project, thin the long chains, clip, rasterize.

The hot path writes into a :class:`~scara_tui.graphics.raster.Workspace` owned by the
:class:`Renderer`, so a frame allocates little; see ``benchmarks/bench_render.py``.
"""

from __future__ import annotations

from typing import Literal, Sequence

import numpy as np
from numpy.typing import NDArray

from scara_tui.graphics.camera import Camera
from scara_tui.graphics.clipping import clip_near, clip_rectangle
from scara_tui.graphics.projection import DEFAULT_CELL_ASPECT, NEAR, Viewport, eye_to_screen, view_matrix
from scara_tui.graphics.raster import Frame, Label, Workspace, empty_frame, rasterize_ascii, rasterize_braille
from scara_tui.graphics.scene import Detail, Scene, SceneLabel
from scara_tui.graphics.shapes import Geometry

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
    if work is not None and len(parts) > 1 and not len(parts[-1].edges):
        return _reusing_last_part(parts, camera, viewport, work, exact_chains)
    return _project(parts, camera, viewport, work or Workspace(), exact_chains)


def _reusing_last_part(parts: list[Geometry], camera: Camera, viewport: Viewport, work: Workspace,
                       exact_chains: bool) -> tuple[NDArray[np.float64], NDArray[np.uint8]]:
    """:func:`project_geometry` of ``parts``, the last of which (chains only, such as a trace) is
    projected once for as long as the camera, the viewport and that part stay the same.

    Edges are projected independently of each other, and the last part's come last either way,
    so the result is the same as projecting all the parts together.
    """
    view = (camera, viewport, exact_chains)
    memo = work.memo
    if memo.get("view") != view:
        memo["view"], memo["last_part"], memo["last_result"] = view, None, None
        return _project(parts, camera, viewport, work, exact_chains)
    last = parts[-1]
    if memo.get("last_part") is not last:
        screen, layers = _project([last], camera, viewport, work, exact_chains)
        memo["last_part"], memo["last_result"] = last, (screen.T.copy(), layers.copy())
    tail_rows, tail_layers = memo["last_result"]  # type: ignore[misc]
    head, head_layers = _project(parts[:-1], camera, viewport, work, exact_chains)
    n_head, n_tail = len(head), len(tail_layers)
    rows = work.get("joined", 4 * (n_head + n_tail), np.float64).reshape(4, n_head + n_tail)
    rows[:, :n_head] = head.T
    rows[:, n_head:] = tail_rows
    layers = work.get("joined_layers", n_head + n_tail, np.uint8)
    layers[:n_head] = head_layers
    layers[n_head:] = tail_layers
    return rows.T, layers


def _project(parts: list[Geometry], camera: Camera, viewport: Viewport, work: Workspace,
             exact_chains: bool) -> tuple[NDArray[np.float64], NDArray[np.uint8]]:
    n_vert = sum(len(p.vertices) for p in parts)
    if viewport.width <= 0 or viewport.height <= 0 or n_vert == 0:
        return np.empty((0, 4)), np.empty(0, dtype=np.uint8)
    w, h = float(viewport.width), float(viewport.height)
    perspective = camera.projection == "perspective"

    # ---- vertices: eye coordinates with Xe, Ye pre-scaled to dots, then SX, SY
    focal = camera.D * viewport.focal_unit
    if not perspective:
        focal /= camera.rho
    a = view_matrix(camera)[:3] * np.array([[focal / viewport.dot_width], [focal / viewport.dot_height], [1.0]])
    # Eye coordinates as three contiguous rows (3, V): far cheaper than (V, 3) here.
    eye = work.get("eye", n_vert * 3, np.float64).reshape(3, n_vert)
    offsets = []
    at = 0
    for p in parts:
        offsets.append(at)
        n = len(p.vertices)
        if n:
            np.matmul(a[:, :3], p.vertices_t, out=eye[:, at:at + n])
        at += n
    eye += a[:, 3:]
    # SX and SY as two rows (2, V)
    sxy = work.get("sxy", n_vert * 2, np.float64).reshape(2, n_vert)
    sx, sy = sxy
    centre = np.array([[w / 2.0], [h / 2.0]])
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if perspective:
            inverse_depth = work.get("inverse_depth", n_vert, np.float64)
            np.divide(1.0, eye[2], out=inverse_depth)
            np.multiply(eye[:2], inverse_depth, out=sxy)
            sxy += centre
        else:
            np.add(eye[:2], centre, out=sxy)
        # on screen (and in front of the eye): drawn as they are
        inside = sxy >= 0.0
        inside &= sxy < centre * 2.0
        ok_v = inside[0] & inside[1]
        if perspective:
            front = eye[2] >= NEAR
            ok_v &= front

    # ---- edges: explicit ones, then the thinned chains
    chain_edges = [_thinned_chains(p.chains, off, sx, sy, ok_v, w, exact_chains, work)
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
    np.take(sxy, e0, axis=1, out=rows[:2], mode="clip")
    np.take(sxy, e1, axis=1, out=rows[2:], mode="clip")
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
                    sy: NDArray[np.float64], ok_v: NDArray[np.bool_], w: float, exact: bool,
                    work: Workspace) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.uint8]]:
    """Edges (e0, e1, layers) of one part's chains after thinning (see :func:`project_geometry`).

    The chains are processed in one pass over the vertex range they cover; a chain's first and
    last vertices are always kept and no edge joins two chains.
    """
    plan = _chain_plan(tuple(chains), offset, work)
    lo, hi = plan.lo, plan.hi
    # Each vertex's dot as one number; off screen or behind the eye: NaN, equal to nothing.
    key = work.get("chain_key", hi - lo, np.float64)
    np.floor(sy[lo:hi], out=key)
    key *= w
    fx = work.get("chain_fx", hi - lo, np.float64)
    np.floor(sx[lo:hi], out=fx)
    key += fx
    np.copyto(key, np.nan, where=~ok_v[lo:hi])
    differ = work.get("chain_differ", hi - lo - 1, np.bool_)
    np.not_equal(key[1:], key[:-1], out=differ)
    if plan.cuts.size:
        differ[plan.cuts] = True
    keep = work.get("chain_keep", hi - lo, np.bool_)
    keep[0] = keep[-1] = True
    if exact:
        np.logical_or(differ[:-1], differ[1:], out=keep[1:-1])
    else:
        keep[1:-1] = differ[:-1]
    if plan.gaps is not None:
        keep[plan.gaps] = False
    kept = np.flatnonzero(keep)
    kept += lo
    if len(plan.starts) == 0:
        e0, e1 = kept[:-1], kept[1:]
        return e0, e1, np.full(len(e0), plan.layers[0], dtype=np.uint8)
    # The edge ending at a chain's first vertex would join it to the previous chain.
    at = [0, *np.searchsorted(kept, plan.starts).tolist(), len(kept)]
    e0 = np.concatenate([kept[i:j - 1] for i, j in zip(at[:-1], at[1:])])
    e1 = np.concatenate([kept[i + 1:j] for i, j in zip(at[:-1], at[1:])])
    counts = [j - i - 1 for i, j in zip(at[:-1], at[1:])]
    return e0, e1, np.repeat(plan.layers, counts)


class _ChainPlan:
    """What thinning needs of a part's chains that does not depend on the camera."""

    def __init__(self, chains: tuple[tuple[int, int, int], ...], offset: int) -> None:
        chains = tuple(sorted(chains))
        self.lo, self.hi = chains[0][0] + offset, chains[-1][1] + offset
        rel = [(a + offset - self.lo, b + offset - self.lo) for a, b, _ in chains]
        #: Absolute first vertices of the chains after the first.
        self.starts = np.array([a + self.lo for a, _ in rel[1:]], dtype=np.intp)
        #: Neighbour comparisons forced to "differ": into a chain's first vertex, out of its last.
        self.cuts = np.array([a - 1 for a, _ in rel[1:]] + [b - 1 for _, b in rel[:-1]], dtype=np.intp)
        gaps = np.concatenate([np.arange(end, begin) for (_, end), (begin, _) in zip(rel[:-1], rel[1:])]
                              or [np.empty(0)]).astype(np.intp)
        #: Vertices between chains (in none).
        self.gaps = gaps if gaps.size else None
        self.layers = np.array([c[2] for c in chains], dtype=np.uint8)


def _chain_plan(chains: tuple[tuple[int, int, int], ...], offset: int, work: Workspace) -> _ChainPlan:
    plans = work.memo.setdefault("chain_plans", {})
    plan = plans.get((chains, offset))
    if plan is None:
        if len(plans) > 64:
            plans.clear()
        plan = plans[(chains, offset)] = _ChainPlan(chains, offset)
    return plan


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

"""One frame from a scene and a camera: project, clip, rasterize (Braille or ASCII)."""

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


def project_geometry(geometry: Geometry, camera: Camera, viewport: Viewport
                     ) -> tuple[NDArray[np.float64], NDArray[np.uint8]]:
    """Project a geometry's edges and clip them to the viewport.

    Vertices are transformed once; only the edges that cross the plane in front of the eye
    are cut there (perspective only).

    Returns
    -------
    screen : ndarray, shape (M, 4)
        (x0, y0, x1, y1) in dots inside the viewport.
    layers : ndarray of uint8, shape (M,)
    """
    if viewport.width <= 0 or viewport.height <= 0 or len(geometry.edges) == 0:
        return np.empty((0, 4)), np.empty(0, dtype=np.uint8)
    a = view_matrix(camera)
    eye = geometry.vertices @ a[:3, :3].T + a[:3, 3]
    xy = eye_to_screen(eye, camera, viewport)
    e0, e1 = geometry.edges[:, 0], geometry.edges[:, 1]
    layers = geometry.layers
    if camera.projection == "perspective":
        front = eye[:, 2] >= NEAR
        f0, f1 = front[e0], front[e1]
        both = f0 & f1
        screen = np.concatenate([xy[e0[both]], xy[e1[both]]], axis=1)
        index = np.flatnonzero(both)
        crossing = np.flatnonzero(f0 != f1)
        if crossing.size:
            seg = np.stack([eye[e0[crossing]], eye[e1[crossing]]], axis=1)
            cut, keep = clip_near(seg, NEAR)
            screen = np.concatenate([screen, eye_to_screen(cut, camera, viewport).reshape(-1, 4)])
            index = np.concatenate([index, crossing[keep]])
    else:
        screen = np.concatenate([xy[e0], xy[e1]], axis=1)
        index = np.arange(len(e0))
    w, h = float(viewport.width), float(viewport.height)
    inside = np.all(np.isfinite(screen), axis=1)
    inside &= (screen[:, 0::2].min(axis=1) >= 0.0) & (screen[:, 1::2].min(axis=1) >= 0.0)
    inside &= (screen[:, 0::2].max(axis=1) < w) & (screen[:, 1::2].max(axis=1) < h)
    if inside.all():
        return screen, layers[index]
    clipped, cindex = clip_rectangle(screen[~inside], index[~inside], w, h)
    return np.concatenate([screen[inside], clipped]), layers[np.concatenate([index[inside], cindex])]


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

    def render(self, geometry: Geometry, camera: Camera, cols: int, rows: int, mode: Mode = "braille",
               labels: Sequence[SceneLabel] = ()) -> Frame:
        """A frame of ``cols`` x ``rows`` cells of ``geometry`` seen by ``camera``."""
        if mode not in MODES:
            raise ValueError(f"mode must be 'braille' or 'ascii', not {mode!r}")
        cols, rows = max(int(cols), 0), max(int(rows), 0)
        if cols == 0 or rows == 0:
            return empty_frame(cols, rows)
        vp = self.viewport(cols, rows, mode)
        screen, layers = project_geometry(geometry, camera, vp)
        placed = self._labels(labels, camera, vp)
        if mode == "braille":
            return rasterize_braille(screen, layers, cols, rows, placed, work=self._work)
        return rasterize_ascii(screen, layers, cols, rows, placed, vp.dot_width, vp.dot_height, work=self._work)

    def render_scene(self, scene: Scene, camera: Camera, cols: int, rows: int, mode: Mode = "braille") -> Frame:
        """A frame of the scene's geometry and labels."""
        return self.render(scene.geometry(), camera, cols, rows, mode, scene.labels())

    @staticmethod
    def _labels(labels: Sequence[SceneLabel], camera: Camera, vp: Viewport) -> list[Label]:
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

"""World → eye → screen: the seed's viewing transform (eq. 1-2) and perspective (§2.2).

Derivation (tested in tests/graphics/test_gfx_projection.py, not copied from the paper)
--------------------------------------------------------------------------------------
The eye sits at ``E = T + ρ·b`` with ``b = (cosφ cosθ, cosφ sinθ, sinφ)`` (φ = elevation) and
looks at the target T. The eye frame is right-handed with

* ``Xe = (-sinθ, cosθ, 0)``: screen right (horizontal, so the world's z stays vertical);
* ``Ze = -b``: the line of sight, pointing from the eye into the scene;
* ``Ye = Ze × Xe = (sinφ cosθ, sinφ sinθ, -cosφ)``: screen *down*, like the rows of a screen.

``Ve = A·Vw`` with the rows of A's rotation being Xe, Ye, Ze and its translation ``-R·E``.
With T at the origin this is exactly the seed's eq. (2) once its φ is read as the polar angle
from the zenith (``φ_seed = 90° - φ``): the printed matrix is right for that reading
(:func:`seed_matrix` reproduces it literally). Because Xe does not depend on φ, the frame is
defined everywhere, including straight down (φ = 90°) and straight up (φ = -90°).

Perspective: ``SX = f·Xe/Ze + W/2``, ``SY = f·Ye/Ze + H/2`` (the seed's formula) with the
focal length ``f = D·s``, s being half the viewport's smaller side, and SX, SY converted from
physical units to dots by the dot's width and height, so a circle stays round whatever the
terminal's cell shape. Orthographic: ``Ze`` is replaced by ρ.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from scara_tui.graphics.camera import Camera
from scara_tui.graphics.clipping import clip_near, clip_rectangle

#: Height of a terminal cell divided by its width for common monospace fonts.
DEFAULT_CELL_ASPECT = 2.0
#: Segments closer to the eye than this (m) are cut at this plane.
NEAR = 1e-3


def view_matrix(camera: Camera) -> NDArray[np.float64]:
    """The 4x4 world-to-eye matrix A of eq. (1) (rows Xe, Ye, Ze; see above), shape (4, 4).

    Computed once per camera and cached (read-only).
    """
    return camera.matrix


def seed_matrix(theta: float, phi_polar: float, rho: float) -> NDArray[np.float64]:
    """The seed's eq. (2) exactly as printed (φ is its polar angle from the zenith), (4, 4)."""
    st, ct = math.sin(theta), math.cos(theta)
    sp, cp = math.sin(phi_polar), math.cos(phi_polar)
    return np.array([
        [-st, ct, 0.0, 0.0],
        [ct * cp, st * cp, -sp, 0.0],
        [-ct * sp, -st * sp, -cp, rho],
        [0.0, 0.0, 0.0, 1.0],
    ])


@dataclass(frozen=True)
class Viewport:
    """A drawing surface measured in dots.

    Attributes
    ----------
    width, height : int
        Dots across and down (Braille: 2 and 4 per cell; ASCII: 1 per cell).
    dot_width, dot_height : float
        A dot's size in units of a cell's width (Braille 0.5 and aspect/4; ASCII 1 and aspect).
    """

    width: int
    height: int
    dot_width: float
    dot_height: float

    @classmethod
    def for_cells(cls, cols: int, rows: int, mode: str = "braille",
                  cell_aspect: float = DEFAULT_CELL_ASPECT) -> "Viewport":
        """The viewport of ``cols`` x ``rows`` terminal cells in ``"braille"`` or ``"ascii"``."""
        cols, rows = max(int(cols), 0), max(int(rows), 0)
        aspect = float(cell_aspect) if math.isfinite(cell_aspect) and cell_aspect > 0 else DEFAULT_CELL_ASPECT
        if mode == "braille":
            return cls(cols * 2, rows * 4, 0.5, aspect / 4.0)
        if mode == "ascii":
            return cls(cols, rows, 1.0, aspect)
        raise ValueError(f"mode must be 'braille' or 'ascii', not {mode!r}")

    @property
    def focal_unit(self) -> float:
        """Half the smaller side in cell-width units (the length that D multiplies)."""
        return 0.5 * min(self.width * self.dot_width, self.height * self.dot_height)


def to_eye(points: ArrayLike, camera: Camera) -> NDArray[np.float64]:
    """World points (..., 3) in m to eye coordinates (..., 3) in m."""
    a = view_matrix(camera)
    p = np.asarray(points, dtype=float)
    return p @ a[:3, :3].T + a[:3, 3]


def eye_to_screen(eye: ArrayLike, camera: Camera, viewport: Viewport) -> NDArray[np.float64]:
    """Eye coordinates (..., 3) to continuous dot coordinates (..., 2) (SX, SY).

    Points on or behind the eye plane give non-finite values in perspective; clip first.
    """
    e = np.asarray(eye, dtype=float)
    f = camera.D * viewport.focal_unit
    if camera.projection == "perspective":
        with np.errstate(divide="ignore", invalid="ignore"):
            scale = f / e[..., 2]
    else:
        scale = np.full(e.shape[:-1], f / camera.rho)
    out = np.empty(e.shape[:-1] + (2,))
    out[..., 0] = e[..., 0] * scale / viewport.dot_width + viewport.width / 2.0
    out[..., 1] = e[..., 1] * scale / viewport.dot_height + viewport.height / 2.0
    return out


def project_points(points: ArrayLike, camera: Camera, viewport: Viewport) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """World points (N, 3) to dots (N, 2) and a mask of those in front of the eye and on screen."""
    eye = to_eye(points, camera)
    xy = eye_to_screen(eye, camera, viewport)
    ok = np.all(np.isfinite(xy), axis=-1)
    if camera.projection == "perspective":
        ok &= eye[..., 2] >= NEAR
    ok &= (xy[..., 0] >= 0) & (xy[..., 0] < viewport.width) & (xy[..., 1] >= 0) & (xy[..., 1] < viewport.height)
    return xy, ok


def project_segments(segments: ArrayLike, camera: Camera, viewport: Viewport) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """Project and clip world segments to the viewport.

    Parameters
    ----------
    segments : array_like, shape (N, 2, 3)
        Segment end points in world coordinates (m).

    Returns
    -------
    screen : ndarray, shape (M, 4)
        (x0, y0, x1, y1) in dots, every point inside ``[0, width) x [0, height)``.
    index : ndarray of intp, shape (M,)
        Which input segment each output row comes from (segments wholly off screen or behind
        the eye are left out; none is split in two, so M ≤ N).
    """
    seg = np.asarray(segments, dtype=float).reshape(-1, 2, 3)
    index = np.arange(seg.shape[0])
    if viewport.width <= 0 or viewport.height <= 0 or seg.shape[0] == 0:
        return np.empty((0, 4)), index[:0]
    a = view_matrix(camera)
    eye = seg @ a[:3, :3].T + a[:3, 3]
    if camera.projection == "perspective":
        eye, keep = clip_near(eye, NEAR)
        index = index[keep]
    xy = eye_to_screen(eye, camera, viewport).reshape(-1, 4)
    return clip_rectangle(xy, index, float(viewport.width), float(viewport.height))

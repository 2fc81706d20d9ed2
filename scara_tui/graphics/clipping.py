"""Segment clipping: against the plane just in front of the eye, and against the screen.

Both are vectorised over all segments. A segment partly outside is shortened to the part
inside (never wrapped around, never dropped whole); a segment wholly outside, or with a
non-finite coordinate, is left out.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

#: Dots are the half-open squares [i, i+1); the right and bottom edges stay this far inside.
EDGE = 1e-6


def clip_near(eye: NDArray[np.float64], near: float) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Cut eye-space segments at the plane ``Ze = near`` (keep the side ``Ze ≥ near``).

    Parameters
    ----------
    eye : ndarray, shape (N, 2, 3)
        Segment end points in eye coordinates (m); the eye looks along +Ze.
    near : float
        Distance (m) of the clipping plane in front of the eye, > 0.

    Returns
    -------
    clipped : ndarray, shape (M, 2, 3)
        The kept segments, each end point with ``Ze ≥ near``.
    keep : ndarray of bool, shape (N,)
        Which input segments are (partly) in front.
    """
    eye = np.asarray(eye, dtype=float)
    finite = np.all(np.isfinite(eye), axis=(1, 2))
    z0, z1 = eye[:, 0, 2], eye[:, 1, 2]
    with np.errstate(invalid="ignore"):
        front0, front1 = z0 >= near, z1 >= near
    keep = finite & (front0 | front1)
    out = eye[keep].copy()
    f0, f1 = front0[keep], front1[keep]
    cut = f0 != f1
    if np.any(cut):
        p0, p1 = out[cut, 0], out[cut, 1]
        t = (near - p0[:, 2]) / (p1[:, 2] - p0[:, 2])
        hit = p0 + t[:, None] * (p1 - p0)
        hit[:, 2] = near
        behind0 = ~f0[cut]
        p0[behind0] = hit[behind0]
        p1[~behind0] = hit[~behind0]
        out[cut, 0], out[cut, 1] = p0, p1
    return out, keep


def clip_rectangle(xy: NDArray[np.float64], index: NDArray[np.intp], width: float,
                   height: float) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """Liang-Barsky clipping of 2-D segments to ``[0, width) x [0, height)``.

    Parameters
    ----------
    xy : ndarray, shape (N, 4)
        (x0, y0, x1, y1) in dots.
    index : ndarray of intp, shape (N,)
        A tag per segment, returned for the kept ones.
    width, height : float
        The rectangle's size in dots.

    Returns
    -------
    clipped : ndarray, shape (M, 4)
    index : ndarray, shape (M,)
    """
    xy = np.asarray(xy, dtype=float).reshape(-1, 4)
    x_max, y_max = width - EDGE, height - EDGE
    x0, y0, x1, y1 = xy.T
    dx, dy = x1 - x0, y1 - y0
    # The four borders at once: the segment P0 + t·d is inside border k where p_k·t ≤ q_k.
    p = np.array((-dx, dx, -dy, dy))
    q = np.array((x0, x_max - x0, y0, y_max - y0))
    with np.errstate(divide="ignore", invalid="ignore"):
        t = q / p
        t_in = np.where(p < 0, t, 0.0).max(axis=0)
        t_out = np.where(p > 0, t, 1.0).min(axis=0)
        ok = (t_in <= t_out) & ~((p == 0) & (q < 0)).any(axis=0) & np.isfinite(xy).all(axis=1)
    if not ok.all():
        xy, index, t_in, t_out = xy[ok], np.asarray(index)[ok], t_in[ok], t_out[ok]
    d = xy[:, 2:] - xy[:, :2]
    out = np.concatenate([xy[:, :2] + t_in[:, None] * d, xy[:, :2] + t_out[:, None] * d], axis=1)
    np.clip(out[:, 0::2], 0.0, x_max, out=out[:, 0::2])
    np.clip(out[:, 1::2], 0.0, y_max, out=out[:, 1::2])
    return out, np.asarray(index)

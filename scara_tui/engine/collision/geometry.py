"""Exact signed distances between vertical prisms with rounded convex footprints (numba).

Every body is a vertical prism whose footprint is a *rounded convex polygon*: a core of 1
(a point), 2 (a segment) or 4 (a rectangle) vertices, grown by a radius ``r`` (the Minkowski sum
with a disc). Circles (base, quill, cylinders) are points with a radius, the link stadiums are
segments with a radius, boxes are rectangles with radius 0. For two such footprints

    sd_2d = sd_core(A, B) − r_A − r_B

exactly, outside and inside (the Minkowski difference of the cores grown by r_A + r_B), where
``sd_core`` is the Euclidean distance between disjoint cores and minus the penetration depth
(the separating-axis overlap over the edge normals) of overlapping ones. Two prisms with z
intervals [a0, a1], [b0, b1] and the vertical gap g = max(a0 − b1, b0 − a1) then have

    d = hypot(sd_2d, g)  when both are > 0,  else  max(sd_2d, g),

the exact Euclidean distance when apart, and minus the penetration depth
(min(2-D depth, z overlap)) when they overlap. The bounding-circle tests here are the cheap
lower bounds the kernel (:mod:`.kernel`) culls pairs with.
"""

from __future__ import annotations

import math
import zlib

from numba import njit

INF = math.inf


@njit(cache=True, inline="always")
def _point_segment(px, py, ax, ay, bx, by):  # pragma: no cover - compiled
    dx = bx - ax
    dy = by - ay
    length2 = dx * dx + dy * dy
    t = 0.0
    if length2 > 0.0:
        t = ((px - ax) * dx + (py - ay) * dy) / length2
        t = min(max(t, 0.0), 1.0)
    cx = ax + t * dx - px
    cy = ay + t * dy - py
    return math.sqrt(cx * cx + cy * cy)


@njit(cache=True)
def _boundary_distance(pa, ka, pb, kb):  # pragma: no cover - compiled
    """Smallest distance from a vertex of core a to core b's edges (its vertex if a point)."""
    best = INF
    edges = 1 if kb == 2 else kb
    for i in range(ka):
        px = pa[i, 0]
        py = pa[i, 1]
        if kb == 1:
            best = min(best, math.hypot(px - pb[0, 0], py - pb[0, 1]))
        else:
            for j in range(edges):
                k = (j + 1) % kb
                best = min(best, _point_segment(px, py, pb[j, 0], pb[j, 1], pb[k, 0], pb[k, 1]))
    return best


@njit(cache=True, inline="always")
def _projection(p, k, nx, ny):  # pragma: no cover - compiled
    """The interval (lo, hi) of the first k points of ``p`` projected on the axis (nx, ny)."""
    lo = INF
    hi = -INF
    for i in range(k):
        v = p[i, 0] * nx + p[i, 1] * ny
        lo = min(lo, v)
        hi = max(hi, v)
    return lo, hi


@njit(cache=True)
def _axis_gap(pa, ka, pb, kb, nx, ny):  # pragma: no cover - compiled
    lo_a, hi_a = _projection(pa, ka, nx, ny)
    lo_b, hi_b = _projection(pb, kb, nx, ny)
    return max(lo_b - hi_a, lo_a - hi_b)


@njit(cache=True)
def _max_gap(owner, ko, pa, ka, pb, kb, best):  # pragma: no cover - compiled
    """The largest separating-axis gap over ``owner``'s edge normals, starting from ``best``."""
    if ko < 2:
        return best
    edges = 1 if ko == 2 else ko
    for j in range(edges):
        k = (j + 1) % ko
        ex = owner[k, 0] - owner[j, 0]
        ey = owner[k, 1] - owner[j, 1]
        length = math.hypot(ex, ey)
        if length <= 1e-15:
            continue
        best = max(best, _axis_gap(pa, ka, pb, kb, -ey / length, ex / length))
    return best


@njit(cache=True, inline="always")
def point_core(px, py, core, k):  # pragma: no cover - compiled
    """Signed distance of a point to a core, in closed form (4 vertices: a rectangle)."""
    if k == 1:
        return math.hypot(px - core[0, 0], py - core[0, 1])
    if k == 2:
        return _point_segment(px, py, core[0, 0], core[0, 1], core[1, 0], core[1, 1])
    cx = 0.5 * (core[0, 0] + core[2, 0])
    cy = 0.5 * (core[0, 1] + core[2, 1])
    ux = 0.5 * (core[0, 0] - core[1, 0])
    uy = 0.5 * (core[0, 1] - core[1, 1])
    vx = 0.5 * (core[1, 0] - core[2, 0])
    vy = 0.5 * (core[1, 1] - core[2, 1])
    hx = math.hypot(ux, uy)
    hy = math.hypot(vx, vy)
    dx = px - cx
    dy = py - cy
    a = abs(dx * ux + dy * uy) / hx if hx > 0.0 else abs(dx * vy - dy * vx) / hy
    b = abs(dx * vx + dy * vy) / hy if hy > 0.0 else abs(dx * uy - dy * ux) / hx
    ox = a - hx
    oy = b - hy
    if ox > 0.0 or oy > 0.0:
        return math.hypot(max(ox, 0.0), max(oy, 0.0))
    return max(ox, oy)


@njit(cache=True)
def core_distance(pa, ka, pb, kb):  # pragma: no cover - compiled
    """Signed distance (m) between two convex cores: 1 (a point), 2 (a segment) or 4 vertices
    (a rectangle, in order round it), shape (k, 2).

    Disjoint: the Euclidean distance; overlapping: minus the penetration depth.
    """
    if ka == 1:
        return point_core(pa[0, 0], pa[0, 1], pb, kb)
    if kb == 1:
        return point_core(pb[0, 0], pb[0, 1], pa, ka)
    d = min(_boundary_distance(pa, ka, pb, kb), _boundary_distance(pb, kb, pa, ka))
    gap = _max_gap(pa, ka, pa, ka, pb, kb, -INF)
    gap = _max_gap(pb, kb, pa, ka, pb, kb, gap)
    if ka >= 3 or kb >= 3:
        return d if gap > 0.0 else gap
    # points and segments: only two properly crossing segments overlap
    if ka == 2 and kb == 2 and gap < 0.0:
        return gap
    return d


@njit(cache=True, inline="always")
def prism_distance(sd2, a0, a1, b0, b1):  # pragma: no cover - compiled
    """Signed distance of two vertical prisms from their 2-D signed distance and z intervals."""
    g = max(a0 - b1, b0 - a1)
    if sd2 > 0.0 and g > 0.0:
        return math.sqrt(sd2 * sd2 + g * g)
    return max(sd2, g)


@njit(cache=True)
def rect(out, cx, cy, sx, sy, yaw):  # pragma: no cover - compiled
    """The rectangle's corners (4, 2) into ``out``, in order round it."""
    rect_cs(out, cx, cy, sx, sy, math.cos(yaw), math.sin(yaw))


@njit(cache=True, inline="always")
def rect_cs(out, cx, cy, sx, sy, c, s):  # pragma: no cover - compiled
    hx = 0.5 * sx
    hy = 0.5 * sy
    for i in range(4):
        u = hx if i == 0 or i == 3 else -hx
        v = hy if i < 2 else -hy
        out[i, 0] = cx + c * u - s * v
        out[i, 1] = cy + s * u + c * v


@njit(cache=True)
def bounding(core, k, r, centre, reach, b):  # pragma: no cover - compiled
    """The bounding circle of a rounded core: centre (2,) and reach[b] (its radius)."""
    cx = 0.0
    cy = 0.0
    for i in range(k):
        cx += core[i, 0]
        cy += core[i, 1]
    cx /= k
    cy /= k
    far = 0.0
    for i in range(k):
        far = max(far, math.hypot(core[i, 0] - cx, core[i, 1] - cy))
    centre[0] = cx
    centre[1] = cy
    reach[b] = far + r


@njit(cache=True, inline="always")
def lower_bound(ca, ra, a0, a1, cb, rb, b0, b1):  # pragma: no cover - compiled
    horizontal = math.hypot(ca[0] - cb[0], ca[1] - cb[1]) - ra - rb
    return prism_distance(max(horizontal, 0.0), a0, a1, b0, b1)


@njit(cache=True, inline="always")
def exceeds(ca0, ca1, ra, a0, a1, cb0, cb1, rb, b0, b1, t):  # pragma: no cover - compiled
    """Whether the bounding-circle lower bound of a pair's distance is at least ``t`` (> 0)."""
    g = max(a0 - b1, b0 - a1)
    if g >= t:
        return True
    dx = ca0 - cb0
    dy = ca1 - cb1
    far = ra + rb + t
    c2 = dx * dx + dy * dy
    if c2 >= far * far:
        return True
    if g <= 0.0:
        return False
    h = math.sqrt(c2) - ra - rb
    return h > 0.0 and h * h + g * g >= t * t


@njit(cache=True, inline="always")
def beyond_box(cx, cy, r, a0, a1, box, box_r, b0, b1, t):  # pragma: no cover - compiled
    """Whether a bounding circle's lower bound against a box's footprint itself (tighter than
    the box's bounding circle for a large box) is at least ``t``."""
    h = point_core(cx, cy, box, 4) - box_r - r
    if h >= t:
        return True
    g = max(a0 - b1, b0 - a1)
    return h > 0.0 and g > 0.0 and h * h + g * g >= t * t


def _fingerprint() -> int:
    """A checksum of this module's compiled functions' code (their bytecode and constants)."""
    parts = []
    for value in sorted(globals().items()):
        code = getattr(getattr(value[1], "py_func", None), "__code__", None)
        if code is not None:
            parts.append(value[0].encode() + code.co_code + repr(code.co_consts).encode())
    return zlib.crc32(b"".join(parts))


#: Changes whenever a function here does: :mod:`.kernel` compares it with the one its cached
#: machine code was built with (numba's cache is keyed on the kernel's own file only).
FINGERPRINT = _fingerprint()

"""The compiled distance kernel: exact signed distances between vertical prisms (numba).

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
(min(2-D depth, z overlap)) when they overlap.

Body layout (one row per robot body, :data:`~scara_tui.engine.bodies.BODY_NAMES` order):
0 base, 1 link1, 2 link2, 3 quill, 4 tool, 5 payload. The robot parameter vector is
:data:`GEOMETRY_FIELDS`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: The robot parameter vector the kernel reads (SI), in this order.
GEOMETRY_FIELDS = ("link1", "link2", "base_height", "tool_length", "base_radius", "base_top",
                   "link1_radius", "link1_z0", "link1_z1", "link2_radius", "link2_z0", "link2_z1",
                   "quill_radius", "quill_length", "tool_is_box", "tool_x", "tool_y",
                   "payload_x", "payload_y", "payload_z")
N_BODIES = 6
TOOL, PAYLOAD = 4, 5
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


@njit(cache=True)
def _axis_gap(pa, ka, pb, kb, nx, ny):  # pragma: no cover - compiled
    lo_a = INF
    hi_a = -INF
    for i in range(ka):
        v = pa[i, 0] * nx + pa[i, 1] * ny
        lo_a = min(lo_a, v)
        hi_a = max(hi_a, v)
    lo_b = INF
    hi_b = -INF
    for i in range(kb):
        v = pb[i, 0] * nx + pb[i, 1] * ny
        lo_b = min(lo_b, v)
        hi_b = max(hi_b, v)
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
def _point_core(px, py, core, k):  # pragma: no cover - compiled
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
        return _point_core(pa[0, 0], pa[0, 1], pb, kb)
    if kb == 1:
        return _point_core(pb[0, 0], pb[0, 1], pa, ka)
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
def _rect(out, cx, cy, sx, sy, yaw):  # pragma: no cover - compiled
    """The rectangle's corners (4, 2) into ``out``, in order round it."""
    _rect_cs(out, cx, cy, sx, sy, math.cos(yaw), math.sin(yaw))


@njit(cache=True)
def place_robot(q, g, cores, counts, radii, z, centre, reach, carrying):  # pragma: no cover - compiled
    """Fill the robot bodies' footprints at joints ``q`` (4,) from the parameter vector ``g``.

    cores (6, 4, 2), counts (6,), radii (6,), z (6, 2); ``centre`` (6, 2) and ``reach`` (6,)
    are each body's bounding circle (the radius included). The payload's only when ``carrying``.
    """
    l1 = g[0]
    l2 = g[1]
    c1 = math.cos(q[0])
    s1 = math.sin(q[0])
    c2 = math.cos(q[1])
    s2 = math.sin(q[1])
    c12 = c1 * c2 - s1 * s2
    s12 = s1 * c2 + c1 * s2
    ex = l1 * c1
    ey = l1 * s1
    wx = ex + l2 * c12
    wy = ey + l2 * s12
    flange = g[2] - q[2]
    tcp = flange - g[3]
    # base
    cores[0, 0, 0] = 0.0
    cores[0, 0, 1] = 0.0
    counts[0] = 1
    radii[0] = g[4]
    z[0, 0] = 0.0
    z[0, 1] = g[5]
    centre[0, 0] = 0.0
    centre[0, 1] = 0.0
    reach[0] = g[4]
    # links
    cores[1, 0, 0] = 0.0
    cores[1, 0, 1] = 0.0
    cores[1, 1, 0] = ex
    cores[1, 1, 1] = ey
    counts[1] = 2
    radii[1] = g[6]
    z[1, 0] = g[7]
    z[1, 1] = g[8]
    centre[1, 0] = 0.5 * ex
    centre[1, 1] = 0.5 * ey
    reach[1] = 0.5 * l1 + g[6]
    cores[2, 0, 0] = ex
    cores[2, 0, 1] = ey
    cores[2, 1, 0] = wx
    cores[2, 1, 1] = wy
    counts[2] = 2
    radii[2] = g[9]
    z[2, 0] = g[10]
    z[2, 1] = g[11]
    centre[2, 0] = 0.5 * (ex + wx)
    centre[2, 1] = 0.5 * (ey + wy)
    reach[2] = 0.5 * l2 + g[9]
    # quill
    cores[3, 0, 0] = wx
    cores[3, 0, 1] = wy
    counts[3] = 1
    radii[3] = g[12]
    z[3, 0] = flange
    z[3, 1] = flange + g[13]
    centre[3, 0] = wx
    centre[3, 1] = wy
    reach[3] = g[12]
    # tool and payload turn with the roll
    turning = g[14] != 0.0 or carrying
    cr = 1.0
    sr = 0.0
    if turning:
        roll = q[0] + q[1] - q[3]
        cr = math.cos(roll)
        sr = math.sin(roll)
    if g[14] != 0.0:
        _rect_cs(cores[4], wx, wy, g[15], g[16], cr, sr)
        counts[4] = 4
        radii[4] = 0.0
        reach[4] = 0.5 * math.hypot(g[15], g[16])
    else:
        cores[4, 0, 0] = wx
        cores[4, 0, 1] = wy
        counts[4] = 1
        radii[4] = 0.5 * g[15]
        reach[4] = 0.5 * g[15]
    z[4, 0] = tcp
    z[4, 1] = flange
    centre[4, 0] = wx
    centre[4, 1] = wy
    if carrying:
        _rect_cs(cores[5], wx, wy, g[17], g[18], cr, sr)
    counts[5] = 4
    radii[5] = 0.0
    z[5, 0] = tcp - g[19]
    z[5, 1] = tcp
    centre[5, 0] = wx
    centre[5, 1] = wy
    reach[5] = 0.5 * math.hypot(g[17], g[18])


@njit(cache=True, inline="always")
def _rect_cs(out, cx, cy, sx, sy, c, s):  # pragma: no cover - compiled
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
def _lower_bound(ca, ra, a0, a1, cb, rb, b0, b1):  # pragma: no cover - compiled
    horizontal = math.hypot(ca[0] - cb[0], ca[1] - cb[1]) - ra - rb
    return prism_distance(max(horizontal, 0.0), a0, a1, b0, b1)


@njit(cache=True, inline="always")
def _exceeds(ca0, ca1, ra, a0, a1, cb0, cb1, rb, b0, b1, t):  # pragma: no cover - compiled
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
def _beyond_box(cx, cy, r, a0, a1, box, box_r, b0, b1, t):  # pragma: no cover - compiled
    """Whether a bounding circle's lower bound against a box's footprint itself (tighter than
    the box's bounding circle for a large box) is at least ``t``."""
    h = _point_core(cx, cy, box, 4) - box_r - r
    if h >= t:
        return True
    g = max(a0 - b1, b0 - a1)
    return h > 0.0 and g > 0.0 and h * h + g * g >= t * t


@njit(cache=True, inline="always")
def _pair(cores, counts, radii, z, centre, reach, b, c_cores, c_counts, c_radii, c_z, c):  # pragma: no cover
    """Body b's signed distance to body c; when they are apart vertically and b's bounding circle
    lies within c's footprint (a tool or part over a table) it is the vertical gap, at once."""
    g = max(z[b, 0] - c_z[c, 1], c_z[c, 0] - z[b, 1])
    if g > 0.0 and c_counts[c] == 4 and _point_core(centre[b, 0], centre[b, 1], c_cores[c], 4) <= c_radii[c] - reach[b]:
        return g
    sd2 = core_distance(cores[b], counts[b], c_cores[c], c_counts[c]) - radii[b] - c_radii[c]
    return prism_distance(sd2, z[b, 0], z[b, 1], c_z[c, 0], c_z[c, 1])


@njit(cache=True)
def evaluate(qs, motion, g, carrying, allowed, c_cores, c_counts, c_radii, c_z, c_centre, c_reach,
             self_pairs, out_d, out_rb, out_cb, out_s, cull):  # pragma: no cover - compiled
    """Per sample: the smallest counted signed distance and its pair, and the safety value.

    Parameters
    ----------
    qs : (N, 4) joints; motion : (N,) index into ``carrying`` (M,) and ``allowed`` (M, C).
    c_* : the cell bodies' footprints (C, 4, 2), counts, radii, z (C, 2), bounding circles.
    self_pairs : (S, 2) robot body indices (the moving body, the one it may hit).
    out_d, out_rb, out_cb : (N,) the smallest distance, its robot body and cell body (or
        -1 - robot body for a self pair); +inf, -1, 0 when nothing is checked.
    out_s : (N,) the safety value: the smallest of the counted cell pairs' distances, half the
        self pairs' (they close at twice the body speed bound) and, for an allowed contact, the
        larger of its distance's lower bound and how far the tool axis is inside the object's
        footprint (it must leave that first to become a contact).
    cull : compute the exact distance only of the pairs whose bounding-circle lower bound is
        below what they could lower (the previous sample's nearest pair of the motion first).
    """
    cores = np.zeros((N_BODIES, 4, 2))
    counts = np.zeros(N_BODIES, np.int64)
    radii = np.zeros(N_BODIES)
    z = np.zeros((N_BODIES, 2))
    centre = np.zeros((N_BODIES, 2))
    reach = np.zeros(N_BODIES)
    n_cell = c_counts.shape[0]
    n_self = self_pairs.shape[0]
    hint = np.full(carrying.shape[0], -1, np.int64)
    # the base column does not move: its nearest cell body once for all samples
    base_d = INF
    base_c = 0
    top = -INF
    bottom = INF
    if qs.shape[0] > 0:
        place_robot(qs[0], g, cores, counts, radii, z, centre, reach, False)
        for c in range(n_cell):
            d = _pair(cores, counts, radii, z, centre, reach, 0, c_cores, c_counts, c_radii, c_z, c)
            if d < base_d:
                base_d = d
                base_c = c
            top = max(top, c_z[c, 1])
            bottom = min(bottom, c_z[c, 0])
    for i in range(qs.shape[0]):
        m = motion[i]
        carried = carrying[m]
        place_robot(qs[i], g, cores, counts, radii, z, centre, reach, carried)
        last = N_BODIES if carried else N_BODIES - 1
        ax = cores[3, 0, 0]
        ay = cores[3, 0, 1]
        best_d = INF
        best_s = INF
        best_rb = -1
        best_cb = 0
        seed = hint[m]
        if cull and seed >= 0 and seed // n_cell < last:
            b = seed // n_cell
            c = seed - b * n_cell
            if not (b >= TOOL and allowed[m, c]):
                best_d = _pair(cores, counts, radii, z, centre, reach, b, c_cores, c_counts, c_radii, c_z, c)
                best_s = best_d
                best_rb = b
                best_cb = c
        if base_d < best_d:
            best_d = base_d
            best_rb = 0
            best_cb = base_c
        best_s = min(best_s, base_d)
        for b in range(1, last):
            # a body above or below every cell body by more than could lower anything
            t = max(best_d, best_s)
            if cull and t > 0.0 and max(z[b, 0] - top, bottom - z[b, 1]) >= t:
                continue
            for c in range(n_cell):
                if b >= TOOL and allowed[m, c]:
                    inside = c_radii[c] - _point_core(ax, ay, c_cores[c], c_counts[c])
                    if inside >= 0.0:
                        if inside < best_s:
                            lb = _lower_bound(centre[b], reach[b], z[b, 0], z[b, 1], c_centre[c], c_reach[c],
                                              c_z[c, 0], c_z[c, 1])
                            best_s = min(best_s, max(lb, inside))
                        continue
                if b == best_rb and c == best_cb:
                    continue
                t = max(best_d, best_s)
                if cull and t > 0.0:
                    if _exceeds(centre[b, 0], centre[b, 1], reach[b], z[b, 0], z[b, 1],
                                c_centre[c, 0], c_centre[c, 1], c_reach[c], c_z[c, 0], c_z[c, 1], t):
                        continue
                    if c_counts[c] == 4 and _beyond_box(centre[b, 0], centre[b, 1], reach[b], z[b, 0], z[b, 1],
                                                        c_cores[c], c_radii[c], c_z[c, 0], c_z[c, 1], t):
                        continue
                d = _pair(cores, counts, radii, z, centre, reach, b, c_cores, c_counts, c_radii, c_z, c)
                best_s = min(best_s, d)
                if d < best_d:
                    best_d = d
                    best_rb = b
                    best_cb = c
        if best_rb >= 0:
            hint[m] = best_rb * n_cell + best_cb
        for p in range(n_self):
            a = self_pairs[p, 0]
            b = self_pairs[p, 1]
            if a >= last or b >= last:
                continue
            t = max(best_d, 2.0 * best_s)
            if cull and t > 0.0 and _exceeds(centre[a, 0], centre[a, 1], reach[a], z[a, 0], z[a, 1],
                                             centre[b, 0], centre[b, 1], reach[b], z[b, 0], z[b, 1], t):
                continue
            d = _pair(cores, counts, radii, z, centre, reach, a, cores, counts, radii, z, b)
            best_s = min(best_s, 0.5 * d if d > 0.0 else d)
            if d < best_d:
                best_d = d
                best_rb = a
                best_cb = -1 - b
        out_d[i] = best_d
        out_rb[i] = best_rb
        out_cb[i] = best_cb
        out_s[i] = best_s


@njit(cache=True)
def pair_matrix(qs, motion, g, carrying, allowed, c_cores, c_counts, c_radii, c_z, self_pairs,
                out):  # pragma: no cover - compiled
    """Every counted pair's signed distance: ``out`` (N, 6 * C + S), +inf where not counted.

    Column ``b * C + c`` is robot body b against cell body c; ``6 * C + p`` self pair p.
    """
    cores = np.zeros((N_BODIES, 4, 2))
    counts = np.zeros(N_BODIES, np.int64)
    radii = np.zeros(N_BODIES)
    z = np.zeros((N_BODIES, 2))
    centre = np.zeros((N_BODIES, 2))
    reach = np.zeros(N_BODIES)
    n_cell = c_counts.shape[0]
    for i in range(qs.shape[0]):
        m = motion[i]
        place_robot(qs[i], g, cores, counts, radii, z, centre, reach, carrying[m])
        last = N_BODIES if carrying[m] else N_BODIES - 1
        for b in range(N_BODIES):
            for c in range(n_cell):
                col = b * n_cell + c
                out[i, col] = INF
                if b >= last:
                    continue
                if b >= TOOL and allowed[m, c]:
                    if c_radii[c] - _point_core(cores[3, 0, 0], cores[3, 0, 1], c_cores[c], c_counts[c]) >= 0.0:
                        continue
                sd2 = core_distance(cores[b], counts[b], c_cores[c], c_counts[c]) - radii[b] - c_radii[c]
                out[i, col] = prism_distance(sd2, z[b, 0], z[b, 1], c_z[c, 0], c_z[c, 1])
        for p in range(self_pairs.shape[0]):
            a = self_pairs[p, 0]
            b = self_pairs[p, 1]
            col = N_BODIES * n_cell + p
            out[i, col] = INF
            if a >= last or b >= last:
                continue
            sd2 = core_distance(cores[a], counts[a], cores[b], counts[b]) - radii[a] - radii[b]
            out[i, col] = prism_distance(sd2, z[a, 0], z[a, 1], z[b, 0], z[b, 1])

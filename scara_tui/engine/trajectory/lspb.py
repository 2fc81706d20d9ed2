"""Linear segments with parabolic blends (LSPB): 1-D trapezoids and N-D via-point paths.

Everything here is pure numbers (no robot): piecewise quadratic polynomials in time, the
time-optimal or fixed-time 1-D trapezoid, and Craig's multi-segment "linear function with
parabolic blends" through via points (*Introduction to Robotics*, ch. 7) with one blend time
shared by all coordinates, so that the linear portions are straight lines in N-D.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from scara_tui.engine.trajectory.errors import MotionArgumentError

#: Intervals shorter than this (s) are dropped when pieces are merged.
TIME_EPS = 1e-12


class Piecewise:
    """A vector-valued piecewise quadratic polynomial of time.

    Parameters
    ----------
    breaks : array_like, shape (M + 1,)
        Increasing piece boundaries (s), ``breaks[0] == 0``.
    coef : array_like, shape (M, 3, D)
        On piece ``i``, at local time ``τ = t - breaks[i]`` the value is
        ``coef[i, 0] + coef[i, 1]·τ + coef[i, 2]·τ²``.

    Outside ``[0, duration]`` the value is held at its first / last value (zero rates).
    Instances are immutable (their arrays are read-only).
    """

    __slots__ = ("breaks", "coef")

    def __init__(self, breaks: ArrayLike, coef: ArrayLike) -> None:
        b = np.array(breaks, dtype=float)
        c = np.array(coef, dtype=float)
        if b.ndim != 1 or c.ndim != 3 or c.shape[1] != 3 or c.shape[0] != b.size - 1 or b.size < 2:
            raise ValueError(f"bad piecewise shapes: breaks {b.shape}, coef {c.shape}")
        b.flags.writeable = False
        c.flags.writeable = False
        object.__setattr__(self, "breaks", b)
        object.__setattr__(self, "coef", c)

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError("Piecewise is immutable")

    @property
    def duration(self) -> float:
        """Total time (s)."""
        return float(self.breaks[-1])

    @property
    def dims(self) -> int:
        """Number of coordinates D."""
        return int(self.coef.shape[2])

    @classmethod
    def constant(cls, value: ArrayLike, duration: float = 0.0) -> "Piecewise":
        """Hold ``value`` (shape (D,)) for ``duration`` s."""
        v = np.asarray(value, dtype=float).reshape(1, 1, -1)
        coef = np.concatenate([v, np.zeros_like(v), np.zeros_like(v)], axis=1)
        return cls([0.0, float(duration)], coef)

    def locate(self, t: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """Piece index and local time of each ``t`` (already clipped to [0, duration])."""
        idx = np.searchsorted(self.breaks, t, side="right") - 1
        idx = np.clip(idx, 0, self.coef.shape[0] - 1)
        return idx, t - self.breaks[idx]

    def evaluate(self, t: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Value, first and second time derivatives at times ``t`` (shape (N,)), each (N, D).

        Outside [0, duration] the value is held and the rates are zero.
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        tc = np.clip(t, 0.0, self.duration)
        idx, tau = self.locate(tc)
        c = self.coef[idx]
        tau = tau[:, None]
        value = c[:, 0] + (c[:, 1] + c[:, 2] * tau) * tau
        rate = c[:, 1] + 2.0 * c[:, 2] * tau
        accel = 2.0 * c[:, 2]
        outside = ((t < 0.0) | (t > self.duration))[:, None]
        rate = np.where(outside, 0.0, rate)
        accel = np.where(outside, 0.0, accel)
        return value, rate, accel

    def end_value(self) -> NDArray[np.float64]:
        """Value at ``duration``, shape (D,)."""
        c0, c1, c2 = self.coef[-1]
        d = self.breaks[-1] - self.breaks[-2]
        return c0 + (c1 + c2 * d) * d

    def start_value(self) -> NDArray[np.float64]:
        """Value at 0, shape (D,)."""
        return self.coef[0, 0].copy()

    def recentred(self, starts: ArrayLike, probes: ArrayLike | None = None) -> NDArray[np.float64]:
        """Coefficients of the pieces valid at times ``probes`` (default ``starts``),
        re-expressed in local times ``τ' = t - starts``; held constant outside [0, duration].

        Parameters
        ----------
        starts, probes : array_like, shape (P,)
            Pass probes inside the intervals of interest (e.g. their midpoints) so that rounding
            of a start near a break cannot pick the neighbouring piece.

        Returns
        -------
        ndarray, shape (P, 3, D)
        """
        starts = np.atleast_1d(np.asarray(starts, dtype=float))
        probes = starts if probes is None else np.atleast_1d(np.asarray(probes, dtype=float))
        idx = np.clip(np.searchsorted(self.breaks, probes, side="right") - 1, 0, self.coef.shape[0] - 1)
        c = self.coef[idx]
        d = (starts - self.breaks[idx])[:, None]
        out = np.empty_like(c)
        out[:, 0] = c[:, 0] + (c[:, 1] + c[:, 2] * d) * d
        out[:, 1] = c[:, 1] + 2.0 * c[:, 2] * d
        out[:, 2] = c[:, 2]
        before, after = probes < 0.0, probes >= self.duration
        if np.any(before):
            out[before] = 0.0
            out[before, 0] = self.start_value()
        if np.any(after):
            out[after] = 0.0
            out[after, 0] = self.end_value()
        return out


def merge(parts: Sequence[tuple[Piecewise, float, Sequence[int]]], dims: int,
          duration: float | None = None) -> Piecewise:
    """Put several piecewise polynomials side by side, each starting at its own time offset.

    Parameters
    ----------
    parts : sequence of (piecewise, offset, columns)
        ``piecewise`` (D_k coordinates) starts at time ``offset`` (s) and fills ``columns``
        (D_k indices) of the result; before ``offset`` it holds its start value, after its end
        its end value. Every column must be filled by exactly one part.
    dims : int
        Number of columns of the result.
    duration : float, optional
        Total time; default: the latest end of any part.

    Returns
    -------
    Piecewise
        Breaks are the union of every part's (shifted) breaks.
    """
    filled = sorted(c for _, _, cols in parts for c in cols)
    if filled != list(range(dims)):
        raise ValueError(f"columns {filled} do not fill 0..{dims - 1} exactly once")
    if duration is None:
        duration = max(off + pw.duration for pw, off, _ in parts)
    cuts = np.concatenate([np.clip(pw.breaks + off, 0.0, duration) for pw, off, _ in parts]
                          + [np.array([0.0, duration])])
    cuts = np.unique(cuts)
    keep = np.concatenate([[True], np.diff(cuts) > TIME_EPS])
    cuts = cuts[keep]
    if cuts.size < 2:
        cuts = np.array([0.0, duration])
    cuts[-1] = duration
    coef = np.zeros((cuts.size - 1, 3, dims))
    starts, middles = cuts[:-1], 0.5 * (cuts[:-1] + cuts[1:])
    for pw, off, cols in parts:
        coef[:, :, list(cols)] = pw.recentred(starts - off, middles - off)
    return Piecewise(cuts, coef)


def join(pieces: Sequence[Piecewise]) -> Piecewise:
    """Concatenate piecewise polynomials in time (each starts where the previous one ends)."""
    breaks = [np.zeros(1)]
    coefs = []
    offset = 0.0
    for pw in pieces:
        breaks.append(pw.breaks[1:] + offset)
        coefs.append(pw.coef)
        offset += pw.duration
    return Piecewise(np.concatenate(breaks), np.concatenate(coefs))


# --------------------------------------------------------------------------- 1-D trapezoid
@dataclass(frozen=True)
class Trapezoid:
    """A rest-to-rest 1-D LSPB profile: blend time, cruise speed, total time.

    Attributes
    ----------
    distance : float
        Signed distance travelled.
    blend : float
        Duration (s) of the acceleration phase (= the deceleration phase).
    speed : float
        Cruise speed magnitude (> 0 unless ``distance == 0``).
    duration : float
        Total time (s); ``duration == 2·blend`` for a triangular profile.
    """

    distance: float
    blend: float
    speed: float
    duration: float

    @property
    def accel(self) -> float:
        """Acceleration magnitude during the blends."""
        return self.speed / self.blend if self.blend > 0 else 0.0

    def distance_at(self, t: float) -> float:
        """Unsigned distance covered after ``t`` s."""
        t = min(max(t, 0.0), self.duration)
        a, tb, v = self.accel, self.blend, self.speed
        if t <= tb:
            return 0.5 * a * t * t
        if t <= self.duration - tb:
            return 0.5 * a * tb * tb + v * (t - tb)
        rest = self.duration - t
        return abs(self.distance) - 0.5 * a * rest * rest

    def time_to_cover(self, s: float) -> float:
        """Time (s) to cover the unsigned distance ``s`` from the start (inverse of distance_at)."""
        total = abs(self.distance)
        if s <= 0.0 or total == 0.0:
            return 0.0
        if s >= total:
            return self.duration
        a, tb, v = self.accel, self.blend, self.speed
        ramp = 0.5 * a * tb * tb
        if s <= ramp:
            return math.sqrt(2.0 * s / a)
        if s <= total - ramp:
            return tb + (s - ramp) / v
        return self.duration - math.sqrt(2.0 * (total - s) / a)

    def piecewise(self, start: float) -> Piecewise:
        """The profile as a 1-D :class:`Piecewise` starting from position ``start``."""
        if self.distance == 0.0 or self.duration == 0.0:
            return Piecewise.constant([start], self.duration)
        sign = math.copysign(1.0, self.distance)
        a, tb, v = self.accel, self.blend, self.speed
        cruise = self.duration - 2.0 * tb
        s1 = start + sign * 0.5 * a * tb * tb
        s2 = s1 + sign * v * cruise
        rows = [(0.0, [start, 0.0, sign * 0.5 * a])]
        if cruise > TIME_EPS:
            rows.append((tb, [s1, sign * v, 0.0]))
        rows.append((self.duration - tb, [s2, sign * v, -sign * 0.5 * a]))
        breaks = [r[0] for r in rows] + [self.duration]
        coef = np.array([r[1] for r in rows])[:, :, None]
        return Piecewise(breaks, coef)


def fastest_trapezoid(distance: float, v_max: float, a_max: float) -> Trapezoid:
    """The minimum-time rest-to-rest profile over ``distance`` within ``v_max`` and ``a_max``.

    Triangular (never reaching ``v_max``) when ``|distance| < v_max² / a_max``.
    """
    d = abs(distance)
    if d == 0.0:
        return Trapezoid(distance, 0.0, 0.0, 0.0)
    if d * a_max <= v_max * v_max:
        tb = math.sqrt(d / a_max)
        return Trapezoid(distance, tb, a_max * tb, 2.0 * tb)
    tb = v_max / a_max
    return Trapezoid(distance, tb, v_max, d / v_max + tb)


def stretched_trapezoid(distance: float, v_max: float, a_max: float, duration: float,
                        preferred_blend: float | None = None) -> Trapezoid:
    """A rest-to-rest profile over ``distance`` taking exactly ``duration`` s (≥ the fastest).

    Among the feasible blend times, the one nearest ``preferred_blend`` (default: the one
    that uses the full acceleration ``a_max``, i.e. the lowest cruise speed) is chosen.
    """
    d = abs(distance)
    if d == 0.0:
        return Trapezoid(distance, 0.0, 0.0, duration)
    half = 0.5 * duration
    disc = half * half - d / a_max
    if disc < 0.0:
        disc = 0.0  # duration is (within rounding) the fastest triangular time
    lo = half - math.sqrt(disc)                      # shortest blend within a_max
    hi = min(half, duration - d / v_max) if v_max > 0 else half   # longest within v_max
    hi = max(hi, lo)
    tb = lo if preferred_blend is None else min(max(preferred_blend, lo), hi)
    if tb <= 0.0:
        tb = min(hi, half)
    return Trapezoid(distance, tb, d / (duration - tb), duration)


# --------------------------------------------------------------------- N-D via-point LSPB
@dataclass(frozen=True)
class ViaPlan:
    """Timing of an N-D LSPB path through via points (Craig ch. 7, shared blend times).

    Attributes
    ----------
    points : ndarray (K, D)
        Via points (the first is the start, the last the end).
    centres : ndarray (K,)
        Time (s) of each blend's centre: where the straight lines meet (for the first and last
        point: half the blend, so the motion starts and ends at rest at the point).
    blends : ndarray (K,)
        Blend durations (s).
    velocities : ndarray (K - 1, D)
        Constant velocity on each straight portion.
    via_times : ndarray (K,)
        Nominal time of each via point: 0, the blend centres, the total duration.
    """

    points: NDArray[np.float64]
    centres: NDArray[np.float64]
    blends: NDArray[np.float64]
    velocities: NDArray[np.float64]
    via_times: NDArray[np.float64]

    @property
    def duration(self) -> float:
        """Total time (s)."""
        return float(self.via_times[-1])

    def piecewise(self) -> Piecewise:
        """Blend and straight pieces in order, as a :class:`Piecewise`."""
        k_count, dims = self.points.shape
        zero = np.zeros((1, dims))
        v_in = np.concatenate([zero, self.velocities])
        v_out = np.concatenate([self.velocities, zero])
        breaks: list[float] = []
        coef: list[NDArray[np.float64]] = []
        for k in range(k_count):
            tb, tc, x = self.blends[k], self.centres[k], self.points[k]
            start = 0.0 if k == 0 else tc - 0.5 * tb
            if tb > TIME_EPS:
                a_half = (v_out[k] - v_in[k]) / (2.0 * tb)
                breaks.append(start)
                coef.append(np.stack([x - 0.5 * tb * v_in[k], v_in[k], a_half]))
            if k < k_count - 1:
                end_line = self.centres[k + 1] - 0.5 * self.blends[k + 1]
                begin = tc + 0.5 * tb
                if end_line - begin > TIME_EPS:
                    breaks.append(begin)
                    coef.append(np.stack([x + 0.5 * tb * v_out[k], v_out[k], np.zeros(dims)]))
        if not coef:
            return Piecewise.constant(self.points[0], self.duration)
        breaks.append(self.duration)
        b = np.array(breaks)
        b[0] = 0.0
        return Piecewise(b, np.array(coef))


def _groups_norm(vectors: NDArray[np.float64], groups: Sequence[Sequence[int]]) -> NDArray[np.float64]:
    """Euclidean norm of each group of coordinates, shape (..., G)."""
    return np.stack([np.linalg.norm(vectors[..., list(g)], axis=-1) for g in groups], axis=-1)


def plan_via_path(points: ArrayLike, groups: Sequence[Sequence[int]],
                  speed: ArrayLike, accel: ArrayLike, *,
                  durations: ArrayLike | None = None,
                  blend_time: float | None = None) -> ViaPlan:
    """Time an N-D path of straight lines through via points with parabolic blends.

    The coordinates are split into ``groups`` (e.g. translation (x, y, z) and roll), each with
    its own speed and acceleration limit applied to the Euclidean norm of the group. All
    coordinates share the blend times, so each straight portion lies on the line through its
    two via points, and the blend accelerations are constant vectors.

    Parameters
    ----------
    points : array_like, shape (K, D), K ≥ 2
        Via points; the path starts and ends at rest on the first and last.
    groups : sequence of index sequences
        Partition of the D coordinates.
    speed, accel : array_like, shape (G,)
        Per-group limits (> 0). ``speed`` is ignored when ``durations`` is given.
    durations : array_like, shape (K - 1,), optional
        Time (s) from each via point to the next (Craig's t_djk, the first measured from the
        start, the last to the end). Default: each straight portion at the highest speed that
        keeps every group within its speed limit (the slowest group sets the time), legs made
        longer where the blends would otherwise overlap.
    blend_time : float, optional
        Minimum blend duration (s); blends are longer where the acceleration limit needs it.

    Raises
    ------
    MotionArgumentError
        When the given ``durations`` are too short for the acceleration limits.
    """
    x = np.asarray(points, dtype=float)
    speed = np.asarray(speed, dtype=float)
    accel = np.asarray(accel, dtype=float)
    k_count = x.shape[0]
    min_blend = 0.0 if blend_time is None else float(blend_time)
    steps = np.diff(x, axis=0)
    lengths = _groups_norm(steps, groups)                          # (K-1, G)
    if durations is None:
        legs = np.max(lengths / speed, axis=1)
        if np.any(legs <= 0.0):
            i = int(np.flatnonzero(legs <= 0.0)[0])
            raise MotionArgumentError(f"via points {i + 1} and {i + 2} are the same point")
        centres, blends, vel = _time_free(steps, lengths, legs, groups, accel, min_blend)
    else:
        legs = np.asarray(durations, dtype=float)
        centres, blends, vel = _time_fixed(steps, lengths, legs, groups, accel, min_blend)
    via_times = centres.copy()
    via_times[0] = 0.0
    via_times[-1] = centres[-1] + 0.5 * blends[-1]
    return ViaPlan(x, centres, blends, vel, via_times)


def _blend_times(vel: NDArray[np.float64], groups: Sequence[Sequence[int]], accel: NDArray[np.float64],
                 min_blend: float) -> NDArray[np.float64]:
    """Blend durations (K,) that keep each group's |Δv| / t within its limit."""
    zero = np.zeros((1, vel.shape[1]))
    dv = np.diff(np.concatenate([zero, vel, zero]), axis=0)      # (K, D)
    need = np.max(_groups_norm(dv, groups) / accel, axis=1)
    return np.maximum(need, min_blend)


def _time_free(steps, lengths, legs, groups, accel, min_blend):
    """Speed-limited timing: lengthen legs (minimally) wherever two blends would overlap.

    A leg whose blends overlap is given the shortest duration at which its straight portion
    is just non-negative, its neighbours' speeds held (bisection); repeated until no overlap
    is left (durations only grow, so this ends).
    """
    legs = legs.copy()
    zero = np.zeros((1, steps.shape[1]))

    def slack(idx, d, vel):
        v = steps[idx] / d[:, None]
        padded = np.concatenate([zero, vel, zero])
        before = np.max(_groups_norm(v - padded[idx], groups) / accel, axis=1)
        after = np.max(_groups_norm(padded[idx + 2] - v, groups) / accel, axis=1)
        return d - 0.5 * (np.maximum(before, min_blend) + np.maximum(after, min_blend))

    for _ in range(100):
        vel = steps / legs[:, None]
        blends = _blend_times(vel, groups, accel, min_blend)
        linear = legs - 0.5 * (blends[:-1] + blends[1:])
        idx = np.flatnonzero(linear < -1e-12 * legs)
        if idx.size == 0:
            break
        lo = legs[idx].copy()
        hi = lo * 2.0
        for _ in range(200):
            low_slack = slack(idx, hi, vel) < 0
            if not np.any(low_slack):
                break
            hi = np.where(low_slack, hi * 2.0, hi)
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            ok = slack(idx, mid, vel) >= 0
            hi = np.where(ok, mid, hi)
            lo = np.where(ok, lo, mid)
        legs[idx] = hi
    else:  # pragma: no cover - the iteration is monotone and bounded
        raise MotionArgumentError("could not time the via points (blends keep overlapping)")
    vel = steps / legs[:, None]
    blends = _blend_times(vel, groups, accel, min_blend)
    centres = np.concatenate([[0.5 * blends[0]], 0.5 * blends[0] + np.cumsum(legs)])
    return centres, blends, vel


def _time_fixed(steps, lengths, legs, groups, accel, min_blend):
    """Craig's timing for given via-to-via durations (first and last blends solved exactly)."""
    k_count = steps.shape[0] + 1
    if legs.shape != (k_count - 1,) or not np.all(np.isfinite(legs)) or np.any(legs <= 0):
        raise MotionArgumentError(
            f"durations must be {k_count - 1} positive finite times (s), got {legs.tolist()}")
    via = np.concatenate([[0.0], np.cumsum(legs)])
    need = np.max(lengths / accel, axis=1)      # t_b · (leg time to the line's end) must reach this

    def end_blend(span: float, m: float, index: int, shared: bool) -> float:
        # Craig: t1 = td - sqrt(td² - 2Δθ/θ̈) (the leg's other end is a via); for a single leg
        # both ends blend: t_b (D - t_b) = m.
        if m == 0.0:
            return min_blend
        disc = (0.25 * span * span - m) if shared else (span * span - 2.0 * m)
        if disc < 0.0:
            low = 2.0 * math.sqrt(m) if shared else math.sqrt(2.0 * m)
            raise MotionArgumentError(
                f"duration {span:.4g} s of segment {index + 1} is too short for the acceleration "
                f"limit: it needs at least {low:.4g} s")
        tb = (0.5 * span if shared else span) - math.sqrt(disc)
        return max(tb, min_blend)

    blends = np.zeros(k_count)
    if k_count == 2:
        blends[0] = blends[1] = end_blend(float(legs[0]), float(need[0]), 0, True)
    else:
        blends[0] = end_blend(float(legs[0]), float(need[0]), 0, False)
        blends[-1] = end_blend(float(legs[-1]), float(need[-1]), k_count - 2, False)
    centres = via.copy()
    centres[0] = 0.5 * blends[0]
    centres[-1] = via[-1] - 0.5 * blends[-1]
    vel = steps / np.diff(centres)[:, None]
    inner = _blend_times(vel, groups, accel, min_blend)
    blends[1:-1] = inner[1:-1]
    linear = np.diff(centres) - 0.5 * (blends[:-1] + blends[1:])
    bad = np.flatnonzero(linear < -1e-12)
    if bad.size:
        i = int(bad[0])
        raise MotionArgumentError(
            f"duration {legs[i]:.4g} s of segment {i + 1} is too short for the acceleration limit: "
            f"the blends at its ends ({blends[i]:.4g} s and {blends[i + 1]:.4g} s) would overlap")
    return centres, blends, vel

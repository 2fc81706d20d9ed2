"""Rest-to-rest 1-D linear segments with parabolic blends (LSPB): trapezoidal speed profiles.

The time-optimal profile within a speed and an acceleration limit
(:func:`fastest_trapezoid`) and the one stretched to a given duration
(:func:`stretched_trapezoid`), as :class:`Trapezoid` values that become 1-D
:class:`~scara_tui.engine.trajectory.piecewise.Piecewise` polynomials.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from scara_tui.engine.trajectory.piecewise import TIME_EPS, Piecewise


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

"""Piecewise quadratic polynomials of time: the values every trajectory is made of.

A :class:`Piecewise` is pure numbers (no robot): vector-valued, immutable, sampled with its
first two derivatives. :func:`merge` puts several side by side (each coordinate its own
timing), :func:`join` one after another.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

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

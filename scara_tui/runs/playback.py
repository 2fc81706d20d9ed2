"""Playback of a simulated run: the time cursor of the PROGRAM screen's animation.

No Textual here. A :class:`Playback` holds the result's time series and a cursor (``time``)
that plays, pauses, steps, scrubs and changes speed. It maps the cursor to a sample index,
the sample's trajectory segment and that segment's label (the program line). The screen ticks
it from a timer at :data:`FRAME_RATE` frames per second; whatever the simulation's ``dt``, one
tick shows one sample (the one at the cursor), so the animation runs at the frame rate and
not at the integrator's rate.

Wall time comes from the playback's ``clock`` (default :func:`time.monotonic`): ``tick()``
without an argument advances by the clock's time since the last tick (or since ``play()``).
Tests pass a clock they move by hand, so an animation advances exactly as far as they say,
however busy the machine is.

Example::

    pb = Playback.from_result(result, labels=[seg.label for seg in trajectory.segments])
    pb.play()
    crossed = pb.tick()          # advance by the wall time since play() (x speed)
    crossed = pb.tick(0.04)      # or by an explicit 40 ms of wall time
    pb.index, pb.segment, pb.line
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Animation frames per second the screen asks for.
FRAME_RATE = 25.0
#: Slowest and fastest playback speed (x real time).
MIN_SPEED = 0.1
MAX_SPEED = 10.0
#: The speeds ``faster()`` / ``slower()`` go through.
SPEED_STEPS = (0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 4.0, 5.0, 10.0)
#: Longest wall-clock interval one tick may advance (s): a stalled UI does not jump ahead.
MAX_TICK = 0.25


@dataclass(frozen=True)
class Marker:
    """Something to note when playback passes a time (a DISPLAY, a saturation ...).

    Attributes
    ----------
    time : float
        s, within the run.
    kind : str
        ``"display"``, ``"print"``, or an engine event kind (``"saturation"``, ``"limit"`` ...).
    text : str
        What the log says.
    line : object
        The program line it belongs to, or None.
    """

    time: float
    kind: str
    text: str
    line: object = None


class Playback:
    """A time cursor over a run's samples.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times (s), non-decreasing, N >= 1.
    segment : array_like of int, shape (N,), optional
        Trajectory segment index of each sample (default all 0).
    labels : sequence, optional
        ``labels[k]`` is segment k's label (its program line); missing entries are None.
    markers : sequence of Marker, optional
        Noted when playback passes their time.
    frame_rate : float
        Frames per second used by :meth:`step` (one step = one frame of real time).
    clock : callable, optional
        Returns the wall time in seconds (default :func:`time.monotonic`); :meth:`tick`
        without an argument advances by how far it moved since the last tick or ``play()``.
    stop_at : sequence of str, optional
        Kinds of marker playback pauses at (PROGRAM: ``("display",)``, as DISPLAY's meaning
        is "show the motion so far"): :meth:`tick` stops the cursor on the marker's time;
        :meth:`play` goes on from there (past that marker).
    """

    def __init__(self, t: ArrayLike, segment: ArrayLike | None = None,
                 labels: Sequence[object] = (), markers: Sequence[Marker] = (),
                 frame_rate: float = FRAME_RATE,
                 clock: Callable[[], float] = _time.monotonic, stop_at: Sequence[str] = ()) -> None:
        times = np.asarray(t, dtype=float).reshape(-1)
        if times.size == 0:
            raise ValueError("a playback needs at least one sample")
        if np.any(np.diff(times) < 0):
            raise ValueError("sample times must not decrease")
        self.t: NDArray[np.float64] = times
        seg = np.zeros(times.size, dtype=int) if segment is None else np.asarray(segment, dtype=int).reshape(-1)
        if seg.size != times.size:
            raise ValueError(f"segment has {seg.size} entries, t has {times.size}")
        self.segments: NDArray[np.int_] = seg
        self.labels: tuple[object, ...] = tuple(labels)
        self.markers: tuple[Marker, ...] = tuple(sorted(markers, key=lambda m: m.time))
        self.frame_rate = float(frame_rate)
        self.start = float(times[0])
        self.end = float(times[-1])
        self._time = self.start
        self.playing = False
        self._speed = 1.0
        self.clock: Callable[[], float] = clock
        self._last_clock: float | None = None
        self.stop_at: tuple[str, ...] = tuple(stop_at)
        #: The marker playback last paused at (None once it plays on or is moved).
        self.stopped_at: Marker | None = None

    @classmethod
    def from_result(cls, result: Any, labels: Sequence[object] = (),
                    markers: Sequence[Marker] = (), frame_rate: float = FRAME_RATE,
                    clock: Callable[[], float] = _time.monotonic, stop_at: Sequence[str] = ()) -> "Playback":
        """A playback over a ``SimulationResult`` (uses its ``t`` and ``segment``)."""
        segment = getattr(result, "segment", None)
        return cls(result.t, segment, labels, markers, frame_rate, clock=clock, stop_at=stop_at)

    # ------------------------------------------------------------------ state
    @property
    def duration(self) -> float:
        """Length of the run (s)."""
        return self.end - self.start

    @property
    def time(self) -> float:
        """The cursor (s), always within [start, end]."""
        return self._time

    @property
    def fraction(self) -> float:
        """The cursor as a fraction 0..1 of the duration (0 for an empty run)."""
        return 0.0 if self.duration <= 0 else (self._time - self.start) / self.duration

    @property
    def speed(self) -> float:
        """Playback speed, x real time, within [MIN_SPEED, MAX_SPEED]."""
        return self._speed

    @property
    def at_end(self) -> bool:
        return self._time >= self.end

    @property
    def index(self) -> int:
        """Index of the sample shown: the last sample at or before the cursor."""
        return self.index_at(self._time)

    @property
    def segment(self) -> int:
        """Trajectory segment of the shown sample."""
        return int(self.segments[self.index])

    @property
    def line(self) -> object:
        """Label (program line) of the shown sample's segment, or None."""
        return self.label_of(self.segment)

    @property
    def frame_stride(self) -> int:
        """Samples per animation frame at 1x (at least 1): what one :meth:`step` moves."""
        if self.t.size < 2 or self.duration <= 0:
            return 1
        dt = self.duration / (self.t.size - 1)
        return max(1, int(round(1.0 / (self.frame_rate * dt))))

    # --------------------------------------------------------------- mapping
    def index_at(self, time: float) -> int:
        """Index of the last sample at or before ``time`` (clipped to the run)."""
        i = int(np.searchsorted(self.t, time, side="right")) - 1
        return min(max(i, 0), self.t.size - 1)

    def segment_at(self, time: float) -> int:
        """Trajectory segment shown at ``time``."""
        return int(self.segments[self.index_at(time)])

    def label_of(self, segment: int) -> object:
        """Label of a segment, or None when there is none."""
        return self.labels[segment] if 0 <= segment < len(self.labels) else None

    def line_at(self, time: float) -> object:
        """Label (program line) shown at ``time``."""
        return self.label_of(self.segment_at(time))

    def first_time_of_line(self, line: object) -> float | None:
        """Time of the first sample whose segment has label ``line``, or None."""
        for k, label in enumerate(self.labels):
            if label == line:
                hits = np.nonzero(self.segments == k)[0]
                if hits.size:
                    return float(self.t[hits[0]])
        return None

    # -------------------------------------------------------------- controls
    def play(self) -> None:
        """Start playing; from the start again when at the end.

        The clock's time now is where the next argument-less :meth:`tick` counts from (time
        spent paused does not count)."""
        if self.at_end:
            self._time = self.start
            self.stopped_at = None
        self.playing = self.duration > 0
        self._last_clock = self.clock()

    def pause(self) -> None:
        self.playing = False

    def toggle(self) -> bool:
        """Play or pause; returns whether it now plays."""
        if self.playing:
            self.pause()
        else:
            self.play()
        return self.playing

    def seek(self, time: float) -> None:
        """Move the cursor to ``time`` (clipped to the run); NaN is ignored."""
        if math.isnan(time):
            return
        self._time = min(max(float(time), self.start), self.end)

    def seek_fraction(self, fraction: float) -> None:
        """Move the cursor to a fraction 0..1 of the duration (clipped)."""
        self.seek(self.start + float(fraction) * self.duration)

    def seek_index(self, index: int) -> None:
        """Move the cursor onto sample ``index`` (clipped)."""
        self._time = float(self.t[min(max(int(index), 0), self.t.size - 1)])

    def to_start(self) -> None:
        """Pause at the start."""
        self.pause()
        self._time = self.start

    def to_end(self) -> None:
        """Pause at the end."""
        self.pause()
        self._time = self.end

    def step(self, frames: int = 1) -> None:
        """Pause and move by ``frames`` frames (``frame_stride`` samples each; negative: back)."""
        self.pause()
        self.seek_index(self.index + int(frames) * self.frame_stride)

    def set_speed(self, speed: float) -> float:
        """Set the speed (clipped to [MIN_SPEED, MAX_SPEED]); returns it."""
        if not math.isnan(speed):
            self._speed = min(max(float(speed), MIN_SPEED), MAX_SPEED)
        return self._speed

    def faster(self) -> float:
        """Next speed up in SPEED_STEPS."""
        bigger = [s for s in SPEED_STEPS if s > self._speed + 1e-12]
        return self.set_speed(bigger[0] if bigger else MAX_SPEED)

    def slower(self) -> float:
        """Next speed down in SPEED_STEPS."""
        smaller = [s for s in SPEED_STEPS if s < self._speed - 1e-12]
        return self.set_speed(smaller[-1] if smaller else MIN_SPEED)

    def tick(self, wall_seconds: float | None = None) -> list[Marker]:
        """Advance while playing by ``wall_seconds`` x speed; stop at the end.

        Without ``wall_seconds``, by the clock's time since the last argument-less tick (or
        since :meth:`play`). Either way at most :data:`MAX_TICK` of wall time counts.

        Returns the markers passed on the way (time in (old, new]; at the very start, a
        marker at time 0 is included when playback starts there, once: on the tick that
        moves the cursor off the start).
        """
        if wall_seconds is None:
            now = self.clock()
            wall_seconds = 0.0 if self._last_clock is None else now - self._last_clock
            self._last_clock = now
        if not self.playing:
            return []
        wall = min(max(float(wall_seconds), 0.0), MAX_TICK)
        old = self._time
        self.seek(old + wall * self._speed)
        if self.at_end:
            self.playing = False
        # a marker at the very start counts once, on the tick that leaves the start (a tick
        # that does not move, e.g. a clock that has not moved on, passes nothing)
        resumed, self.stopped_at = self.stopped_at, None
        resuming = resumed is not None and old == resumed.time   # what is at `old` was reported then
        passed = self.markers_between(old, self._time,
                                      include_start=old <= self.start < self._time and not resuming)
        if resuming:
            passed = [m for m in passed if m is not resumed]
        for marker in passed:
            if marker.kind in self.stop_at:
                self._time = min(max(marker.time, self.start), self.end)
                self.playing = False
                self.stopped_at = marker
                # markers at the same instant are passed with it: resuming starts after it
                return [m for m in passed if m.time <= marker.time]
        return passed

    def markers_between(self, t0: float, t1: float, include_start: bool = False) -> list[Marker]:
        """Markers with ``t0 < time <= t1`` (``t0 <= time`` when ``include_start``)."""
        return [m for m in self.markers
                if (m.time >= t0 if include_start else m.time > t0) and m.time <= t1]

    # ----------------------------------------------------------------- traces
    def trace_indices(self, upto: int | None = None, max_points: int = 600) -> NDArray[np.int_]:
        """Sample indices 0..upto (inclusive; default: the shown sample) thinned to at most
        ``max_points`` evenly spaced indices, always ending at ``upto``."""
        last = self.index if upto is None else min(max(int(upto), 0), self.t.size - 1)
        count = last + 1
        if count <= max_points:
            return np.arange(count)
        picks = np.linspace(0, last, max(2, max_points)).round().astype(int)
        return np.unique(picks)

    def status(self) -> str:
        """One-line summary: ``t 1.234 / 5.000 s  x1  ▶``."""
        state = "playing" if self.playing else "paused"
        return f"t {self._time:6.3f} / {self.end:.3f} s  x{format_speed(self._speed)}  {state}"


def format_speed(speed: float) -> str:
    """``0.1``, ``0.25``, ``1``, ``10``: a speed without trailing zeros."""
    return f"{speed:g}"

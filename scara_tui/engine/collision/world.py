"""The collision world: a robot's bodies against a workcell's and against each other, along motions."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from scara_tui.engine.collision import motion as _motion
from scara_tui.engine.collision.distances import DistanceWorld
from scara_tui.engine.collision.motion import MotionCheck, MotionSpan, PathCheck
from scara_tui.engine.trajectory.base import Trajectory


class CollisionWorld(DistanceWorld):
    """A robot's bodies (:mod:`scara_tui.engine.bodies`) against a workcell's objects.

    The distances (:meth:`clearance`, :meth:`objects_at`, ...) are :class:`DistanceWorld`'s; this
    adds the continuous checks of motions (:mod:`scara_tui.engine.collision.motion`).

    Parameters
    ----------
    robot : Robot
    cell : Workcell or None
        ``None``: only self-collision is checked.
    """

    # ---------------------------------------------------------------- motions
    def check_motion(self, sample: Callable[[NDArray[np.float64]], NDArray[np.float64]], t0: float, t1: float, *,
                     line: int, carrying: bool = False, allowed_start: frozenset[str] = frozenset(),
                     allowed_end: frozenset[str] = frozenset(), qd_bound: ArrayLike | None = None) -> MotionCheck:
        """Check one motion continuously: ``sample(t (M,) s) -> q (M, 4)`` between t0 and t1 (s).

        ``qd_bound`` (4,) bounds |q̇| over the motion (default the robot's speed limits); see
        :func:`scara_tui.engine.collision.motion.check_motion`.
        """
        return _motion.check_motion(self, sample, t0, t1, line=line, carrying=carrying, allowed_start=allowed_start,
                                   allowed_end=allowed_end, qd_bound=qd_bound)

    def check_trajectory(self, trajectory: Trajectory, spans: Sequence[MotionSpan]) -> PathCheck:
        """Check the motions ``spans`` (:class:`MotionSpan`) of a planned :class:`Trajectory`."""
        return _motion.check_trajectory(self, trajectory, spans)

    def check_sampled(self, times: ArrayLike, q: ArrayLike, spans: Sequence[MotionSpan]) -> PathCheck:
        """Check a sampled path (times (N,) s, joints (N, 4)), e.g. a simulation's, joined linearly."""
        return _motion.check_sampled(self, times, q, spans)


def warm_up() -> float:
    """Compile the distance kernel (or load it from numba's cache) with a tiny check; returns
    the seconds taken (a few on the first run after an install, a fraction of one later)."""
    from scara_tui.engine.robot_file import load_robot
    from scara_tui.engine.workcell import load_workcell

    start = time.perf_counter()
    robot = load_robot()
    world = CollisionWorld(robot, load_workcell())
    q = np.array([robot.home(), robot.home() + 0.1])
    world.clearance(q)
    world.pair_distances(q)
    world.check_sampled([0.0, 1.0], q, [MotionSpan(0, 0.0, 1.0)])
    return time.perf_counter() - start

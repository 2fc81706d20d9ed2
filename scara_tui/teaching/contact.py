"""Contact in TEACH: where a jog into a body stops, whether a pose may be recorded, and the
current pose's nearest body.

The checks ask an engine :class:`~scara_tui.engine.collision.CollisionWorld` (the robot's
bodies against the workcell's and against each other). TEACH's one allowance is the grip: the
tool may go into a cell object of role ``part`` from above (over the part's footprint, the
world's allowed-contact rule), since a pick point lies inside the part it grips; every other
contact stops a jog and refuses a recording. The base column never moves, so its distances to
the cell are left out (a jog cannot change them); its distance to the links still counts.
Distances are SI (m) here and mm in messages.

* :func:`travel_before_contact` -- the share of a joint path the robot can travel before a
  body enters another (the jogs of :mod:`.jogging` stop there, as at a joint limit).
* :func:`record_refusal` -- why a pose cannot be recorded as a point (a body inside another).
* :func:`pose_contact` -- the nearest body pair of a pose and its signed distance;
  :func:`contact_highlight` -- the bodies a view highlights for it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from scara_tui.engine.collision import CollisionWorld

#: Roles of the cell objects the tool may enter from above (what it grips).
GRIP_ROLES = ("part",)
#: A signed distance below minus this (m) is a body inside another.
INSIDE_TOLERANCE = 1e-5
#: Largest distance (m) any point of the robot's bodies moves between two checked samples.
PATH_RESOLUTION = 0.0005
_COARSE = 64
#: The robot body that never moves: its distances to the cell are left out (a jog cannot change them).
FIXED_BODY = "base"
_TOUCH_MM = 0.05
_MAX_SAMPLES = 20000
_BISECTIONS = 40

JointPath = Callable[[NDArray[np.float64]], NDArray[np.float64]]


@dataclass(frozen=True)
class PoseContact:
    """The nearest pair of bodies of one pose.

    Attributes
    ----------
    distance : float
        Signed distance (m) between them; < 0 is the depth one is inside the other.
    robot_body : str
        The robot's body (``link1``, ``link2``, ``quill``, ``tool``, ...).
    other_body : str
        A workcell object's name, or another robot body (a self-collision).
    """

    distance: float
    robot_body: str
    other_body: str

    @property
    def near(self) -> bool:
        """There is a body to be near (False when the world has nothing to check)."""
        return math.isfinite(self.distance)

    @property
    def inside(self) -> bool:
        """One body is inside the other (beyond :data:`INSIDE_TOLERANCE`)."""
        return self.distance < -INSIDE_TOLERANCE

    @property
    def bodies(self) -> tuple[str, str]:
        return self.robot_body, self.other_body

    def describe(self) -> str:
        """``tool is 52.0 mm inside feeder``, ``tool touches feeder`` or ``link2 is 12.3 mm from base``."""
        mm = self.distance * 1000.0
        if not self.near:
            return "nothing near"
        if self.inside:
            return f"{self.robot_body} is {-mm:.1f} mm inside {self.other_body}"
        if self.distance <= INSIDE_TOLERANCE:
            return f"{self.robot_body} touches {self.other_body}"
        return f"{self.robot_body} is {mm:.1f} mm from {self.other_body}"

    def stop_reason(self, started_inside: bool = False) -> str:
        """Why a motion stopped at this contact (just past the stop): ``tool touches feeder``,
        ``tool would enter part 2.0 mm`` (a sideways entry), or, for a motion that started
        inside, ``tool would go deeper into part (2.0 mm inside)``."""
        depth = -self.distance * 1000.0
        if started_inside:
            return f"{self.robot_body} would go deeper into {self.other_body} ({depth:.1f} mm inside)"
        if depth <= _TOUCH_MM:
            return f"{self.robot_body} touches {self.other_body}"
        return f"{self.robot_body} would enter {self.other_body} {depth:.1f} mm"


def grip_allowed(world: CollisionWorld) -> frozenset[str]:
    """The cell objects the tool may enter from above in TEACH: those of a role in :data:`GRIP_ROLES`."""
    return frozenset(o.name for o in world.objects if o.role in GRIP_ROLES and not o.keep_out)


def pose_contacts(world: CollisionWorld, q: ArrayLike, allowed: frozenset[str] | None = None
                  ) -> list[PoseContact]:
    """The nearest body pair of each configuration of ``q`` (N, 4) (SI joints).

    ``allowed`` (default :func:`grip_allowed`) names the cell objects the tool may touch.
    """
    qs = np.asarray(q, dtype=float).reshape(-1, 4)
    distance, column = _nearest(world, qs, grip_allowed(world) if allowed is None else allowed)
    return [_contact(world, d, c) for d, c in zip(distance, column)]


def pose_contact(world: CollisionWorld, q: ArrayLike, allowed: frozenset[str] | None = None) -> PoseContact:
    """The nearest body pair of one configuration ``q`` (4,) (SI joints); see :func:`pose_contacts`."""
    return pose_contacts(world, np.asarray(q, dtype=float).reshape(1, 4), allowed)[0]


def contact_highlight(contact: PoseContact | None) -> frozenset[str]:
    """The bodies to highlight for a pose's nearest pair: both when they touch or one is inside
    the other, none otherwise (or without a contact)."""
    if contact is None or not contact.near or contact.distance > INSIDE_TOLERANCE:
        return frozenset()
    return frozenset(contact.bodies)


def record_refusal(world: CollisionWorld | None, q: ArrayLike) -> str | None:
    """Why the pose at joints ``q`` (4,) (SI) cannot be recorded as a point, or None when it can.

    A pose with a robot body inside a workcell object (or inside another robot body) is
    refused; the tool inside a part it grips from above is not (see :func:`grip_allowed`).
    ``world`` None (no workcell) refuses nothing.
    """
    if world is None:
        return None
    contact = pose_contact(world, q)
    if not contact.inside:
        return None
    return f"not recorded: {contact.describe()}; a point cannot be inside a body"


def travel_before_contact(world: CollisionWorld, path: JointPath) -> tuple[float, PoseContact | None]:
    """How far along ``path`` the robot moves before one body enters another.

    Parameters
    ----------
    world : CollisionWorld
    path : callable
        ``path(s)`` for shares ``s`` (M,) in 0..1 gives the joints (M, 4) (SI) along the
        motion; ``path(0)`` is the start.

    Returns
    -------
    fraction : float
        The share 0..1 of the path that stays clear: 1 when nothing is touched. Where the
        start is clear, the robot stops where a body touches another; where the start is
        already inside a body, it may move as long as it goes no deeper (so it can get out).
    contact : PoseContact or None
        The pair that stopped it, just past the stop (None when the whole path is clear);
        :meth:`PoseContact.stop_reason` says it.

    Samples are dense enough that no point of any body moves more than
    :data:`PATH_RESOLUTION` between two of them; the stop is then found by bisection.
    """
    allowed = grip_allowed(world)

    def clearance(s: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        return _nearest(world, np.asarray(path(s), dtype=float).reshape(-1, 4), allowed)

    start = float(clearance(np.zeros(1))[0][0])
    floor = min(0.0, start)
    count = _sample_count(world, path)
    shares = np.linspace(0.0, 1.0, count + 1)[1:]
    distances = clearance(shares)[0]
    bad = np.flatnonzero(distances < floor)
    if bad.size == 0:
        return 1.0, None
    good_share = 0.0 if bad[0] == 0 else float(shares[bad[0] - 1])
    bad_share = float(shares[bad[0]])
    for _ in range(_BISECTIONS):
        middle = 0.5 * (good_share + bad_share)
        if float(clearance(np.array([middle]))[0][0]) < floor:
            bad_share = middle
        else:
            good_share = middle
    distance, column = clearance(np.array([bad_share]))
    return good_share, _contact(world, float(distance[0]), int(column[0]))


def _nearest(world: CollisionWorld, qs: NDArray[np.float64], allowed: frozenset[str]
             ) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Per configuration (N, 4): the smallest signed distance (N,) over the pairs a jog can
    change (every pair but the fixed base column against the cell) and its pair's column of
    ``CollisionWorld.pair_distances`` (-1 where nothing is checked)."""
    pairs = world.pair_distances(qs, allowed=allowed)
    cells = len(world.cell_body_names)
    base = world.robot_body_names.index(FIXED_BODY) * cells
    pairs[:, base:base + cells] = np.inf
    if pairs.shape[1] == 0:
        return np.full(len(qs), np.inf), np.full(len(qs), -1, dtype=np.int64)
    column = np.argmin(pairs, axis=1)
    distance = pairs[np.arange(len(qs)), column]
    return distance, np.where(np.isfinite(distance), column, -1)


def _contact(world: CollisionWorld, distance: float, column: int) -> PoseContact:
    names = world.column_pair(int(column)) if column >= 0 else ("", "")
    return PoseContact(float(distance), *names)


def _sample_count(world: CollisionWorld, path: JointPath) -> int:
    """Samples so that no body point moves more than :data:`PATH_RESOLUTION` between two: a
    body point moves at most ``speed_levers · |Δq|`` (see ``CollisionWorld.speed_bound``)."""
    coarse = np.asarray(path(np.linspace(0.0, 1.0, _COARSE + 1)), dtype=float).reshape(-1, 4)
    moves = np.abs(np.diff(coarse, axis=0)) @ world.speed_levers()
    return int(min(_MAX_SAMPLES, max(_COARSE, math.ceil(_COARSE * float(moves.max(initial=0.0)) / PATH_RESOLUTION))))

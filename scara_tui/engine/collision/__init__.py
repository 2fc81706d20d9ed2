"""Collision and clearance: the robot's bodies against the workcell's, along every motion (SI).

Quick use::

    from scara_tui.engine import load_robot
    from scara_tui.engine.collision import CollisionWorld, MotionSpan
    from scara_tui.engine.workcell import load_workcell
    world = CollisionWorld(load_robot(), load_workcell())
    world.clearance(q)                       # (N, 4) joints -> smallest signed distance per sample
    check = world.check_trajectory(trajectory, [MotionSpan(line, t0, t1)])
    check.contacts, check.min_clearance, check.below_margin()

Bodies (:mod:`scara_tui.engine.bodies`) are vertical prisms; distances are exact
(:mod:`.geometry`, compiled in :mod:`.kernel`); the check of a motion is continuous, with a
guarantee (:mod:`.motion`).
Allowed contacts work like MoveIt's allowed-collision matrix: during a motion that starts at a
point lying on or in object O (``allowed_start``, from :meth:`CollisionWorld.objects_at`) or
ends at one (``allowed_end``), the tool and the payload (not the links, not the quill) may touch
O and what O stands on, but only while the tool's axis is over that object's footprint (a
vertical approach or depart); sweeping sideways into it from outside is a contact. Keep-out
zones allow nothing.
"""

from scara_tui.engine.collision.distances import SELF_CANDIDATES, Clearance, DistanceWorld
from scara_tui.engine.collision.motion import (
    CLEARANCE_TOLERANCE,
    DEPTH_TOLERANCE,
    Contact,
    MotionCheck,
    MotionSpan,
    PathCheck,
)
from scara_tui.engine.collision.world import CollisionWorld, warm_up

__all__ = [
    "CLEARANCE_TOLERANCE", "DEPTH_TOLERANCE", "SELF_CANDIDATES", "Clearance", "CollisionWorld", "Contact",
    "DistanceWorld", "MotionCheck", "MotionSpan", "PathCheck", "warm_up",
]

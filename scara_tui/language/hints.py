"""What to do about a motion the engine refuses: the hint of a planning diagnostic."""

from __future__ import annotations

UNREACHABLE_HINTS = {
    "outer_reach": "move the point closer to the base axis",
    "inner_dead_zone": "move the point away from the base axis",
    "stroke": "change the point's z",
    "joint_limit": "try the other hand (/L or /R) or another roll",
}


def planning_hint(message: str, linear: bool = False) -> str | None:
    low = message.lower()
    if "singular" in low:
        return ("the arm is singular stretched out at the edge of the workspace; keep straight lines "
                "away from the edge, or use GO")
    if "unreachable" in low or "dead zone" in low or "reach" in low:
        return ("the straight line leaves the workspace (the dead zone around the base or beyond the "
                "reach); add a via point around it, or use GO or JUMP")
    if "hand" in low:
        return "use GO or JUMP to change hands, then MOVE"
    if "acceleration" in low:
        if "from the tool's speed" in low:
            return "lower SPEEDS (mm/s): at this speed the arm's turning alone needs too much acceleration"
        return "lower ACCELS (mm/s²) for straight lines, ACCEL (%) for GO and JUMP"
    if "speed" in low or "velocity" in low:
        return "lower SPEEDS (mm/s) for straight lines, SPEED (%) for GO and JUMP"
    if "outside its limits" in low and linear:
        where = " (it passes too close to the base)" if "joint 2" in low else ""
        return (f"the straight line needs a joint beyond its limit on the way{where}; "
                "add a via point around it, or use GO or JUMP")
    if "limit" in low:
        return "move the point or try the other hand (/L or /R)"
    return None

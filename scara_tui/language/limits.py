"""Bounds that stop a runaway program before it eats the machine.

A program that would execute a billion statements, plan tens of thousands of motions or hours
of motion is refused with a message naming the bound, the statement that crossed it and how
to raise it. The bounds are checked while the program is compiled, before any simulation;
a FOR loop whose iteration count alone crosses ``max_statements`` is refused before its
first iteration.

Defaults (all configurable: :class:`Limits`, or the ``--max-statements``, ``--max-moves``,
``--max-motion-time`` and ``--max-steps`` options of ``scara-tui run`` / ``check``):

================== ========== ===============================================================
bound              default    what counts
================== ========== ===============================================================
max_statements     100 000    statements executed, each loop iteration counting its NEXT too
max_moves          5 000      motions planned: each MOVE target (via point), GO, JUMP, HOME
max_motion_time    3 600 s    total planned time of motion and DELAY
max_steps          4 000 000  simulation steps (motion time / dt), checked by ``run``
================== ========== ===============================================================
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Limits:
    """Runaway bounds of one program run (see the module docstring)."""

    max_statements: int = 100_000
    max_moves: int = 5_000
    max_motion_time: float = 3600.0
    max_steps: int = 4_000_000

    def __post_init__(self) -> None:
        for name in ("max_statements", "max_moves", "max_steps"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise ValueError(f"{name} must be a whole number of at least 1, got {value!r}")
        if not (self.max_motion_time > 0 and self.max_motion_time < float("inf")):
            raise ValueError(f"max_motion_time must be a positive number of seconds, got {self.max_motion_time!r}")


#: The option of ``scara-tui run`` that raises each bound (for messages).
OPTION_OF = {
    "max_statements": "--max-statements",
    "max_moves": "--max-moves",
    "max_motion_time": "--max-motion-time",
    "max_steps": "--max-steps",
}

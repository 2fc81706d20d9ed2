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
max_steps          1 600 000  simulation steps (motion time / dt), checked by ``run``
================== ========== ===============================================================

``max_steps`` is sized by memory, not by motion time: a run keeps :data:`BYTES_PER_STEP`
(304) bytes per simulated step (the time, the segment and nine (N, 4) float64 series of its
SimulationResult: reference q, q̇, q̈, simulated q, q̇, applied and commanded effort, desired and
actual pose; its evaluation keeps only figures), and a run's results may take
:data:`RESULT_MEMORY_BUDGET` (500 MB): 500 MB / 304 B = 1 644 736 steps, rounded down to
1 600 000 (486 MB): 1 600 s of motion at dt = 1 ms, the whole ``max_motion_time`` from
dt = 2.25 ms. While it runs, a simulation and its evaluation need at most about 64 bytes per
step more (590 MB of arrays at the bound; ``scara-tui run`` then peaks at about 0.75 GB RSS);
writing its CSV adds under 1 MB. ``benchmarks/bench_memory.py`` measures these figures.
"""

from __future__ import annotations

from dataclasses import dataclass


#: Memory (bytes) a run's results may take by default: its SimulationResult and evaluation.
RESULT_MEMORY_BUDGET = 500_000_000
#: Bytes a run keeps per simulated step: 8 (t) + 8 (segment) + 9 series x 4 joints x 8 bytes
#: (measured: benchmarks/bench_memory.py; tests/runs/test_memory_budget.py keeps it true).
BYTES_PER_STEP = 304
#: The default ``max_steps``: the steps whose results fit the budget, rounded down to 100 000.
DEFAULT_MAX_STEPS = RESULT_MEMORY_BUDGET // BYTES_PER_STEP // 100_000 * 100_000


@dataclass(frozen=True)
class Limits:
    """Runaway bounds of one program run (see the module docstring)."""

    max_statements: int = 100_000
    max_moves: int = 5_000
    max_motion_time: float = 3600.0
    max_steps: int = DEFAULT_MAX_STEPS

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

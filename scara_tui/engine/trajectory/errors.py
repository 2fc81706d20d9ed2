"""The trajectory package's own error type for bad arguments."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from scara_tui.engine.errors import PlanningError


class MotionArgumentError(PlanningError, ValueError):
    """A motion was asked for with invalid arguments (non-positive speed, NaN, too few poses...).

    A :class:`~scara_tui.engine.errors.PlanningError` (so front ends show its message) and a
    :class:`ValueError` (it is a bad argument). Its ``reason`` is ``"argument"``; ``time``
    and ``joint`` are usually ``None``.
    """

    def __init__(self, message: str, *, time: float | None = None, joint: int | None = None) -> None:
        super().__init__(message, reason="argument", time=time, joint=joint)


def argument_number(name: str, value: object, expected: str) -> float:
    """``value`` as a float, or MotionArgumentError "``name`` must be ``expected``, got …"."""
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise MotionArgumentError(f"{name} must be {expected}, got {value!r}") from None


def argument_array(name: str, value: object, expected: str) -> NDArray[np.float64]:
    """``value`` as a new float array, or MotionArgumentError "``name`` must be ``expected``, got …"."""
    try:
        return np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise MotionArgumentError(f"{name} must be {expected}, got {value!r}") from None

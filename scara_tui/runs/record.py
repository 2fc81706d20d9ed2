"""A simulated run as the evaluation screens and saved runs keep it (no Textual here)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


@dataclass
class RunRecord:
    """One simulated run kept for the evaluation screens.

    Attributes
    ----------
    name : str
        Shown in lists and legends, e.g. ``"demo.prg #2 (payload unknown)"``.
    program : Path or None
        The program file, or None for command-line motions.
    result : object
        The engine's ``SimulationResult``.
    evaluation : object
        The engine's ``Evaluation`` of ``result``.
    extra : dict
        Anything else the producer wants to keep (source text, display markers, ...).
    """

    name: str
    program: Path | None
    result: Any
    evaluation: Any
    extra: dict[str, Any] = field(default_factory=dict)

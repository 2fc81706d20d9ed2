"""State shared by the screens of one application session (no Textual here).

Screens ask the session and show; they do not keep their own copies of the robot's state.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from scara_tui.engine import Robot
from scara_tui.runs.record import RunRecord
from scara_tui.workspace.folder import Workspace


@dataclass
class Session:
    """The application's shared state.

    Attributes
    ----------
    workspace : Workspace
    q : ndarray, shape (4,)
        The robot's current joint configuration (SI), moved by TEACH and by commands.
    ascii_mode : bool
        Draw with ASCII instead of Braille.
    program : Path or None
        The program open in the editor / programming screen.
    runs : list of RunRecord
        Simulated runs, newest last.
    """

    workspace: Workspace
    q: NDArray[np.float64] = field(default_factory=lambda: np.zeros(4))
    ascii_mode: bool = False
    program: Path | None = None
    runs: list[RunRecord] = field(default_factory=list)

    def __post_init__(self) -> None:
        if not np.any(self.q):
            self.q = self.robot.home()
        if self.program is None:
            self.program = self.workspace.default_program()

    @property
    def robot(self) -> Robot:
        return self.workspace.robot

    @property
    def hand(self) -> str:
        """The hand of the current configuration."""
        return self.robot.hand_of(self.q)

    def set_q(self, q: NDArray[np.float64]) -> None:
        """Move the robot's current configuration (clipped to the joint limits)."""
        self.q = np.clip(np.asarray(q, dtype=float), self.robot.q_lower, self.robot.q_upper)

    def add_run(self, run: RunRecord) -> None:
        self.runs.append(run)

    @property
    def last_run(self) -> RunRecord | None:
        return self.runs[-1] if self.runs else None

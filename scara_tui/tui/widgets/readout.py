"""Live readout of the robot's joints (with a bar between each joint's limits), tool pose and
the pose's clearance (the nearest body, as TEACH's jogs see it: :mod:`scara_tui.teaching.contact`)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike
from rich.text import Text
from textual.widget import Widget

from scara_tui.core.units import fixed
from scara_tui.engine import Robot
from scara_tui.teaching import JOINT_AXES, limit_fractions
from scara_tui.teaching.contact import PoseContact, pose_contact

#: Within this share of a joint's range from a limit, the bar is drawn as a warning.
NEAR_LIMIT = 0.05


def limit_bar(fraction: float, width: int, ascii_mode: bool = False) -> str:
    """A bar ``├───●──┤`` (or ``|---o--|``) of ``width`` characters marking ``fraction`` (0..1)."""
    width = max(width, 3)
    inner = width - 2
    left, right, fill, mark = ("|", "|", "-", "o") if ascii_mode else ("├", "┤", "─", "●")
    position = min(inner - 1, max(0, int(round(fraction * (inner - 1)))))
    cells = [fill] * inner
    cells[position] = mark
    return left + "".join(cells) + right


def clearance_text(contact: PoseContact | None, margin: float | None = None) -> tuple[str, str]:
    """The clearance line and its style: ``clear 18.0 mm tool-feeder`` (dim), yellow below the
    cell's ``margin`` (m), ``INSIDE 2.0 mm tool-feeder`` in red when a body is inside another."""
    if contact is None:
        return "clear   no workcell", "dim"
    if not contact.near:
        return "clear   nothing near", "dim"
    pair = f"{contact.robot_body}-{contact.other_body}"
    mm = contact.distance * 1000.0
    if contact.inside:
        return f"INSIDE {-mm:6.1f} mm {pair}", "bold red"
    near = margin is not None and contact.distance < margin
    return f"clear  {mm:6.1f} mm {pair}", "yellow" if near else "dim"


class PoseReadout(Widget):
    """Four joint lines with limit bars, two world-pose lines (mm, degrees) and, given a
    collision world, the clearance of the pose.

    Call :meth:`show` with the robot and joints whenever they change.
    """

    DEFAULT_CSS = """
    PoseReadout { height: 7; width: 1fr; }
    """

    def __init__(self, *, id: str | None = None, classes: str | None = None) -> None:
        super().__init__(id=id, classes=classes)
        self._robot: Robot | None = None
        self._q = np.zeros(4)
        self._ascii = False
        self.contact: PoseContact | None = None
        self._margin: float | None = None

    def show(self, robot: Robot, q: ArrayLike, ascii_mode: bool = False, world=None) -> None:  # type: ignore[no-untyped-def]
        """The robot at joints ``q`` (4,) (SI); ``world`` (a CollisionWorld or None) for the clearance."""
        self._robot = robot
        self._q = np.asarray(q, dtype=float).copy()
        self._ascii = ascii_mode
        self.contact = pose_contact(world, self._q) if world is not None else None
        self._margin = (world.margin_for(self.contact.other_body)
                        if self.contact is not None and self.contact.other_body in world.cell_body_names else None)
        self.refresh()

    def render(self) -> Text:
        robot = self._robot
        text = Text(no_wrap=True, overflow="crop")
        if robot is None:
            return text
        q = self._q
        fractions = limit_fractions(robot, q)
        bar_width = max(6, self.size.width - 14)
        for j, name in enumerate(JOINT_AXES):
            value = f"{fixed(q[j] * 1000, 1, 7)}mm" if j == 2 else f"{fixed(math.degrees(q[j]), 1, 7)}° "
            near = min(fractions[j], 1 - fractions[j]) < NEAR_LIMIT
            style = "bold red" if near else ""
            text.append(f"{name} ", style="bold")
            text.append(value, style=style)
            text.append(" ")
            text.append(limit_bar(float(fractions[j]), bar_width, self._ascii), style="red" if near else "dim")
            text.append("!" if near else " ", style="bold red")
            text.append("\n")
        pose = robot.fk(q)
        text.append("X ", style="bold")
        text.append(f"{fixed(pose[0] * 1000, 1, 7)}  ")
        text.append("Y ", style="bold")
        text.append(f"{fixed(pose[1] * 1000, 1, 7)}  ")
        text.append("Z ", style="bold")
        text.append(f"{fixed(pose[2] * 1000, 1, 6)} mm\n")
        text.append("R ", style="bold")
        text.append(f"{fixed(math.degrees(pose[3]), 1, 7)}°  ")
        text.append(f"{robot.hand_of(q)} hand\n")
        line, style = clearance_text(self.contact, self._margin)
        text.append(line, style=style)
        return text

"""The sizes of the robot's drawn bodies: its collision bodies (``Robot.bodies``), so what is
drawn is what is checked, and what the framing makes room for."""

from __future__ import annotations

from dataclasses import dataclass

from scara_tui.engine.robot import Robot


@dataclass(frozen=True)
class RobotProportions:
    """Sizes of the robot's drawn bodies (m), taken from its collision bodies."""

    base_radius: float
    link_thickness: float
    link1_radius: float
    link2_radius: float
    quill_radius: float
    quill_length: float
    flange_radius: float

    @classmethod
    def of(cls, robot: Robot) -> "RobotProportions":
        b = robot.bodies
        return cls(base_radius=b.base_radius, link_thickness=b.link1_z[1] - b.link1_z[0],
                   link1_radius=b.link1_radius, link2_radius=b.link2_radius, quill_radius=b.quill_radius,
                   quill_length=b.quill_length, flange_radius=b.tool_radius)

"""The sizes of the robot's drawn bodies, derived from its dimensions (what the scene draws and
what the framing makes room for)."""

from __future__ import annotations

from dataclasses import dataclass

from scara_tui.engine.robot import Robot


@dataclass(frozen=True)
class RobotProportions:
    """Sizes of the robot's drawn bodies (m), derived from its dimensions."""

    base_radius: float
    link_thickness: float
    link1_radius: float
    link2_radius: float
    quill_radius: float
    quill_length: float
    flange_radius: float

    @classmethod
    def of(cls, robot: Robot) -> "RobotProportions":
        l1, l2, d1 = robot.link1, robot.link2, robot.base_height
        stroke = robot.joints[2].upper
        scale = min(l1, l2)
        thickness = max(0.08 * d1, 0.02)
        return cls(base_radius=0.25 * scale, link_thickness=thickness, link1_radius=0.17 * scale,
                   link2_radius=0.13 * scale, quill_radius=0.05 * scale,
                   quill_length=stroke + 2 * thickness + 0.04 * scale, flange_radius=0.10 * scale)

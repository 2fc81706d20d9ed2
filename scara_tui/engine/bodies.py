"""The robot's bodies for collision checking and drawing: vertical prisms of exact sizes (SI).

Every body is a vertical prism, a convex 2-D footprint extruded over a z interval, and is
exactly the size the robot file declares (no hidden padding; a workcell's safety margin
belongs to the cell):

* ``base`` — the column on joint 1's axis: a circle of ``base_radius`` from the floor up to
  ``base_height``;
* ``link1`` — a stadium (the segment from joint 1's axis to joint 2's, widened by
  ``link1_radius``) between the heights ``link1_z``;
* ``link2`` — a stadium from joint 2's axis to the quill's axis, ``link2_radius``, ``link2_z``;
* ``quill`` — a circle of ``quill_radius`` on the quill axis, from the flange (z = d1 − d3) up
  ``quill_length``: it moves with d3;
* ``tool`` — a circle of diameter ``tool_size[0]`` (``tool_shape`` ``"cylinder"``) or a
  ``tool_size`` rectangle turning with the tool roll (``"box"``), from the flange down to the
  tool centre point (its length is the robot's ``tool_length``);
* ``payload`` — the carried part while the payload mass is above 0: a ``payload_size`` box
  turning with the roll, centred on the tool axis, its top face at the tool centre point.
"""

from __future__ import annotations

from dataclasses import dataclass

#: The robot's body names, in the order :class:`~scara_tui.engine.collision.CollisionWorld` uses.
BODY_NAMES = ("base", "link1", "link2", "quill", "tool", "payload")
TOOL_SHAPES = ("cylinder", "box")


@dataclass(frozen=True)
class RobotBodies:
    """Sizes of the robot's collision bodies (m); see the module docstring for their shapes.

    Attributes
    ----------
    base_radius, base_height : float
        The base column (from z = 0 to ``base_height``).
    link1_radius, link2_radius : float
        Half widths of the link stadiums.
    link1_z, link2_z : tuple (low, high)
        World heights of the links' bottom and top faces.
    quill_radius, quill_length : float
        The quill shaft, from the flange upward.
    tool_shape : {"cylinder", "box"}
    tool_size : tuple (x, y)
        The tool's extent along its own x and y (a cylinder's is (2r, 2r)).
    payload_size : tuple (x, y, z)
        The carried part's box.
    """

    base_radius: float
    base_height: float
    link1_radius: float
    link1_z: tuple[float, float]
    link2_radius: float
    link2_z: tuple[float, float]
    quill_radius: float
    quill_length: float
    tool_shape: str
    tool_size: tuple[float, float]
    payload_size: tuple[float, float, float]

    @property
    def tool_radius(self) -> float:
        """The tool's radius (m) for a cylinder; the half diagonal of a box tool."""
        if self.tool_shape == "cylinder":
            return self.tool_size[0] / 2.0
        return 0.5 * float((self.tool_size[0] ** 2 + self.tool_size[1] ** 2) ** 0.5)

    @property
    def payload_radius(self) -> float:
        """Half the payload box's horizontal diagonal (m): its farthest point from the tool axis."""
        return 0.5 * float((self.payload_size[0] ** 2 + self.payload_size[1] ** 2) ** 0.5)


def default_bodies(base_height: float, link1: float, link2: float, stroke: float) -> RobotBodies:
    """Bodies for a robot file without ``bodies``: proportions of its dimensions (m).

    Parameters
    ----------
    base_height, link1, link2 : float
        d1, L1 and L2 (m).
    stroke : float
        The quill's stroke (m), joint 3's upper limit.
    """
    scale = min(link1, link2)
    thickness = max(0.08 * base_height, 0.02)
    d1 = base_height
    return RobotBodies(
        base_radius=0.25 * scale, base_height=d1,
        link1_radius=0.17 * scale, link1_z=(d1, d1 + thickness),
        link2_radius=0.13 * scale, link2_z=(d1 + thickness, d1 + 2 * thickness),
        quill_radius=0.05 * scale, quill_length=stroke + 2 * thickness + 0.04 * scale,
        tool_shape="cylinder", tool_size=(0.2 * scale, 0.2 * scale),
        payload_size=(0.03, 0.03, 0.02),
    )

"""Layers of the scene and their drawing priority, with the default colours.

Every drawn cell carries one layer id. Where several layers fall into one cell, the one with
the **highest id wins** the cell's colour (and, in ASCII, its character); in Braille the dots
of all layers are merged. The order, lowest first: floor grid, workspace overlay, world axes,
joint axes, workcell, robot, tool mark, desired trace, actual trace, via points, highlight.
"""

from __future__ import annotations

from enum import IntEnum


class Layer(IntEnum):
    """Layer ids (uint8), in increasing priority."""

    EMPTY = 0
    GRID = 1
    WORKSPACE = 2
    AXIS_X = 3
    AXIS_Y = 4
    AXIS_Z = 5
    JOINT_AXES = 6
    WORKCELL = 7
    ROBOT = 8
    TOOL = 9
    TRACE_DESIRED = 10
    TRACE_ACTUAL = 11
    VIA = 12
    HIGHLIGHT = 13


#: Rich-style strings per layer for the widget (strings only: this package imports no Rich).
STYLES: dict[int, str] = {
    Layer.EMPTY: "",
    Layer.GRID: "#4e5a65",
    Layer.WORKSPACE: "#8a6fbf",
    Layer.AXIS_X: "#e05050",
    Layer.AXIS_Y: "#50c050",
    Layer.AXIS_Z: "#5080ff",
    Layer.JOINT_AXES: "#7a7a7a",
    Layer.WORKCELL: "#c8a050",
    Layer.ROBOT: "#e8e8e8",
    Layer.TOOL: "#40d0d0",
    Layer.TRACE_DESIRED: "#50a0ff",
    Layer.TRACE_ACTUAL: "#ffa040",
    Layer.VIA: "#ffff60",
    Layer.HIGHLIGHT: "bold #ff3030",
}

#: ANSI SGR colour codes per layer for plain terminal output (``scara-tui render``).
SGR: dict[int, str] = {
    Layer.EMPTY: "",
    Layer.GRID: "90",
    Layer.WORKSPACE: "35",
    Layer.AXIS_X: "31",
    Layer.AXIS_Y: "32",
    Layer.AXIS_Z: "34",
    Layer.JOINT_AXES: "37",
    Layer.WORKCELL: "33",
    Layer.ROBOT: "97",
    Layer.TOOL: "96",
    Layer.TRACE_DESIRED: "94",
    Layer.TRACE_ACTUAL: "93",
    Layer.VIA: "1;33",
    Layer.HIGHLIGHT: "1;91",
}

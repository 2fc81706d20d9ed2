"""Layers of the scene and their drawing priority, with the default colours.

Every drawn cell carries one layer id. Where several layers fall into one cell, the one with
the **highest id wins** the cell's colour (and, in ASCII, its character). The order, lowest
first: floor grid, workspace overlay, world axes, joint axes, workcell, robot, tool mark,
desired trace, actual trace, via points, highlight.

In Braille the dots of the layers in a cell are merged, except that a layer of a lower
:data:`RANK` than the cell's winner gives up its dots there: the floor grid and the axes never
clutter a cell the workcell or the robot draws in, and the workcell never clutters the robot.
Layers of :data:`DOTTED` are drawn with every other dot, so they stay in the background.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np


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
    Layer.GRID: "#3a444d",
    Layer.WORKSPACE: "#8a6fbf",
    Layer.AXIS_X: "#e05050",
    Layer.AXIS_Y: "#50c050",
    Layer.AXIS_Z: "#5080ff",
    Layer.JOINT_AXES: "#7a7a7a",
    Layer.WORKCELL: "#c8a050",
    Layer.ROBOT: "bold #ffffff",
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


#: Occlusion rank per layer id (uint8, 256 entries): 0 background (grid, workspace, world
#: axes), 1 surroundings (joint axes, workcell), 2 the robot and everything drawn on it.
RANK = np.full(256, 2, dtype=np.uint8)
RANK[[Layer.EMPTY, Layer.GRID, Layer.WORKSPACE, Layer.AXIS_X, Layer.AXIS_Y, Layer.AXIS_Z]] = 0
RANK[[Layer.JOINT_AXES, Layer.WORKCELL]] = 1

#: Layers drawn as dotted lines (every other dot along the line's major axis).
DOTTED: tuple[int, ...] = (Layer.GRID,)
DOTTED_MASK = np.zeros(256, dtype=bool)
DOTTED_MASK[list(DOTTED)] = True

#: ASCII character used for every cell of a layer whatever the lines' directions: the grid is
#: dotted, and the highlight (the bodies in contact) is ``#`` so it shows without colour.
ASCII_FIXED: dict[int, str] = {Layer.GRID: ".", Layer.HIGHLIGHT: "#"}

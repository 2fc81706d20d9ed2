"""The teach pendant's logic, free of Textual: jogging, the hand switch and taught points.

Jogging (seed §6.1): one button per axis moves the robot by a step, either one joint at a time
(``"joint"`` mode: θ1, θ2, d3, θ4) or along a world axis (``"world"`` mode: X, Y, Z and the
tool roll R) with the other world coordinates held. A joint jog that would pass a limit stops
at the limit; a world jog stops where the straight line leaves the workspace. Either way the
result carries a message saying what stopped it.

Taught points live in a :class:`PointBook` (an ordered, case-insensitive name -> point table
with a record of what was last loaded or saved); :class:`PointsFile` ties a book to the
workspace's points file through the language's ``load_points``/``save_points`` and notices
when someone else changed the file (mtime + SHA-256), so :func:`merge_points` can merge
instead of overwriting.

All joint vectors are SI (rad, rad, m, rad); people's units (mm, degrees) appear only in
step sizes, points and messages.
"""

from __future__ import annotations

from scara_tui.teaching.jogging import (
    JOINT_AXES,
    STEP_LEVELS,
    STEPS,
    WORLD_AXES,
    Hand,
    JogMode,
    JogResult,
    StepSize,
    axis_names,
    ease,
    interpolate_joints,
    jog,
    jog_joint,
    jog_world,
    joint_text,
    limit_fractions,
    other_hand,
    step_increment,
    step_text,
    switch_hand,
    world_text,
)
from scara_tui.teaching.merging import Conflict, MergeResult, merge_points
from scara_tui.teaching.point_book import PointBook, TeachError, point_from_q, q_for_point, same_point
from scara_tui.teaching.points_file import FileStamp, PointsChangedOnDisk, PointsFile, file_stamp

__all__ = [
    "Conflict", "FileStamp", "Hand", "JOINT_AXES", "JogMode", "JogResult", "MergeResult", "PointBook",
    "PointsChangedOnDisk", "PointsFile", "STEPS", "STEP_LEVELS", "StepSize", "TeachError",
    "WORLD_AXES", "axis_names", "ease", "file_stamp", "interpolate_joints", "jog", "jog_joint",
    "jog_world", "joint_text", "limit_fractions", "merge_points", "other_hand", "point_from_q",
    "q_for_point", "same_point", "step_increment", "step_text", "switch_hand", "world_text",
]

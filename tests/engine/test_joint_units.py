"""The one table of joint names and units (scara_tui.core.units) and the engine's use of it."""

from __future__ import annotations

import math

import numpy as np

from scara_tui.core import units
from scara_tui.engine import load_robot
from scara_tui.engine.result import limit_events

ROBOT = load_robot()


def test_the_columns_are_the_table():
    assert units.JOINT_NAMES == ("θ1", "θ2", "d3", "θ4")
    assert units.JOINT_IDS == ("theta1", "theta2", "d3", "theta4")
    assert units.JOINT_UNITS == ("deg", "deg", "mm", "deg")
    assert units.JOINT_RATE_UNITS == ("deg/s", "deg/s", "mm/s", "deg/s")
    assert units.JOINT_SUFFIXES == ("°", "°", " mm", "°")
    assert units.EFFORT_NAMES == ("torque", "torque", "force", "torque")
    assert units.EFFORT_UNITS == ("N·m", "N·m", "N", "N·m")
    assert units.EFFORT_UNITS_ASCII == ("N*m", "N*m", "N", "N*m")
    assert units.EFFORT_IDS == ("nm", "nm", "n", "nm")
    np.testing.assert_array_equal(units.JOINT_SCALE, [180 / math.pi, 180 / math.pi, 1000.0, 180 / math.pi])
    assert [j.kind == "prismatic" for j in ROBOT.joints] == [u.unit == "mm" for u in units.JOINTS]


def test_conversions_round_trip_and_keep_the_shape():
    q = np.array([[math.pi / 2, -math.pi / 4, 0.125, math.pi]])
    np.testing.assert_allclose(units.joints_to_human(q), [[90.0, -45.0, 125.0, 180.0]])
    np.testing.assert_allclose(units.joints_from_human(units.joints_to_human(q)), q)
    pose = np.array([0.3, -0.2, 0.1, math.pi / 6])
    np.testing.assert_allclose(units.pose_to_human(pose), [300.0, -200.0, 100.0, 30.0])
    np.testing.assert_allclose(units.pose_from_human(units.pose_to_human(pose)), pose)


def test_messages_use_the_table():
    t = np.array([0.0, 0.001, 0.002])
    q = np.tile(ROBOT.home(), (3, 1))
    q[1:, 2] = -0.002
    (event,) = limit_events(t, q, ROBOT.q_lower, ROBOT.q_upper, np.zeros(3, dtype=np.int64))
    assert "joint 3 (d3)" in event.message and "-2.0 mm" in event.message and "[0.0 mm, 250.0 mm]" in event.message

"""Shared fixtures."""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("NO_COLOR", "")  # tests read plain text unless they set colour themselves
os.environ.pop("NO_COLOR", None)


@pytest.fixture(scope="session")
def robot():
    """The bundled default robot (SI units)."""
    from scara_tui.engine import load_robot

    return load_robot()

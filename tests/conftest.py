"""Shared fixtures."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def robot():
    """The bundled default robot (SI units)."""
    from scara_tui.engine import load_robot

    return load_robot()

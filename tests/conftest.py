"""Shared fixtures, and the suite's parallel run (pytest-xdist, see pyproject.toml)."""

from __future__ import annotations

import pytest


def pytest_addoption(parser, pluginmanager):
    """pyproject.toml's addopts ask pytest-xdist for ``-n auto --dist loadgroup``. Without
    xdist (``-p no:xdist``, or not installed) accept those two options and ignore them, so
    the suite runs in one process instead of stopping at "unrecognized arguments"."""
    if pluginmanager.has_plugin("xdist"):
        return
    group = parser.getgroup("xdist-absent", "pytest-xdist is not active: these are ignored")
    # _addoption: pytest reserves lowercase short options; xdist registers its -n this way too
    group._addoption("-n", "--numprocesses", dest="numprocesses", default=None,
                     help="ignored: pytest-xdist is not active")
    group.addoption("--dist", dest="dist", default="no", help="ignored: pytest-xdist is not active")


@pytest.fixture(scope="session")
def robot():
    """The bundled default robot (SI units)."""
    from scara_tui.engine import load_robot

    return load_robot()

"""Fixtures shared by the screen tests; a test module's own ``workspace`` fixture overrides this one."""

from __future__ import annotations

import pytest


@pytest.fixture
def workspace(tmp_path):
    """The smallest workspace: one program, ``demo.prg``, that goes HOME."""
    folder = tmp_path / "ws"
    folder.mkdir()
    (folder / "demo.prg").write_text("HOME\n")
    return folder

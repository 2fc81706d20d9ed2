"""The end-to-end tests drive real terminals (tmux on private sockets) and a real sshd on a
loopback port. Under pytest-xdist (``--dist loadgroup``, pyproject.toml) they all share the
group "e2e": one worker runs them one after another, never two at once, while the other
workers run the in-process tests."""

from __future__ import annotations

from pathlib import Path

import pytest

E2E_GROUP = "e2e"
_HERE = Path(__file__).resolve().parent


def pytest_collection_modifyitems(config, items):
    for item in items:
        if _HERE in Path(str(item.path)).resolve().parents:
            item.add_marker(pytest.mark.xdist_group(E2E_GROUP))

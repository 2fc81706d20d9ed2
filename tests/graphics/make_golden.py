"""Regenerate the golden frames of tests/graphics/test_gfx_golden.py (then look at them!).

Usage: ``/work/venv/bin/python tests/graphics/make_golden.py``; review ``git diff`` of
``tests/graphics/golden/`` before committing.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

if __name__ == "__main__":
    os.environ["UPDATE_GOLDEN"] = "1"
    here = Path(__file__).parent
    sys.exit(pytest.main(["-q", str(here / "test_gfx_golden.py")]))

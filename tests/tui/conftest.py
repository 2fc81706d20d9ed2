"""The TUI tests share the screen tests' helpers (tests/screens/screen_support.py)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "screens"))

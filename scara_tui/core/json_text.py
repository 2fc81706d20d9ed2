"""JSON documents as the project writes them (reports, saved runs, ``check --json``): valid
JSON always, so a figure that is not finite (a diverged run's) is written as ``null``,
never as the ``NaN`` or ``Infinity`` that JSON does not have."""

from __future__ import annotations

import json
import math
from typing import Any


def finite_or_none(value: Any) -> Any:
    """``value`` with every non-finite float inside it (lists, tuples, mappings) made None."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {key: finite_or_none(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_or_none(item) for item in value]
    return value


def json_text(document: Any) -> str:
    """``document`` as indented UTF-8 JSON text ending in a line break (non-finite numbers
    as ``null``)."""
    return json.dumps(finite_or_none(document), indent=2, ensure_ascii=False, allow_nan=False) + "\n"

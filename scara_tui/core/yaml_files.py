"""Reading the project's YAML files (robot, points, workcell, keymap) and validating them.

* YAML is always read with the safe loader (libyaml's when installed: a large file parses
  in a fraction of the time); syntax errors, a key given twice in one mapping and nesting
  deeper than :data:`MAX_YAML_DEPTH` become a :class:`RobotFileError` naming the file, line
  and column.
* :class:`Fields` walks a mapping and turns a missing key, a wrong type or an out-of-range
  value into one clear error that names the file and the dotted key.
"""

from __future__ import annotations

import math
import os
import re
from typing import Any

import yaml

from scara_tui.core.errors import RobotFileError
from scara_tui.core.fileio import UnreadableFile, read_bounded

#: Largest robot or workcell YAML file read (bytes); such files are a few kilobytes.
MAX_YAML_BYTES = 1_000_000


#: Deepest nesting of lists and mappings read; the project's files nest three or four levels.
MAX_YAML_DEPTH = 100


class _SafeLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """The safe loader that refuses a key given twice in one mapping (YAML's rule; PyYAML would
    keep the last one silently) and nesting deeper than :data:`MAX_YAML_DEPTH`."""

    def construct_document(self, node: yaml.Node) -> Any:
        _check_depth(node)
        return super().construct_document(node)

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: dict[Any, yaml.Node] = {}
        for key_node, _value in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                first = seen.setdefault(key, key_node)
            except TypeError:  # an unhashable key: the base class reports it
                continue
            if first is not key_node:
                raise yaml.constructor.ConstructorError(
                    None, None, f"the key {key!r} is given twice (first at line {first.start_mark.line + 1})",
                    key_node.start_mark)
        return super().construct_mapping(node, deep=deep)


def _check_depth(root: yaml.Node) -> None:
    """Refuse nesting deeper than :data:`MAX_YAML_DEPTH` (without recursion)."""
    pending: list[tuple[yaml.Node, int]] = [(root, 1)]
    seen: set[int] = set()
    while pending:
        node, depth = pending.pop()
        if id(node) in seen:  # an alias: already walked
            continue
        seen.add(id(node))
        if depth > MAX_YAML_DEPTH:
            raise yaml.constructor.ConstructorError(
                None, None, f"the lists and mappings nest deeper than {MAX_YAML_DEPTH} levels", node.start_mark)
        if isinstance(node, yaml.SequenceNode):
            pending.extend((child, depth + 1) for child in node.value)
        elif isinstance(node, yaml.MappingNode):
            for key, value in node.value:
                pending.append((key, depth + 1))
                pending.append((value, depth + 1))


def load_yaml_text(text: str, path: str) -> Any:
    """Parse YAML text with the safe loader.

    Raises
    ------
    RobotFileError
        On a YAML syntax error, a key given twice in one mapping or too deep a nesting, with
        ``line L, column C`` (1-based) in the message.
    """
    try:
        return yaml.load(text, Loader=_SafeLoader)  # noqa: S506 - a subclass of the safe loader
    except RecursionError:
        raise RobotFileError(path, "", f"the YAML nests deeper than {MAX_YAML_DEPTH} levels") from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = exc.problem or str(exc)
        if isinstance(exc, yaml.constructor.ConstructorError):
            raise RobotFileError(path, where, problem) from None
        raise RobotFileError(path, where, f"YAML syntax error: {problem}") from None
    except yaml.YAMLError as exc:  # pragma: no cover - other YAML errors carry no mark
        raise RobotFileError(path, "", f"YAML error: {exc}") from None


def load_yaml_file(path: str | os.PathLike[str], max_bytes: int = MAX_YAML_BYTES,
                   what: str = "a YAML file") -> Any:
    """Read and parse a YAML file (a regular file of at most ``max_bytes``).

    A missing, unreadable, oversized or non-regular file (a device, a FIFO) is a
    :class:`RobotFileError` naming the file; ``what`` names the kind of file in the size message.
    """
    name = str(path)
    try:
        data = read_bounded(path, max_bytes, what)
    except UnreadableFile as exc:
        raise RobotFileError(name, "", exc.message) from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise RobotFileError(name, "", "not a UTF-8 text file") from None
    return load_yaml_text(text, name)


class Fields:
    """A validating view of one mapping in a file.

    Parameters
    ----------
    data : object
        The parsed value; it must be a mapping.
    path : str
        File name for messages.
    prefix : str
        Dotted key of this mapping inside the file ("" for the top level).
    """

    def __init__(self, data: Any, path: str, prefix: str = "") -> None:
        self.path = path
        self.prefix = prefix
        if not isinstance(data, dict):
            raise RobotFileError(path, prefix, f"expected a mapping, got {_kind(data)}")
        self.data = data

    def key(self, name: str) -> str:
        """The dotted key of ``name`` inside this mapping."""
        return f"{self.prefix}.{name}" if self.prefix else name

    def error(self, name: str, message: str) -> RobotFileError:
        """An error located at key ``name``."""
        return RobotFileError(self.path, self.key(name), message)

    def has(self, name: str) -> bool:
        return name in self.data

    def sub(self, name: str) -> "Fields":
        """The nested mapping at ``name`` (required)."""
        if name not in self.data:
            raise self.error(name, "missing")
        return Fields(self.data[name], self.path, self.key(name))

    def optional_sub(self, name: str) -> "Fields | None":
        return self.sub(name) if name in self.data else None

    def number(self, name: str, default: float | None = None, *, minimum: float | None = None,
               maximum: float | None = None, smallest: float | None = None,
               positive: bool = False, allow_none: bool = False) -> float:
        """A finite real number at ``name``.

        ``default`` makes the key optional; ``minimum`` and ``maximum`` are inclusive;
        ``positive`` means > 0; ``smallest`` refuses magnitudes between 0 and it (a mass of
        1e-320 kg is a typo, not a light part).
        """
        if name not in self.data or (allow_none and self.data[name] is None):
            if default is None:
                raise self.error(name, "missing")
            return float(default)
        value = self.data[name]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            hint = _yaml_number_hint(value)
            raise self.error(name, f"expected a number, got {_kind(value)}{hint}")
        try:
            value = float(value)
        except OverflowError:
            raise self.error(name, "is too large a number") from None
        if not math.isfinite(value):
            raise self.error(name, "must be a finite number")
        if positive and value <= 0:
            raise self.error(name, f"must be greater than 0, got {value:g}")
        if minimum is not None and value < minimum:
            raise self.error(name, f"must be at least {minimum:g}, got {value:g}")
        if maximum is not None and value > maximum:
            raise self.error(name, f"must be at most {maximum:g}, got {value:g}")
        if smallest is not None and 0 < abs(value) < smallest:
            raise self.error(name, f"must be 0 or at least {smallest:g} in size, got {value:g}")
        return value

    def numbers(self, name: str, n: int, *, maximum: float, positive: bool = False, unit: str = "mm") -> list[float]:
        """A list of exactly ``n`` finite numbers at ``name`` (required), each of magnitude at most
        ``maximum`` (in ``unit``, named in the message); ``positive`` means every one > 0."""
        if name not in self.data:
            raise self.error(name, "missing")
        raw = self.data[name]
        if not isinstance(raw, list) or len(raw) != n:
            raise self.error(name, f"expected a list of {n} numbers, e.g. [{', '.join(['0'] * n)}]")
        out = []
        for value in raw:
            try:
                plausible = (not isinstance(value, bool) and isinstance(value, (int, float))
                             and math.isfinite(value) and abs(value) <= maximum)
            except OverflowError:
                plausible = False
            if not plausible:
                shown = value if not isinstance(value, int) or abs(value) < 10 ** 20 else "a number that large"
                raise self.error(name, f"every entry must be a finite number of at most {maximum:g} {unit}, "
                                       f"got {shown!r}")
            if positive and value <= 0:
                raise self.error(name, f"every entry must be greater than 0, got {value!r}")
            out.append(float(value))
        return out

    def text(self, name: str, default: str | None = None, choices: tuple[str, ...] | None = None) -> str:
        """A string at ``name``, optionally one of ``choices``."""
        if name not in self.data:
            if default is None:
                raise self.error(name, "missing")
            return default
        value = self.data[name]
        if not isinstance(value, str):
            raise self.error(name, f"expected text, got {_kind(value)}")
        if choices is not None and value not in choices:
            raise self.error(name, f"must be one of {', '.join(choices)}, got {value!r}")
        return value

    def reject_unknown(self, allowed: set[str] | tuple[str, ...]) -> None:
        """Fail on a key that is not ``allowed`` (catches typos like ``mas_kg``)."""
        for name in self.data:
            if name not in allowed:
                hint = _closest(str(name), allowed)
                extra = f" (did you mean {hint}?)" if hint else ""
                raise self.error(str(name), f"unknown key{extra}")


_EXPONENT_NUMBER = re.compile(r"([+-]?)([0-9][0-9_]*)(?:\.([0-9_]*))?[eE]([+-]?)([0-9]+)")


def _yaml_number_hint(value: Any) -> str:
    """A hint for numbers YAML 1.1 reads as text: an exponent needs a point and a sign.

    ``1e300``, ``1.5e3`` and ``2E5`` are strings to YAML 1.1 (PyYAML); ``1.0e+300`` is a number.
    Returns "" when ``value`` is not such a number.
    """
    if not isinstance(value, str):
        return ""
    match = _EXPONENT_NUMBER.fullmatch(value.strip())
    if match is None:
        return ""
    sign, whole, fraction, exp_sign, exponent = match.groups()
    fixed = f"{sign}{whole}.{fraction or '0'}e{exp_sign or '+'}{exponent}"
    return f" (YAML reads {value.strip()} as text: write it as {fixed})"


def _kind(value: Any) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return "true/false"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, str):
        return f"text {value!r}"
    return type(value).__name__


def _closest(word: str, candidates: set[str] | tuple[str, ...]) -> str | None:
    import difflib

    match = difflib.get_close_matches(word, list(candidates), n=1, cutoff=0.6)
    return match[0] if match else None

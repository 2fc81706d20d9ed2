"""The workspace state file: what a session leaves for the next one to pick up.

``.scara-tui/state.json`` in the workspace holds the current program, the session's runs (as
references to saved run files: ``results/*.json`` the user saved or loaded, or the copies the
app keeps in ``.scara-tui/runs/``), the controller settings and, while the controller dialog
is open, the settings typed into it but not applied yet (the only part that is unsaved work:
the app offers it back; the rest is restored without asking).

The file is versioned (:data:`SCHEMA`) and written atomically; a missing file is an empty
state, a file that is not a state file (not JSON, another schema, wrong types, too large, a
FIFO, a link leading outside the workspace) is ignored with a notice, never an error. Names in
it are relative to the workspace and pass :meth:`Workspace.resolve` before use, so a state
file cannot point outside its workspace.

No Textual here; the application reads it on start and writes it when the state changes.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import Any

from scara_tui.core.fileio import UnreadableFile, atomic_write_text, read_bounded
from scara_tui.core.json_text import json_text
from scara_tui.workspace.folder import WorkspaceError, resolve_in

STATE_FOLDER = ".scara-tui"
STATE_FILE = "state.json"
#: Where the app keeps a copy of each run of a session not saved elsewhere.
RUNS_FOLDER = "runs"
SCHEMA = "scara-tui/state/1"
#: Largest state file read (bytes): a few hundred run references and a controller.
MAX_STATE_BYTES = 1_000_000
#: Most runs a state file lists (the oldest are dropped first).
MAX_STATE_RUNS = 50


@dataclass(frozen=True)
class WorkspaceState:
    """What one session leaves for the next.

    Attributes
    ----------
    program : str or None
        The current program, relative to the workspace (POSIX separators).
    runs : tuple of str
        Saved run JSON files (relative to the workspace), oldest first.
    run_numbers : dict of str to int
        The last run number given per kind (``"program"``, ``"command"``), so numbering goes on.
    controller : dict or None
        The controller settings (``ControllerConfig.to_dict()``), None for the default.
    controller_draft : dict or None
        The controller dialog's unapplied contents: ``{"values": {field: text},
        "switches": {field: bool}}``; None when the dialog is closed.
    """

    program: str | None = None
    runs: tuple[str, ...] = ()
    run_numbers: dict[str, int] = field(default_factory=dict)
    controller: dict[str, Any] | None = None
    controller_draft: dict[str, Any] | None = None

    @property
    def is_empty(self) -> bool:
        """True when there is nothing to restore."""
        return self == WorkspaceState()

    def to_document(self) -> dict[str, Any]:
        return {"schema": SCHEMA, "program": self.program, "runs": list(self.runs[-MAX_STATE_RUNS:]),
                "run_numbers": dict(self.run_numbers), "controller": self.controller,
                "controller_draft": self.controller_draft}


class StateFileError(Exception):
    """A state file that cannot be used; the message says why (for the notice)."""


def state_path(folder: Path) -> Path:
    """The state file of a workspace folder (unchecked)."""
    return Path(folder) / STATE_FOLDER / STATE_FILE


def runs_folder(folder: Path) -> Path:
    """Where the app keeps copies of a session's runs, checked to stay inside the workspace.

    Raises
    ------
    WorkspaceError
        When ``.scara-tui`` or its ``runs`` lead outside the workspace.
    """
    return resolve_in(folder, f"{STATE_FOLDER}/{RUNS_FOLDER}")


def load_state(folder: Path) -> tuple[WorkspaceState, str | None]:
    """The workspace's state, and a notice when a state file was there but ignored.

    Returns
    -------
    (WorkspaceState, str or None)
        An empty state when the file is missing or unusable; the notice names the file and
        says why it was ignored.
    """
    path = state_path(folder)
    shown = f"{STATE_FOLDER}/{STATE_FILE}"
    try:
        if not (path.exists() or path.is_symlink()):
            return WorkspaceState(), None
    except OSError as exc:
        return WorkspaceState(), f"{shown} ignored: {exc.strerror or exc}"
    try:
        resolve_in(folder, f"{STATE_FOLDER}/{STATE_FILE}")
        data = json.loads(read_bounded(path, MAX_STATE_BYTES, "the state file").decode("utf-8"))
        return parse_state(data), None
    except WorkspaceError as exc:
        return WorkspaceState(), f"{shown} ignored: {exc}"
    except UnreadableFile as exc:
        return WorkspaceState(), f"{shown} ignored: {exc.message}"
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        return WorkspaceState(), f"{shown} ignored: not JSON ({exc})"
    except StateFileError as exc:
        return WorkspaceState(), f"{shown} ignored: {exc}"


def _text_or_none(data: dict[str, Any], key: str) -> str | None:
    value = data.get(key)
    if value is not None and not isinstance(value, str):
        raise StateFileError(f"'{key}' must be text or null, got {type(value).__name__}")
    return value


def _mapping_or_none(data: dict[str, Any], key: str) -> dict[str, Any] | None:
    value = data.get(key)
    if value is not None and not isinstance(value, dict):
        raise StateFileError(f"'{key}' must be a mapping or null, got {type(value).__name__}")
    return value


def parse_state(data: Any) -> WorkspaceState:
    """A :class:`WorkspaceState` from the JSON document of a state file.

    Raises
    ------
    StateFileError
        When it is not a mapping of schema :data:`SCHEMA` with values of the right types.
    """
    if not isinstance(data, dict):
        raise StateFileError("not a state file (expected a JSON object)")
    if data.get("schema") != SCHEMA:
        raise StateFileError(f"schema {data.get('schema')!r} is not {SCHEMA!r}")
    runs = data.get("runs", [])
    if not isinstance(runs, list) or not all(isinstance(r, str) for r in runs):
        raise StateFileError("'runs' must be a list of file names")
    numbers = data.get("run_numbers", {})
    if not isinstance(numbers, dict) or not all(
            isinstance(k, str) and type(v) is int and v >= 0 for k, v in numbers.items()):
        raise StateFileError("'run_numbers' must map run kinds to whole numbers of 0 or more")
    draft = _mapping_or_none(data, "controller_draft")
    if draft is not None and not (isinstance(draft.get("values"), dict) and isinstance(draft.get("switches"), dict)):
        raise StateFileError("'controller_draft' must hold 'values' and 'switches' mappings")
    return WorkspaceState(program=_text_or_none(data, "program"), runs=tuple(runs[-MAX_STATE_RUNS:]),
                          run_numbers=dict(numbers), controller=_mapping_or_none(data, "controller"),
                          controller_draft=draft)


def save_state(folder: Path, state: WorkspaceState) -> None:
    """Write the workspace's state file atomically (creating ``.scara-tui/``).

    Raises
    ------
    WorkspaceError
        When ``.scara-tui`` leads outside the workspace, or the file cannot be written.
    """
    path = resolve_in(folder, f"{STATE_FOLDER}/{STATE_FILE}")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(path, json_text(state.to_document()))
    except OSError as exc:
        raise WorkspaceError(f"cannot write the state file {STATE_FOLDER}/{STATE_FILE}: {exc.strerror}") from None


def prune_run_copies(folder: Path, keep: tuple[str, ...]) -> list[Path]:
    """Remove the app's run copies (``.scara-tui/runs/*.json`` and their CSV) that ``keep``
    (relative names) no longer lists; returns what was removed. Never touches ``results/``."""
    try:
        copies = runs_folder(folder)
    except WorkspaceError:
        return []
    kept = {PurePosixPath(name).name for name in keep
            if PurePosixPath(name).parent.as_posix() == f"{STATE_FOLDER}/{RUNS_FOLDER}"}
    removed = []
    try:
        items = list(copies.iterdir()) if copies.is_dir() else []
    except OSError:
        return []
    for item in items:
        if item.suffix in (".json", ".csv") and item.with_suffix(".json").name not in kept and item.is_file():
            try:
                item.unlink()
                removed.append(item)
            except OSError:
                continue
    return removed


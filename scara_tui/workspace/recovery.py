"""Recovery files for the editor: unsaved work survives a crash, a kill or a dropped SSH link.

While a buffer has unsaved changes the editor writes it every few seconds — and at once on
SIGHUP (the terminal or SSH connection went away) and SIGTERM — to a recovery file in the
workspace's ``.scara-recovery/`` folder. Opening the file again offers the recovered text
back; a clean save removes the recovery file. Recovery files are written atomically, so a
kill during an autosave leaves the previous autosave intact. TEACH keeps its unsaved taught
points the same way, in files of their own suffix (:data:`POINTS_SUFFIX`), written on every
change.

Recovery files stay inside the workspace: the folder and each file pass
:func:`scara_tui.core.paths.resolve_inside` before being read, written or removed (a
``.scara-recovery`` link leading outside gets no autosave and is never read), and they are
read through :func:`scara_tui.core.fileio.read_bounded` (regular files of at most
:data:`MAX_RECOVERY_BYTES`; a FIFO or a device is skipped, never waited on).

No Textual here: the editor screen drives :class:`Autosaver` from a timer.
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from scara_tui.core.errors import ScaraError
from scara_tui.core.fileio import UnreadableFile, atomic_write_text, read_bounded
from scara_tui.workspace.folder import WorkspaceError, relative_name, resolve_in

RECOVERY_FOLDER = ".scara-recovery"
SUFFIX = ".recovery"
#: The suffix of TEACH's recovery of unsaved taught points.
POINTS_SUFFIX = ".points-recovery"
SCHEMA = "scara-tui/recovery/1"
#: Seconds between autosaves while a buffer is dirty.
AUTOSAVE_SECONDS = 2.0
#: Largest recovery file written or read (bytes): four times the largest file the editor
#: opens (2 MB), room for JSON's escapes; a larger buffer is not autosaved (the error says so).
MAX_RECOVERY_BYTES = 8_000_000


def text_digest(text: str) -> str:
    """SHA-256 of ``text`` (UTF-8), hex."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


@dataclass(frozen=True)
class Recovery:
    """A recovered buffer.

    Attributes
    ----------
    relative : str
        The edited file, relative to the workspace (POSIX separators).
    text : str
        The buffer as it was at the last autosave.
    saved_at : float
        When it was written (seconds since the epoch).
    base_digest : str or None
        SHA-256 of the file on disk when editing began (None for a file not yet saved).
    path : Path
        The recovery file itself.
    """

    relative: str
    text: str
    saved_at: float
    base_digest: str | None
    path: Path

    def describe_age(self, now: float | None = None) -> str:
        """``"12 s ago"``, ``"5 min ago"``, ``"3 h ago"`` or the date."""
        seconds = max(0.0, (time.time() if now is None else now) - self.saved_at)
        if seconds < 90:
            return f"{seconds:.0f} s ago"
        if seconds < 90 * 60:
            return f"{seconds / 60:.0f} min ago"
        if seconds < 36 * 3600:
            return f"{seconds / 3600:.0f} h ago"
        return time.strftime("%Y-%m-%d %H:%M", time.localtime(self.saved_at))


def _encode(relative: str) -> str:
    return relative.replace("%", "%25").replace("/", "%2F")


def _decode(name: str) -> str:
    return name.replace("%2F", "/").replace("%25", "%")


class RecoveryStore:
    """The recovery files of one workspace folder.

    Parameters
    ----------
    workspace_folder : Path
        The workspace; recovery files go to ``<folder>/.scara-recovery/``.
    suffix : str
        The recovery files' suffix: :data:`SUFFIX` for the editor's buffers; another kind of
        unsaved work (TEACH's points: :data:`POINTS_SUFFIX`) keeps its own, so two kinds
        for one file never overwrite each other.
    """

    def __init__(self, workspace_folder: Path, suffix: str = SUFFIX) -> None:
        self.workspace_folder = Path(workspace_folder)
        self.folder = self.workspace_folder / RECOVERY_FOLDER
        self.suffix = suffix

    def relative_name(self, path: Path) -> str:
        """``path`` relative to the workspace, with POSIX separators (ValueError when outside)."""
        found = relative_name(self.workspace_folder, path)
        if found is None:
            raise ValueError(f"{path} is not inside the workspace")
        return found

    def path_for(self, relative: str) -> Path:
        """The recovery file of a workspace file (unchecked; see :meth:`checked_path`)."""
        return self.folder / f"{_encode(relative)}{self.suffix}"

    def checked_path(self, relative: str) -> Path:
        """:meth:`path_for`, after checking the folder and the file stay inside the workspace.

        Raises
        ------
        WorkspaceError
            When ``.scara-recovery`` or the recovery file leads outside the workspace (a link),
            into a link loop, or the name is too long.
        """
        resolve_in(self.workspace_folder, RECOVERY_FOLDER)
        path = self.path_for(relative)
        resolve_in(self.workspace_folder, f"{RECOVERY_FOLDER}/{path.name}")
        return path

    def _inside(self) -> bool:
        try:
            resolve_in(self.workspace_folder, RECOVERY_FOLDER)
        except WorkspaceError:
            return False
        return True

    def save(self, relative: str, text: str, base_digest: str | None) -> Path:
        """Write the buffer's recovery file atomically.

        Raises
        ------
        OSError
            When the folder cannot be created or written (disk full, permissions).
        WorkspaceError
            When the recovery folder or file leads outside the workspace, or the record would
            be larger than :data:`MAX_RECOVERY_BYTES`.
        """
        target = self.checked_path(relative)
        record = {"schema": SCHEMA, "file": relative, "saved_at": time.time(),
                  "base_sha256": base_digest, "text": text}
        document = json.dumps(record, ensure_ascii=False)
        size = len(document.encode("utf-8", "surrogatepass"))
        if size > MAX_RECOVERY_BYTES:
            raise WorkspaceError(f"{relative}: the unsaved text is too large to autosave "
                                 f"({size} bytes; recovery files may be at most {MAX_RECOVERY_BYTES} bytes)")
        self.folder.mkdir(exist_ok=True)
        atomic_write_text(target, document)
        return target

    def load(self, relative: str) -> Recovery | None:
        """The recovery of a file, or None (also for an unreadable recovery file, or one
        leading outside the workspace)."""
        try:
            path = self.checked_path(relative)
        except WorkspaceError:
            return None
        return self._read(path)

    def discard(self, relative: str) -> None:
        """Remove a file's recovery (no error when there is none; a recovery folder leading
        outside the workspace is left alone)."""
        if not self._inside():
            return
        try:
            self.path_for(relative).unlink()   # a link is removed itself, never followed
        except FileNotFoundError:
            pass
        except OSError:
            return
        try:
            self.folder.rmdir()          # only when empty
        except OSError:
            pass

    def pending(self) -> list[Recovery]:
        """Every readable recovery in the workspace, oldest first (none when the recovery
        folder leads outside the workspace)."""
        if not self._inside() or not self.folder.is_dir():
            return []
        found = [r for p in sorted(self.folder.glob(f"*{self.suffix}")) if (r := self._read(p))]
        return sorted(found, key=lambda r: r.saved_at)

    def _read(self, path: Path) -> Recovery | None:
        try:
            resolve_in(self.workspace_folder, f"{RECOVERY_FOLDER}/{path.name}")
            data = read_bounded(path, MAX_RECOVERY_BYTES, "a recovery file")
            record = json.loads(data.decode("utf-8"))
            mtime = os.stat(path).st_mtime
        except (WorkspaceError, UnreadableFile, OSError, ValueError):
            return None
        if not isinstance(record, dict) or record.get("schema") != SCHEMA \
                or not isinstance(record.get("text"), str):
            return None
        relative = record.get("file")
        if not isinstance(relative, str):
            relative = _decode(path.name[:-len(self.suffix)])
        saved_at = record.get("saved_at")
        base = record.get("base_sha256")
        return Recovery(relative, record["text"],
                        float(saved_at) if isinstance(saved_at, (int, float)) else mtime,
                        base if isinstance(base, str) else None, path)


class Autosaver:
    """Writes one buffer's recovery file while it has unsaved changes.

    Parameters
    ----------
    store : RecoveryStore
    relative : callable () -> str or None
        The buffer's file relative to the workspace (None: nothing to autosave).
    text : callable () -> str
        The buffer's current text.
    dirty : callable () -> bool
        Whether the buffer differs from its file.
    base_digest : callable () -> str or None
        Digest of the file's text when it was loaded.
    """

    def __init__(self, store: RecoveryStore, relative: Callable[[], str | None],
                 text: Callable[[], str], dirty: Callable[[], bool],
                 base_digest: Callable[[], str | None]) -> None:
        self.store = store
        self._relative = relative
        self._text = text
        self._dirty = dirty
        self._base_digest = base_digest
        self._last_written: tuple[str, str] | None = None   # (relative, digest of text)
        #: Why the last autosave failed (an OSError, or a ScaraError naming the refusal).
        self.last_error: OSError | ScaraError | None = None

    def maybe_save(self) -> bool:
        """Autosave if dirty and changed since the last autosave; True when written."""
        relative = self._relative()
        if relative is None or not self._dirty():
            return False
        text = self._text()
        stamp = (relative, text_digest(text))
        if stamp == self._last_written:
            return False
        try:
            self.store.save(relative, text, self._base_digest())
        except (OSError, ScaraError) as exc:
            self.last_error = exc
            return False
        self.last_error = None
        self._last_written = stamp
        return True

    def flush(self) -> bool:
        """Autosave now if dirty (also when unchanged since the last autosave)."""
        self._last_written = None
        return self.maybe_save()

    def forget(self) -> None:
        """After a clean save (or discard): remove the recovery file."""
        relative = self._relative()
        self._last_written = None
        if relative is not None:
            self.store.discard(relative)


def process_running(pid: int) -> bool:
    """True while process ``pid`` runs on this machine (a zombie, exited but not yet reaped,
    counts as gone): whether a recovery's session may still be writing it."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    except (OSError, OverflowError, ValueError):
        return False
    try:
        stat_line = read_bounded(f"/proc/{pid}/stat", 4096, "a process status")
        state = stat_line.rsplit(b")", 1)[1].split()[0]
    except (UnreadableFile, OSError, IndexError):
        return True                    # no /proc (not Linux): it runs, as far as we can tell
    return state != b"Z"


# ------------------------------------------------------------------ signals
_flushers: list[Callable[[], object]] = []
_previous: dict[int, object] = {}
_on_terminate: list[Callable[[], None]] = []
_HANDLED = tuple(getattr(signal, name) for name in ("SIGHUP", "SIGTERM") if hasattr(signal, name))


def register_flusher(flush: Callable[[], object]) -> None:
    """Call ``flush`` when the process is told to hang up or terminate."""
    if flush not in _flushers:
        _flushers.append(flush)


def unregister_flusher(flush: Callable[[], object]) -> None:
    if flush in _flushers:
        _flushers.remove(flush)


def flush_all() -> None:
    """Run every registered flusher, ignoring their errors (used by the signal handler)."""
    for flush in list(_flushers):
        try:
            flush()
        except Exception:  # noqa: BLE001 - a failing flusher must not stop the others
            pass


def _handle(signum: int, frame) -> None:
    flush_all()
    if signum == getattr(signal, "SIGTERM", None) and _on_terminate:
        # Terminal still there: let the application restore it; a second SIGTERM kills.
        signal.signal(signum, signal.SIG_DFL)
        for callback in list(_on_terminate):
            try:
                callback()
            except Exception:  # noqa: BLE001
                pass
        return
    previous = _previous.get(signum)
    if callable(previous):
        previous(signum, frame)
        return
    signal.signal(signum, signal.SIG_DFL)
    os.kill(os.getpid(), signum)


def install_signal_handlers(on_terminate: Callable[[], None] | None = None) -> bool:
    """Flush recoveries on SIGHUP and SIGTERM (main thread only; idempotent).

    Parameters
    ----------
    on_terminate : callable, optional
        Called after flushing on SIGTERM instead of dying at once (e.g. ask the application
        to exit so it restores the terminal). SIGHUP always ends the process after flushing.

    Returns
    -------
    bool
        False when handlers cannot be installed here (not the main thread).
    """
    if threading.current_thread() is not threading.main_thread():
        return False
    if on_terminate is not None and on_terminate not in _on_terminate:
        _on_terminate.append(on_terminate)
    for signum in _HANDLED:
        current = signal.getsignal(signum)
        if current is _handle:
            continue
        _previous[signum] = current
        signal.signal(signum, _handle)
    return True


def uninstall_signal_handlers() -> None:
    """Restore the handlers that were there before :func:`install_signal_handlers`."""
    if threading.current_thread() is not threading.main_thread():
        return
    for signum, previous in list(_previous.items()):
        if signal.getsignal(signum) is _handle:
            signal.signal(signum, previous if previous is not None else signal.SIG_DFL)
        del _previous[signum]
    _on_terminate.clear()

"""Reading and writing the project's human-edited files safely (YAML: :mod:`scara_tui.core.yaml_files`).

* :func:`read_bounded` reads regular files only, at most a given size: a device such as
  ``/dev/zero`` never ends and a FIFO waits for a writer, so anything that is not a regular
  file (after following symbolic links) is refused before it is opened; the file is opened
  without blocking, checked again on the open descriptor, and at most ``max_bytes + 1`` bytes
  are read, so a file that grows is still bounded.
* :func:`atomic_write_text` writes through a temporary file in the same folder and renames it
  over the target, so a crash leaves the old file or the new one, never a truncated one. It
  writes through symbolic links (keeping them) and writes devices and pipes directly.
  :func:`atomic_write_chunks` does the same with text given in pieces (a large CSV is never
  held whole).
"""

from __future__ import annotations

import os
import re
import stat
import tempfile
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TextIO

try:
    import fcntl
except ImportError:  # pragma: no cover - not on Windows
    fcntl = None  # type: ignore[assignment]


_OPEN_FLAGS = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)


class UnreadableFile(Exception):
    """A file cannot be read as a source: ``message`` says why in plain words (without the
    file's name, which the caller adds); ``hint`` may say what to do."""

    def __init__(self, message: str, hint: str | None = None) -> None:
        self.message = message
        self.hint = hint
        super().__init__(message)


def read_bounded(path: str | os.PathLike[str], max_bytes: int, what: str = "the file") -> bytes:
    """The bytes of the regular file ``path``, at most ``max_bytes`` of them.

    Parameters
    ----------
    path : path-like
        The file; symbolic links are followed.
    max_bytes : int
        The largest size accepted (bytes); a larger file is refused, not truncated.
    what : str
        How the size message names the file ("a program", "a points file").

    Raises
    ------
    UnreadableFile
        Missing, a folder, not a regular file (device, FIFO, socket), too large, not
        permitted or failing to read.
    """
    descriptor = _open_regular(path)
    try:
        with os.fdopen(descriptor, "rb") as handle:
            _check_open(descriptor, max_bytes, what)
            data = handle.read(max_bytes + 1)
    except OSError as exc:
        raise _unreadable(exc) from None
    if len(data) > max_bytes:
        raise _too_large(f"more than {max_bytes} bytes", what, max_bytes)
    return data


@contextmanager
def open_bounded_text(path: str | os.PathLike[str], max_bytes: int, what: str = "the file") -> Iterator[TextIO]:
    """The regular file ``path`` (at most ``max_bytes``) open for reading as UTF-8 text, for
    files too large to hold at once (a run's CSV time series): the same refusals as
    :func:`read_bounded` (checked before opening and on the open descriptor), then read as
    a stream.

    Raises
    ------
    UnreadableFile
        As :func:`read_bounded`.
    """
    descriptor = _open_regular(path)
    with os.fdopen(descriptor, "r", encoding="utf-8", newline="") as handle:
        _check_open(descriptor, max_bytes, what)
        os.set_blocking(descriptor, True)
        yield handle


def read_prefix(path: str | os.PathLike[str], max_bytes: int) -> tuple[bytes, int]:
    """The first ``max_bytes`` bytes of the regular file ``path`` and its size (for a preview).

    Like :func:`read_bounded` it refuses anything but a regular file before opening it (and
    again on the open descriptor) and opens without blocking or following a last link, but a
    larger file gives its start instead of a refusal.

    Raises
    ------
    UnreadableFile
        Missing, a folder, not a regular file, not permitted or failing to read.
    """
    descriptor = _open_regular(path, getattr(os, "O_NOFOLLOW", 0))
    try:
        with os.fdopen(descriptor, "rb") as handle:
            size = _check_open(descriptor, None, "")
            return handle.read(max_bytes), size
    except OSError as exc:
        raise _unreadable(exc) from None


def _open_regular(path: str | os.PathLike[str], extra_flags: int = 0) -> int:
    """A descriptor of the regular file ``path``, opened without blocking; anything else is
    refused before it is opened (a FIFO would wait for a writer, a device never end)."""
    try:
        _require_regular(os.stat(path).st_mode)
        return os.open(path, _OPEN_FLAGS | extra_flags)
    except OSError as exc:
        raise _unreadable(exc) from None


def _check_open(descriptor: int, max_bytes: int | None, what: str) -> int:
    """The size of the open file; refuses it if it is not (any more) a regular file or is
    larger than ``max_bytes``."""
    status = os.fstat(descriptor)
    _require_regular(status.st_mode)
    if max_bytes is not None and status.st_size > max_bytes:
        raise _too_large(f"{status.st_size} bytes", what, max_bytes)
    return status.st_size


def _unreadable(exc: OSError) -> UnreadableFile:
    if isinstance(exc, FileNotFoundError):
        return UnreadableFile("file not found")
    if isinstance(exc, IsADirectoryError):
        return UnreadableFile("is a folder, not a file")
    if isinstance(exc, PermissionError):
        return UnreadableFile("permission denied")
    return UnreadableFile(f"cannot be read: {exc.strerror or exc}")


def _require_regular(mode: int) -> None:
    if stat.S_ISDIR(mode):
        raise UnreadableFile("is a folder, not a file")
    if not stat.S_ISREG(mode):
        raise UnreadableFile("is not a regular file (a device, a FIFO or a socket)",
                             "save the text to a file and give that file's name")


def _too_large(size: str, what: str, max_bytes: int) -> UnreadableFile:
    return UnreadableFile(f"the file is {size}; {what} may be at most {max_bytes} bytes",
                          "is this the right file?")


#: The temporary files :func:`atomic_write_text` makes: ``.NAME.XXXXXXXX.tmp`` beside the target
#: (NAME cut to 50 characters so a long name still leaves room).
_TEMPORARY = re.compile(r"^\.(?P<name>.{1,50})\.[A-Za-z0-9_]{8}\.tmp$", re.S)
_TEMPORARY_NAME_CHARS = 50


def atomic_write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path``: atomically (temporary file, fsync, rename) for regular files.

    * A symbolic link is written through: the file it points to gets the text (atomically,
      its temporary file beside it) and the link itself is kept, even a dangling one.
    * A target that exists but is not a regular file (a FIFO, a terminal, ``/dev/null``,
      ``/dev/stdout``...) is opened and written directly: no temporary file, no rename, so the
      device or pipe is never replaced by a regular file. A FIFO that no process reads is
      refused (``ENXIO``) instead of waiting for a reader.
    * The file's permission bits are kept when it already exists.
    * Temporary files of this function that a killed process left beside the target (they are
      locked while written, so a live writer's are never touched) are removed.

    Raises
    ------
    OSError
        When the target (or its folder) cannot be written; e.g. IsADirectoryError for a folder,
        ENXIO for a FIFO without a reader.
    """
    atomic_write_chunks(path, lambda: (text,))


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` as :func:`atomic_write_text` writes a text (a PNG image)."""
    atomic_write_chunks(path, lambda: (data,), binary=True)


def atomic_write_chunks(path: str | os.PathLike[str], chunks: Callable[[], Iterable[Any]],
                        binary: bool = False) -> None:
    """Write the pieces ``chunks()`` yields to ``path``, one after the other, as
    :func:`atomic_write_text` writes one text: atomically for regular files (the same locked
    temporary file beside the target, fsync, rename), through symbolic links, directly to
    devices and pipes, keeping the file's permission bits.

    Only one piece is held at a time, so writing adds the memory of the largest piece, not of
    the whole text. ``chunks`` is called once, or once more (for a fresh iterable) if the
    temporary vanished before the rename. With ``binary`` the pieces are bytes, written as they are.

    Raises
    ------
    OSError
        As :func:`atomic_write_text`; an exception from ``chunks`` removes the temporary file
        and leaves the target as it was.
    """
    try:
        status = os.stat(path)
    except FileNotFoundError:
        status = None
    if status is not None and not stat.S_ISREG(status.st_mode):
        descriptor = os.open(path, os.O_WRONLY | getattr(os, "O_NONBLOCK", 0))
        os.set_blocking(descriptor, True)
        with _open_for_writing(descriptor, binary) as handle:
            for piece in chunks():
                handle.write(piece)
        return
    target = Path(os.path.realpath(path))
    folder = target.parent
    remove_stale_temporaries(folder, target.name)
    for attempt in range(2):
        tmp_name = _write_temporary_chunks(folder, target.name, chunks,
                                           status.st_mode & 0o7777 if status is not None else _new_file_mode(),
                                           binary)
        try:
            os.replace(tmp_name, target)
            break
        except FileNotFoundError:
            if attempt or not folder.is_dir():  # our temporary vanished: written again once
                raise
        except BaseException:
            _unlink(tmp_name)
            raise
    _sync_folder(folder)


def _open_for_writing(descriptor: int, binary: bool) -> Any:
    return os.fdopen(descriptor, "wb") if binary else os.fdopen(descriptor, "w", encoding="utf-8", newline="")


def _write_temporary_chunks(folder: Path, name: str, chunks: Callable[[], Iterable[Any]], mode: int,
                            binary: bool = False) -> str:
    fd, tmp_name = tempfile.mkstemp(prefix=f".{name[:_TEMPORARY_NAME_CHARS]}.", suffix=".tmp", dir=folder)
    try:
        _lock(fd)
        with _open_for_writing(fd, binary) as handle:
            for piece in chunks():
                handle.write(piece)
            handle.flush()
            os.fsync(handle.fileno())
            os.chmod(tmp_name, mode)
    except BaseException:
        _unlink(tmp_name)
        raise
    return tmp_name


def remove_stale_temporaries(folder: str | os.PathLike[str], name: str | None = None) -> list[Path]:
    """Remove the temporary files :func:`atomic_write_text` left in ``folder`` when its process
    was killed (of the file ``name`` only, or of every file); returns what was removed.

    Only files of its own pattern (``.NAME.XXXXXXXX.tmp``) that no live writer holds locked
    are removed: never another program's files, never a save in progress.
    """
    removed: list[Path] = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        match = _TEMPORARY.match(entry.name)
        if match is None or (name is not None and match.group("name") != name[:_TEMPORARY_NAME_CHARS]):
            continue
        try:
            if not entry.is_file(follow_symlinks=False):
                continue
            fd = os.open(entry.path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0))
        except OSError:
            continue
        try:
            if not _try_lock(fd):
                continue  # a writer is still at work
            if os.path.samestat(os.fstat(fd), os.stat(entry.path, follow_symlinks=False)):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
        except OSError:
            continue
        finally:
            os.close(fd)
    return removed


def _lock(fd: int) -> None:
    if fcntl is not None:
        fcntl.flock(fd, fcntl.LOCK_EX)


def _try_lock(fd: int) -> bool:
    if fcntl is None:
        return False  # without locks a writer cannot be told from a leftover: keep them
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    return True


def _unlink(name: str) -> None:
    try:
        os.unlink(name)
    except OSError:
        pass


def _sync_folder(folder: Path) -> None:
    try:
        dir_fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dir_fd)
    except OSError:
        pass
    finally:
        os.close(dir_fd)


def _read_umask() -> int:
    # os.umask can only be read by setting it; done once, at import, before any worker thread.
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


_UMASK = _read_umask()


def _new_file_mode() -> int:
    """0o666 less the umask: what ``open()`` would give a new file (mkstemp alone gives 0o600)."""
    return 0o666 & ~_UMASK

"""Reading a file a person wrote (a program, a points file), and splitting it into lines.

Lines end at CR LF, CR or LF only -- where every editor breaks them. Python's
``str.splitlines`` also breaks at form feed, vertical tab, the file/group/record separators,
NEL, U+2028 and U+2029, which editors show inside a line; :func:`split_lines` does not, so
line numbers in messages are the ones the editor shows.

Reading: regular files only, bounded.

A device such as ``/dev/zero`` never ends and a FIFO waits for a writer, and neither has a
size to check beforehand, so anything that is not a regular file (after following symbolic
links) is refused before it is opened. The file is then opened without blocking (a FIFO put
in its place meanwhile does not hang the reader), checked again on the open descriptor, and
at most ``max_bytes + 1`` bytes are read, so a file that grows is still bounded.
"""

from __future__ import annotations

import os
import re
import stat

_LINE_BREAK = re.compile(r"\r\n|\r|\n")
_OPEN_FLAGS = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)


def split_lines(text: str) -> list[str]:
    """The lines of ``text`` without their endings (CR LF, CR or LF).

    Like ``str.splitlines`` otherwise: ``""`` has no lines and a final line break does not
    start another line.
    """
    lines = _LINE_BREAK.split(text)
    if lines[-1] == "":
        lines.pop()
    return lines


def position_after(text: str) -> tuple[int, int]:
    """The 1-based (line, column) of the character that would follow ``text`` (columns count
    characters, as the lexer's do)."""
    breaks = list(_LINE_BREAK.finditer(text))
    start = breaks[-1].end() if breaks else 0
    return len(breaks) + 1, len(text) - start + 1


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
    try:
        status = os.stat(path)
        _require_regular(status.st_mode)
        descriptor = os.open(path, _OPEN_FLAGS)
        with os.fdopen(descriptor, "rb") as handle:
            status = os.fstat(handle.fileno())
            _require_regular(status.st_mode)
            if status.st_size > max_bytes:
                raise _too_large(f"{status.st_size} bytes", what, max_bytes)
            data = handle.read(max_bytes + 1)
    except FileNotFoundError:
        raise UnreadableFile("file not found") from None
    except IsADirectoryError:
        raise UnreadableFile("is a folder, not a file") from None
    except PermissionError:
        raise UnreadableFile("permission denied") from None
    except OSError as exc:
        raise UnreadableFile(f"cannot be read: {exc.strerror or exc}") from None
    if len(data) > max_bytes:
        raise _too_large(f"more than {max_bytes} bytes", what, max_bytes)
    return data


def _require_regular(mode: int) -> None:
    if stat.S_ISDIR(mode):
        raise UnreadableFile("is a folder, not a file")
    if not stat.S_ISREG(mode):
        raise UnreadableFile("is not a regular file (a device, a FIFO or a socket)",
                             "save the text to a file and give that file's name")


def _too_large(size: str, what: str, max_bytes: int) -> UnreadableFile:
    return UnreadableFile(f"the file is {size}; {what} may be at most {max_bytes} bytes",
                          "is this the right file?")

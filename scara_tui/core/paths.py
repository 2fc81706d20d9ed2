"""Keeping a file name a user wrote inside a folder: the one place that decides.

A program's ``POINTS "cell2.yaml"`` and the workspace's file names name files *of a folder*;
:func:`resolve_inside` turns such a name into the real path of a file in that folder, or
refuses it with a :class:`PathOutside` whose message names the name and says why in plain
words. It never raises anything else, whatever the name holds.

Refused:

* an absolute name (``/etc/passwd``) and any ``..`` component (``sub/../../x``), even one that
  would come back inside: a name says where it is without climbing;
* a NUL character, and a name the file system cannot encode (a lone surrogate);
* a component longer than :data:`MAX_COMPONENT_BYTES` bytes, or a name longer than
  :data:`MAX_NAME_BYTES` bytes in all (UTF-8, as the file system stores it);
* a loop of symbolic links;
* a name whose resolved path -- every symbolic link followed -- is not the folder or inside it.

The folder itself is compared by its resolved path too, so a folder reached through a link
works. The file need not exist: a name of a file still to be written resolves as well.
"""

from __future__ import annotations

import errno
import os
import pathlib

from scara_tui.core.errors import ScaraError
from scara_tui.core.text import escape_controls

__all__ = ["MAX_COMPONENT_BYTES", "MAX_NAME_BYTES", "PathOutside", "resolve_inside"]

#: The longest component (file or folder name) of a name, in bytes (NAME_MAX on Linux).
MAX_COMPONENT_BYTES = 255
#: The longest name in all, in bytes (PATH_MAX on Linux).
MAX_NAME_BYTES = 4096
#: Characters of a name shown in a message (a longer one is shortened with "…").
_SHOWN = 60


class PathOutside(ScaraError):
    """A name that does not name a file inside the folder; the message names it and says why."""


def resolve_inside(folder: str | os.PathLike[str], name: str | os.PathLike[str]) -> pathlib.Path:
    """The resolved path of ``name`` taken relative to ``folder``, refused when not inside it.

    Parameters
    ----------
    folder : path-like
        The folder that confines the name (resolved itself: symbolic links are followed).
    name : path-like
        A relative name as the user wrote it, e.g. ``"cell2.yaml"`` or ``"cells/a.yaml"``.

    Returns
    -------
    pathlib.Path
        The absolute, resolved path (every symbolic link followed): ``folder``'s resolved
        path or a path inside it. The file need not exist.

    Raises
    ------
    PathOutside
        For an absolute name, a ``..`` component, a NUL character, a name that cannot be
        encoded, a component over :data:`MAX_COMPONENT_BYTES` or a name over
        :data:`MAX_NAME_BYTES` bytes, a loop of symbolic links, or a name that resolves
        outside ``folder``; the message names ``name``.
    """
    text = _as_text(name)
    shown = _shown(text)
    if "\0" in text:
        raise PathOutside(f'"{shown}" contains a NUL character; file names cannot hold one')
    try:
        encoded = os.fsencode(text)
    except UnicodeError:
        raise PathOutside(f'"{shown}" is not a valid file name (it holds characters the file system '
                          f"cannot store)") from None
    if len(encoded) > MAX_NAME_BYTES:
        raise PathOutside(f'"{shown}" is longer than {MAX_NAME_BYTES} bytes')
    pure = pathlib.PurePath(text)
    if pure.is_absolute() or pure.anchor:
        raise PathOutside(f'"{shown}" is an absolute path; name a file inside the folder')
    if ".." in pure.parts:
        raise PathOutside(f'"{shown}" goes up a folder (".."); name a file inside the folder')
    for part in pure.parts:
        if len(os.fsencode(part)) > MAX_COMPONENT_BYTES:
            raise PathOutside(f'"{shown}" has a part longer than {MAX_COMPONENT_BYTES} bytes')
    try:
        base = pathlib.Path(folder).resolve()
        resolved = (base / pure).resolve()
    except RuntimeError:  # Python < 3.13: "Symlink loop from ..."
        raise PathOutside(f'"{shown}" leads into a loop of symbolic links') from None
    except (OSError, ValueError) as exc:
        if getattr(exc, "errno", None) == errno.ELOOP:
            raise PathOutside(f'"{shown}" leads into a loop of symbolic links') from None
        reason = getattr(exc, "strerror", None)
        raise PathOutside(f'"{shown}" cannot be resolved' + (f": {reason}" if reason else "")) from None
    if resolved != base and base not in resolved.parents:
        raise PathOutside(f'"{shown}" leads outside the folder (through a symbolic link)')
    return resolved



def _as_text(name: str | os.PathLike[str]) -> str:
    """``name`` as text (a bytes path decoded the way the file system would)."""
    value = os.fspath(name)
    return os.fsdecode(value) if isinstance(value, bytes) else value


def _shown(text: str) -> str:
    """``text`` as a message shows it: at most :data:`_SHOWN` characters, control characters
    and unencodable ones escaped."""
    cut = text if len(text) <= _SHOWN else text[:_SHOWN] + "…"
    return escape_controls(cut.encode("utf-8", "backslashreplace").decode("utf-8"))

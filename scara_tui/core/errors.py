"""The errors a user can act on, shared by every layer.

Every error a user can cause derives from :class:`ScaraError` and carries a message that
names where the problem is (file and key, line and column, time and pose, joint). Front ends
catch ``ScaraError`` and show its message; anything else is a bug.
"""

from __future__ import annotations


class ScaraError(Exception):
    """Base class of all errors a user can act on."""


class RobotFileError(ScaraError):
    """A robot (or other engine) description file is missing, malformed or invalid.

    Parameters
    ----------
    path : str
        The file, as the user named it (or ``"<builtin>"``).
    key : str
        Dotted key path inside the file, e.g. ``"links.link1.mass_kg"``; empty for the whole file.
    message : str
        What is wrong, in plain words.
    """

    def __init__(self, path: str, key: str, message: str) -> None:
        self.path = str(path)
        self.key = key
        self.message = message
        where = f"{self.path}: {key}" if key else self.path
        super().__init__(f"{where}: {message}")

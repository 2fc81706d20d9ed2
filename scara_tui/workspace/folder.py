"""A workspace: one folder holding programs, points, robot and workcell files, and results.

Every screen and the headless commands see the same robot and workcell through this class.
It never reaches outside its folder: :meth:`Workspace.resolve` refuses ``..``, absolute paths
and symlinks that lead out.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from scara_tui.core.fileio import remove_stale_temporaries
from scara_tui.core.yaml_files import load_yaml_file
from scara_tui.engine import Robot, RobotFileError, ScaraError, load_robot

ROBOT_FILE = "robot.yaml"
WORKCELL_FILE = "workcell.yaml"
POINTS_FILE = "points.yaml"
KEYMAP_FILE = "keymap.yaml"
RESULTS_FOLDER = "results"
PROGRAM_SUFFIX = ".prg"
DEMO_PROGRAM = "demo.prg"


class WorkspaceError(ScaraError):
    """A path or file operation the workspace refuses or the system failed, in plain words."""


@dataclass
class Workspace:
    """The folder a session works in.

    Parameters
    ----------
    folder : Path
        The workspace folder (created if missing).
    robot_path : Path, optional
        An explicit robot file; default: ``robot.yaml`` in the folder, else the bundled FARA.
    """

    folder: Path
    robot_path: Path | None = None
    robot: Robot = field(init=False)

    def __post_init__(self) -> None:
        self.folder = Path(self.folder).expanduser().resolve()
        if not self.folder.exists():
            try:
                self.folder.mkdir(parents=True)
            except OSError as exc:
                raise WorkspaceError(f"cannot create workspace folder {self.folder}: {exc.strerror}") from None
        if not self.folder.is_dir():
            raise WorkspaceError(f"{self.folder} is not a folder")
        for folder in (self.folder, self.folder / RESULTS_FOLDER):
            remove_stale_temporaries(folder)  # saves a killed process left half-done
        self.robot_path = robot_file_in(self.folder, self.robot_path)
        self.robot = load_robot(self.robot_path)

    # ------------------------------------------------------------------ files
    @property
    def name(self) -> str:
        return self.folder.name or str(self.folder)

    @property
    def points_path(self) -> Path:
        return self.folder / POINTS_FILE

    @property
    def workcell_path(self) -> Path | None:
        """The workspace's workcell file, or None for the bundled default workcell."""
        path = self.folder / WORKCELL_FILE
        return path if path.is_file() else None

    @property
    def results_folder(self) -> Path:
        return self.folder / RESULTS_FOLDER

    def keymap(self) -> dict[str, str]:
        """Key remappings from ``keymap.yaml``: binding id -> keys (e.g. ``"f12"`` or ``"a,b"``).

        Raises
        ------
        RobotFileError
            Naming the file and the key when the file is not a mapping of text to text.
        """
        path = self.folder / KEYMAP_FILE
        if not path.is_file():
            return {}
        data = load_yaml_file(path) or {}
        if not isinstance(data, dict):
            raise RobotFileError(str(path), "", "expected a mapping of binding ids to keys")
        keymap: dict[str, str] = {}
        for binding_id, keys in data.items():
            if not isinstance(binding_id, str) or not isinstance(keys, str) or not keys.strip():
                raise RobotFileError(str(path), str(binding_id), "expected keys as text, e.g. \"f12\" or \"ctrl+a,b\"")
            keymap[binding_id] = keys.replace(" ", "")
        return keymap

    def programs(self) -> list[Path]:
        """Program files (``*.prg``) in the folder, sorted by name."""
        return sorted(p for p in self.folder.glob(f"*{PROGRAM_SUFFIX}") if p.is_file())

    def is_empty(self) -> bool:
        """True when the folder has no programs yet (the app then offers the demo)."""
        return not self.programs()

    def default_program(self) -> Path | None:
        """``demo.prg`` if present, else the first program, else None."""
        demo = self.folder / DEMO_PROGRAM
        if demo.is_file():
            return demo
        programs = self.programs()
        return programs[0] if programs else None

    def resolve(self, relative: str | Path) -> Path:
        """A path inside the workspace; refuses anything that would lead outside it.

        Raises
        ------
        WorkspaceError
            For absolute paths, ``..`` components, or symlinks pointing out of the folder.
        """
        rel = Path(relative)
        if rel.is_absolute():
            raise WorkspaceError(f"{relative}: absolute paths are not allowed, name a file inside the workspace")
        if any(part == ".." for part in rel.parts):
            raise WorkspaceError(f"{relative}: '..' is not allowed, the workspace cannot reach outside its folder")
        candidate = (self.folder / rel).resolve()
        if candidate != self.folder and self.folder not in candidate.parents:
            raise WorkspaceError(f"{relative}: leads outside the workspace (through a link)")
        return candidate

    # ------------------------------------------------------------------- demo
    def install_demo(self) -> list[Path]:
        """Copy the bundled demo workspace in, never overwriting a file; returns what was copied."""
        copied = []
        source = demo_folder()
        for item in sorted(source.iterdir()):
            if not item.is_file() or item.name.startswith((".", "_")):
                continue
            target = self.folder / item.name
            if target.exists():
                continue
            try:
                shutil.copyfile(item, target)
            except OSError as exc:
                raise WorkspaceError(f"cannot copy the demo into {self.folder}: {exc.strerror}") from None
            copied.append(target)
        return copied


def robot_file_in(folder: Path, explicit: Path | None = None) -> Path | None:
    """The robot file a folder's programs use: ``explicit`` when given, else the folder's
    ``robot.yaml`` when it exists, else None (the bundled robot)."""
    if explicit is not None:
        return explicit
    candidate = Path(folder) / ROBOT_FILE
    return candidate if candidate.exists() else None


def demo_folder() -> Path:
    """The bundled demo workspace (the repository's ``programs/`` folder, shipped as package data)."""
    return Path(str(resources.files("scara_tui.data").joinpath("demo")))

"""A workspace: one folder holding programs, points, robot and workcell files, and results.

Every screen and the headless commands see the same robot and workcell through this class.
It never reaches outside its folder: :meth:`Workspace.resolve` (through
:func:`scara_tui.core.paths.resolve_inside`, the one function deciding that) refuses ``..``,
absolute paths, NUL characters, overlong names, symlink loops and symlinks that lead out; every
file the workspace reads or hands out for writing (points, keymap, robot, workcell, results,
demo, programs) passes it first.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path, PurePosixPath

from scara_tui.core.fileio import UnreadableFile, atomic_write_text, read_bounded, remove_stale_temporaries
from scara_tui.core.paths import PathOutside, resolve_inside
from scara_tui.core.yaml_files import load_yaml_file
from scara_tui.engine import Robot, RobotFileError, ScaraError, load_robot
from scara_tui.engine.workcell import DEFAULT_WORKCELL_NAME

ROBOT_FILE = "robot.yaml"
WORKCELL_FILE = "workcell.yaml"
POINTS_FILE = "points.yaml"
KEYMAP_FILE = "keymap.yaml"
RESULTS_FOLDER = "results"
PROGRAM_SUFFIX = ".prg"
DEMO_PROGRAM = "demo.prg"


#: Largest file of the bundled demo copied in (bytes); its programs and points are a few kB.
MAX_DEMO_FILE_BYTES = 1_000_000


class WorkspaceError(ScaraError):
    """A path or file operation the workspace refuses or the system failed, in plain words."""


def outside_error(exc: PathOutside) -> WorkspaceError:
    """The app's message for a name :func:`resolve_inside` refused (the folder is the workspace)."""
    return WorkspaceError(str(exc).replace("the folder", "the workspace"))


def relative_name(folder: Path, path: Path) -> str | None:
    """``path`` relative to the workspace folder (POSIX), or None when it is not inside it."""
    try:
        return PurePosixPath(Path(path).resolve().relative_to(Path(folder).resolve())).as_posix()
    except (ValueError, OSError, RuntimeError):
        return None


def resolve_in(folder: str | Path, relative: str | Path) -> Path:
    """:func:`resolve_inside` with the app's :class:`WorkspaceError` (for code holding a folder,
    not a :class:`Workspace`, e.g. the recovery store)."""
    try:
        return resolve_inside(folder, relative)
    except PathOutside as exc:
        raise outside_error(exc) from None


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
        remove_stale_temporaries(self.folder)  # saves a killed process left half-done
        try:
            remove_stale_temporaries(self.resolve(RESULTS_FOLDER))
        except WorkspaceError:
            pass                                # results/ leads outside: never touched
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
        """The workspace's workcell file, or None for the bundled default workcell (also when
        ``workcell.yaml`` leads outside the workspace: :meth:`workcell_file` says why)."""
        try:
            return self.workcell_file()
        except WorkspaceError:
            return None

    def workcell_file(self) -> Path | None:
        """The workspace's workcell file (as named), or None when there is none.

        Raises
        ------
        WorkspaceError
            When ``workcell.yaml`` leads outside the workspace (a link) or into a link loop.
        """
        path = self.folder / WORKCELL_FILE
        if not (path.exists() or path.is_symlink()):
            return None
        return path if self.resolve(WORKCELL_FILE).is_file() else None

    @property
    def results_folder(self) -> Path:
        """Where results go, unchecked (see :meth:`export_folder` before writing there)."""
        return self.folder / RESULTS_FOLDER

    def export_folder(self) -> Path:
        """The results folder (``results/``) to write exports into, checked.

        Returns
        -------
        Path
            ``<workspace>/results`` (it may not exist yet; the export creates it).

        Raises
        ------
        WorkspaceError
            When ``results`` leads outside the workspace (a link) or into a link loop.
        """
        self.resolve(RESULTS_FOLDER)
        return self.folder / RESULTS_FOLDER

    def keymap(self) -> dict[str, str]:
        """Key remappings from ``keymap.yaml``: binding id -> keys (e.g. ``"f12"`` or ``"a,b"``).

        Raises
        ------
        RobotFileError
            Naming the file and the key when the file is not a mapping of text to text, or is
            not a regular file (a FIFO, a device) of at most 1 MB.
        WorkspaceError
            When ``keymap.yaml`` leads outside the workspace.
        """
        path = self.folder / KEYMAP_FILE
        if not (path.exists() or path.is_symlink()):
            return {}
        self.resolve(KEYMAP_FILE)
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
        """Program files (``*.prg``) in the folder, sorted by name: regular files (or links to
        them) inside the workspace; links leading out, link loops, FIFOs and devices left out."""
        found = []
        for path in self.folder.glob(f"*{PROGRAM_SUFFIX}"):
            try:
                if self.resolve(path.name).is_file():
                    found.append(path)
            except (WorkspaceError, OSError):
                continue
        return sorted(found)

    def is_empty(self) -> bool:
        """True when the folder has no programs yet (the app then offers the demo)."""
        return not self.programs()

    def default_program(self) -> Path | None:
        """``demo.prg`` if present, else the first program, else None."""
        programs = self.programs()
        demo = self.folder / DEMO_PROGRAM
        if demo in programs:
            return demo
        return programs[0] if programs else None

    def resolve(self, relative: str | Path) -> Path:
        """A path inside the workspace; refuses anything that would lead outside it.

        Returns
        -------
        Path
            The resolved path (every link followed); the file need not exist.

        Raises
        ------
        WorkspaceError
            For absolute paths, ``..`` components, NUL characters, overlong names, symlink
            loops and symlinks pointing out of the folder: what
            :func:`scara_tui.core.paths.resolve_inside` refuses, in its words.
        """
        return resolve_in(self.folder, relative)

    # ------------------------------------------------------------------- demo
    def install_demo(self) -> list[Path]:
        """Copy the bundled demo workspace in (its programs and points) with the bundled
        workcell as ``workcell.yaml`` (the cell the demo's points are taught in, to edit),
        never overwriting a file nor writing through a link (a name taken by a file or a link,
        even a dangling one, is skipped); returns what was copied."""
        copied = []
        source = demo_folder()
        items = [(item, item.name) for item in sorted(source.iterdir())
                 if item.is_file() and not item.name.startswith((".", "_"))]
        if WORKCELL_FILE not in {name for _, name in items}:
            items.append((Path(str(resources.files("scara_tui.data").joinpath(DEFAULT_WORKCELL_NAME))),
                          WORKCELL_FILE))
        for item, name in items:
            target = self.folder / name
            if target.exists() or target.is_symlink():
                continue
            self.resolve(name)
            try:
                text = read_bounded(item, MAX_DEMO_FILE_BYTES, "a demo file").decode("utf-8")
                atomic_write_text(target, text)
            except UnreadableFile as exc:
                raise WorkspaceError(f"cannot copy the demo file {name}: {exc.message}") from None
            except OSError as exc:
                raise WorkspaceError(f"cannot copy the demo into {self.folder}: {exc.strerror}") from None
            copied.append(target)
        return copied


def robot_file_in(folder: Path, explicit: Path | None = None) -> Path | None:
    """The robot file a folder's programs use: ``explicit`` when given (the user named it, it
    may be anywhere), else the folder's ``robot.yaml`` when it exists, else None (the bundled
    robot).

    Raises
    ------
    WorkspaceError
        When the folder's ``robot.yaml`` leads outside the folder (a link) or into a link loop.
    """
    if explicit is not None:
        return explicit
    candidate = Path(folder) / ROBOT_FILE
    if candidate.is_symlink() or candidate.exists():
        resolve_in(folder, ROBOT_FILE)
    return candidate if candidate.exists() else None


def demo_folder() -> Path:
    """The bundled demo workspace (the repository's ``programs/`` folder, shipped as package data)."""
    return Path(str(resources.files("scara_tui.data").joinpath("demo")))

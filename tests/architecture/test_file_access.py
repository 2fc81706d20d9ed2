"""Files are opened, read and written in one place: :mod:`scara_tui.core.fileio`.

``read_bounded`` reads regular files only and at most a given size (a FIFO never blocks, a
device never fills the memory), ``atomic_write_text`` writes through a temporary file; paths a
user names pass :func:`scara_tui.core.paths.resolve_inside` first. This test parses every
module under ``scara_tui/`` (nothing is imported) and lists each call that opens or writes a
file directly -- ``open(``, ``os.open``, ``os.fdopen``, any ``.open(`` (``Path.open``),
``.read_text(``, ``.read_bytes(``, ``.write_text(``, ``.write_bytes(``, ``shutil.copy*``,
``shutil.move``, ``os.replace``, ``os.rename``, ``tempfile.*`` -- and fails on one that is
neither in ``core/fileio.py`` nor in :data:`ALLOWED` below, printing it as ``file:line``.

:data:`ALLOWED` names what must stay, each with its reason, and the ``TODO(owner)`` entries:
call sites in other engineers' files still to be moved onto the one reader/writer, each with
its replacement (visible here so they are not forgotten; remove an entry once it is fixed --
:func:`test_every_allowance_is_still_needed` warns then). The TODO sites are printed by
:func:`test_files_are_opened_only_by_the_one_reader_and_writer` (``pytest -rA`` or ``-s``).
"""

from __future__ import annotations

import ast
import warnings
from dataclasses import dataclass

import pytest
from import_graph import ROOT

#: The one reader/writer: everything in it may open files.
READER_WRITER = "scara_tui/core/fileio.py"

#: Calls allowed outside the reader/writer: (module, call as written) -> why.
ALLOWED: dict[tuple[str, str], str] = {
    # ---- must stay ---------------------------------------------------------------------
    ("scara_tui/engine/robot_file.py",
     "resources.files('scara_tui.data').joinpath(DEFAULT_ROBOT_NAME).read_text"):
        "the bundled robot through importlib.resources: the package's own data, never a user's path",
    ("scara_tui/engine/workcell.py",
     "resources.files('scara_tui.data').joinpath(DEFAULT_WORKCELL_NAME).read_text"):
        "the bundled workcell through importlib.resources: the package's own data, never a user's path",
    ("scara_tui/cli/main.py", "os.open"):
        "opens os.devnull to dup2 it over a closed stdout (a reader went away): no data is read or written",
    ("scara_tui/cli/options.py", "os.open"):
        "probes whether a FIFO named as an output has a reader (O_WRONLY|O_NONBLOCK, closed at once, "
        "ENXIO when none): no data is written",
    ("scara_tui/workspace/files.py", "open"):
        "new_file's exclusive create (mode 'x', O_CREAT|O_EXCL) of a name that passed check_name and "
        "Workspace.resolve: never replaces a file or follows a link that appeared meanwhile "
        "(fileio has no exclusive writer)",
    ("scara_tui/workspace/files.py", "shutil.copy2"):
        "copy_file: source and target passed Workspace.resolve, the source is a regular file "
        "(copytree's per-file copy checks each one); the copy keeps the times and mode",
    ("scara_tui/workspace/files.py", "shutil.copytree"):
        "copy_file of a folder that passed Workspace.resolve: links inside are copied as links "
        "(symlinks=True), never followed; files go through _copy_regular (regular files only)",
    ("scara_tui/workspace/files.py", "os.rename"):
        "rename_file in place: both names passed Workspace.resolve; a rename moves no data",
}

_FILE_METHODS = {"open", "read_text", "read_bytes", "write_text", "write_bytes"}
_OS_CALLS = {"open", "fdopen", "replace", "rename", "renames"}


@dataclass(frozen=True)
class Site:
    module: str
    line: int
    call: str

    def __str__(self) -> str:
        return f"{self.module}:{self.line}: {self.call}("


def _qualified_names(tree: ast.AST) -> dict[str, str]:
    """Local names bound to os/shutil/tempfile/io things: ``{"replace": "os.replace", "sh": "shutil"}``."""
    names: dict[str, str] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                names[alias.asname or alias.name] = alias.name
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for alias in node.names:
                names[alias.asname or alias.name] = f"{node.module}.{alias.name}"
    return names


def _opens_a_file(qualified: str, attribute: str | None) -> bool:
    module, _, name = qualified.rpartition(".")
    if qualified in ("open", "io.open", "builtins.open", "codecs.open"):
        return True
    if module == "os" and name in _OS_CALLS:
        return True
    if module == "shutil" and (name.startswith("copy") or name == "move"):
        return True
    if module == "tempfile":
        return True
    return attribute is not None and attribute in _FILE_METHODS


def file_access_sites(source: str, module: str) -> list[Site]:
    """Every call in ``source`` that opens, reads or writes a file directly."""
    tree = ast.parse(source, module)
    names = _qualified_names(tree)
    sites = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        func = node.func
        if isinstance(func, ast.Name):
            qualified, attribute = names.get(func.id, func.id), None
        elif isinstance(func, ast.Attribute):
            base = func.value
            prefix = names.get(base.id, base.id) if isinstance(base, ast.Name) else ast.unparse(base)
            qualified, attribute = f"{prefix}.{func.attr}", func.attr
        else:
            continue
        if _opens_a_file(qualified, attribute):
            sites.append(Site(module, node.lineno, ast.unparse(func)))
    return sorted(sites, key=lambda s: s.line)


def all_sites() -> list[Site]:
    sites = []
    for path in sorted(ROOT.rglob("*.py")):
        module = path.relative_to(ROOT.parent).as_posix()
        sites.extend(file_access_sites(path.read_text(encoding="utf-8"), module))
    return sites


SITES = all_sites()


def test_files_are_opened_only_by_the_one_reader_and_writer():
    outside = [s for s in SITES if s.module != READER_WRITER]
    todo = [s for s in outside if ALLOWED.get((s.module, s.call), "").startswith("TODO(")]
    if todo:
        print("call sites still to move onto core.fileio (TODO entries of ALLOWED):")
        for site in todo:
            print(f"  {site}  -- {ALLOWED[(site.module, site.call)]}")
    offending = [s for s in outside if (s.module, s.call) not in ALLOWED]
    assert not offending, (
        "files opened, read or written outside scara_tui/core/fileio.py (use read_bounded / "
        "atomic_write_text after resolve_inside, or add an allowance with its reason):\n"
        + "\n".join(f"  {site}" for site in offending))


def test_every_allowance_is_still_needed():
    """A reasoned allowance matching no call fails; a TODO entry whose call is gone (its owner
    moved it onto the reader/writer) only warns, so the owner's own step stays green."""
    used = {(s.module, s.call) for s in SITES}
    unused = [(module, call) for module, call in ALLOWED if (module, call) not in used]
    done = [f"{module}: {call}" for module, call in unused if ALLOWED[(module, call)].startswith("TODO(")]
    if done:
        warnings.warn("TODO allowances fixed, remove them from ALLOWED: " + "; ".join(done), stacklevel=1)
    stale = [f"  {module}: {call}" for module, call in unused if not ALLOWED[(module, call)].startswith("TODO(")]
    assert not stale, "allowances that match no call any more (fixed? remove them):\n" + "\n".join(stale)


def test_every_allowance_says_why():
    for key, reason in ALLOWED.items():
        assert len(reason) > 30, f"{key}: say why the call must stay, or what replaces it"


@pytest.mark.parametrize("call", [
    "open(p)", "open(p, 'x')", "os.open(p, 0)", "os.fdopen(3)", "Path(p).open()", "p.read_text()",
    "p.read_bytes()", "p.write_text('x')", "p.write_bytes(b'')", "shutil.copy(a, b)",
    "shutil.copyfile(a, b)", "shutil.copytree(a, b)", "shutil.move(a, b)", "os.replace(a, b)",
    "os.rename(a, b)", "tempfile.mkstemp()", "tempfile.NamedTemporaryFile()", "io.open(p)",
])
def test_the_scan_finds_each_kind_of_call(call):
    source = f"import io, os, shutil, tempfile\nfrom pathlib import Path\n{call}\n"
    assert [s.line for s in file_access_sites(source, "x.py")] == [3]


@pytest.mark.parametrize("source", [
    "from os import replace\nreplace(a, b)\n", "from shutil import copy2 as c\nc(a, b)\n",
    "import os as o\no.open(p, 0)\n", "from tempfile import mkstemp\nmkstemp()\n",
])
def test_the_scan_sees_through_imported_names(source):
    assert [s.line for s in file_access_sites(source, "x.py")] == [2]


def test_the_scan_leaves_other_calls_alone():
    source = "import os\nos.stat(p)\nos.path.join(a, b)\nfile.read()\nos.unlink(p)\nresolve_inside(a, b)\n"
    assert file_access_sites(source, "x.py") == []

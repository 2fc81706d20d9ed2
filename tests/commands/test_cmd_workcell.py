"""``scara-tui run`` and ``check`` find the workcell as the application does, take
``--workcell FILE`` or ``--no-workcell``, and say which cell they used."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from scara_tui.cli import exitcodes
from scara_tui.cli.main import main
from scara_tui.engine.workcell import default_workcell_text
from scara_tui.workspace.folder import demo_folder


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    target = tmp_path / "ws"
    shutil.copytree(demo_folder(), target)
    (target / "workcell.yaml").unlink(missing_ok=True)
    return target


def header_cell(capsys, *argv: str) -> tuple[int, str, str]:
    """Exit code, the ``workcell`` line of ``run``'s header, and stderr (the simulation is not needed)."""
    code = main(["run", *argv, "--max-cycle-time", "1000"])
    captured = capsys.readouterr()
    lines = [line for line in captured.out.splitlines() if line.startswith("workcell ")]
    return code, lines[0] if lines else "", captured.err


def named_cell(path: Path, name: str) -> Path:
    path.write_text(default_workcell_text().replace("name: Default pick-and-place cell", f"name: {name}"),
                    encoding="utf-8")
    return path


def test_without_a_cell_beside_the_program_the_bundled_one_is_used(capsys, folder):
    code, line, err = header_cell(capsys, str(folder / "demo.prg"))
    assert code == exitcodes.OK, err
    assert line == "workcell Default pick-and-place cell (bundled default cell)"


def test_the_cell_beside_the_program_is_used_and_named(capsys, folder):
    named_cell(folder / "workcell.yaml", "Beside")
    code, line, err = header_cell(capsys, str(folder / "demo.prg"))
    assert code == exitcodes.OK, err
    assert line == f"workcell Beside ({folder / 'workcell.yaml'})"


def test_an_explicit_cell_wins_over_the_one_beside(capsys, folder, tmp_path):
    named_cell(folder / "workcell.yaml", "Beside")
    chosen = named_cell(tmp_path / "chosen.yaml", "Chosen")
    code, line, err = header_cell(capsys, str(folder / "demo.prg"), "--workcell", str(chosen))
    assert code == exitcodes.OK, err
    assert line == f"workcell Chosen ({chosen})"


def test_no_workcell_reads_none_not_even_a_broken_one_beside(capsys, folder):
    (folder / "workcell.yaml").write_text("objects: [{name: feeder}]\n", encoding="utf-8")
    code, line, err = header_cell(capsys, str(folder / "demo.prg"), "--no-workcell")
    assert code == exitcodes.OK, err
    assert line == "workcell none (--no-workcell)"


@pytest.mark.parametrize("command", ["check", "run"])
def test_a_broken_or_missing_explicit_cell_is_an_error_naming_it(capsys, folder, tmp_path, command):
    broken = tmp_path / "broken.yaml"
    broken.write_text("objects: [{name: feeder}]\n", encoding="utf-8")
    assert main([command, str(folder / "demo.prg"), "--workcell", str(broken)]) == exitcodes.PROGRAM_ERROR
    assert "broken.yaml: objects[0].shape: missing" in capsys.readouterr().err
    assert main([command, str(folder / "demo.prg"), "--workcell", str(tmp_path / "nope.yaml")]) == exitcodes.PROGRAM_ERROR
    assert "nope.yaml" in capsys.readouterr().err


def test_workcell_and_no_workcell_exclude_each_other(capsys, folder, tmp_path):
    chosen = named_cell(tmp_path / "chosen.yaml", "Chosen")
    with pytest.raises(SystemExit) as exit_info:
        main(["check", str(folder / "demo.prg"), "--workcell", str(chosen), "--no-workcell"])
    assert exit_info.value.code == exitcodes.PROGRAM_ERROR
    assert "not allowed with argument" in capsys.readouterr().err


def test_a_report_over_the_chosen_cell_is_refused(capsys, folder, tmp_path):
    chosen = named_cell(tmp_path / "chosen.yaml", "Chosen")
    code = main(["run", str(folder / "demo.prg"), "--workcell", str(chosen), "--report", str(chosen)])
    assert code == exitcodes.PROGRAM_ERROR and "is an input of this run" in capsys.readouterr().err
    assert "name: Chosen" in chosen.read_text(encoding="utf-8")

"""fileio: atomic_write_text (atomic for regular files, through symbolic links, direct to pipes and
devices) and the hint for numbers YAML 1.1 reads as text."""

from __future__ import annotations

import os
import stat

import pytest
import yaml

from scara_tui.core.errors import RobotFileError
from scara_tui.core.fileio import atomic_write_text
from scara_tui.core.yaml_files import Fields


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def test_regular_file_is_replaced_atomically_keeping_its_mode(tmp_path):
    target = tmp_path / "report.json"
    target.write_text("old", encoding="utf-8")
    os.chmod(target, 0o640)
    inode = target.stat().st_ino
    atomic_write_text(target, "new text\n")
    assert target.read_text(encoding="utf-8") == "new text\n"
    assert target.stat().st_ino != inode            # a new file renamed over the old one
    assert stat.S_IMODE(target.stat().st_mode) == 0o640
    assert leftovers(tmp_path) == []


def test_a_new_file_gets_the_mode_open_would_give_it(tmp_path):
    reference = tmp_path / "plain.txt"
    reference.write_text("x", encoding="utf-8")          # created by open(): 0o666 less the umask
    target = tmp_path / "export.csv"
    atomic_write_text(target, "t,q\n")
    assert stat.S_IMODE(target.stat().st_mode) == stat.S_IMODE(reference.stat().st_mode)


def test_symlink_to_a_regular_file_is_written_through_and_kept(tmp_path):
    real_dir, link_dir = tmp_path / "real", tmp_path / "links"
    real_dir.mkdir()
    link_dir.mkdir()
    target = real_dir / "points.yaml"
    target.write_text("old", encoding="utf-8")
    os.chmod(target, 0o600)
    link = link_dir / "points.yaml"
    link.symlink_to(os.path.join("..", "real", "points.yaml"))   # relative link, other folder
    atomic_write_text(link, "through the link\n")
    assert link.is_symlink() and os.readlink(link) == os.path.join("..", "real", "points.yaml")
    assert target.read_text(encoding="utf-8") == "through the link\n"
    assert stat.S_IMODE(target.stat().st_mode) == 0o600
    assert leftovers(real_dir) == [] and leftovers(link_dir) == []


def test_dangling_symlink_creates_its_target_and_stays_a_link(tmp_path):
    link = tmp_path / "out.csv"
    link.symlink_to(tmp_path / "made.csv")
    atomic_write_text(link, "a,b\n")
    assert link.is_symlink()
    assert (tmp_path / "made.csv").read_text(encoding="utf-8") == "a,b\n"


def chain_of_links(tmp_path, target):
    first, second = tmp_path / "first", tmp_path / "second"
    second.symlink_to(target)
    first.symlink_to(second)
    return first


@pytest.mark.parametrize("via_link", [False, True])
def test_fifo_is_written_directly_and_stays_a_fifo(tmp_path, via_link):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    # a non-blocking reader, so the writer's open does not wait and a failing write cannot hang
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
    try:
        path = chain_of_links(tmp_path, fifo) if via_link else fifo
        text = "évaluation\n" * 500       # below the pipe's buffer
        atomic_write_text(path, text)
        assert stat.S_ISFIFO(os.stat(fifo).st_mode)
        if via_link:
            assert path.is_symlink()
        received = b""
        while True:
            try:
                chunk = os.read(reader, 65536)
            except BlockingIOError:
                break
            if not chunk:
                break
            received += chunk
        assert received.decode("utf-8") == text
    finally:
        os.close(reader)
    assert leftovers(tmp_path) == []


def test_folder_target_is_refused_and_untouched(tmp_path):
    folder = tmp_path / "results"
    folder.mkdir()
    with pytest.raises(IsADirectoryError):
        atomic_write_text(folder, "text")
    assert folder.is_dir() and list(folder.iterdir()) == []


@pytest.mark.parametrize("raw", ["1e300", "2E-5", "+3e2", "1.5e3", "-7.25E12", "1_000e3"])
def test_exponent_yaml_reads_as_text_gets_a_hint_yaml_reads_as_the_number(raw):
    data = yaml.safe_load(f"mass_kg: {raw}")
    assert isinstance(data["mass_kg"], str)        # YAML 1.1 reads these as text
    with pytest.raises(RobotFileError) as info:
        Fields(data, "robot.yaml").number("mass_kg")
    message = str(info.value)
    assert "mass_kg" in message and "expected a number" in message
    hinted = message.rsplit("write it as ", 1)[1].rstrip(")")
    value = yaml.safe_load(f"mass_kg: {hinted}")["mass_kg"]
    assert isinstance(value, float) and value == float(raw.replace("_", ""))
    assert Fields({"mass_kg": value}, "robot.yaml").number("mass_kg") == value


@pytest.mark.parametrize("raw", ["heavy", "1e", "e5", "1.2.3e4"])
def test_other_text_gets_no_exponent_hint(raw):
    with pytest.raises(RobotFileError) as info:
        Fields({"mass_kg": raw}, "robot.yaml").number("mass_kg")
    assert "expected a number" in str(info.value) and "write it as" not in str(info.value)

"""A save killed at any moment leaves the old file or the new one, never a torn one, and the
temporary file it left is removed by the next save (a live writer's never)."""

from __future__ import annotations

import os
import random
import signal
from pathlib import Path

from scara_tui.core.fileio import atomic_write_text, remove_stale_temporaries

KILLS = 200
LINES = 4000


def _saver(target: Path, first_version: int) -> int:
    """Fork a process that saves ``target`` again and again; returns its pid once it started."""
    ready, told = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: save until killed, never return into pytest
        try:
            os.close(ready)
            os.write(told, b"r")
            version = first_version
            while True:
                version += 1
                atomic_write_text(target, f"{version}\n" * LINES)
        finally:
            os._exit(0)
    os.close(told)
    assert os.read(ready, 1) == b"r"
    os.close(ready)
    return pid


def _temporaries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def _whole(text: str) -> bool:
    lines = text.split("\n")
    return lines[-1] == "" and len(lines) == LINES + 1 and len(set(lines[:-1])) == 1


def test_two_hundred_kills_mid_save_tear_nothing_and_leave_nothing(tmp_path):
    target = tmp_path / "points.yaml"
    atomic_write_text(target, "0\n" * LINES)
    rng = random.Random(16)
    left_behind = 0
    for kill in range(KILLS):
        pid = _saver(target, kill * 1000)
        # any moment must be safe: kill it somewhere in its first saves
        for _ in range(rng.randrange(0, 4000)):
            os.sched_yield()
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        assert _whole(target.read_text()), f"torn file after kill {kill}"
        left_behind += len(_temporaries(tmp_path))
        atomic_write_text(target, "0\n" * LINES)          # the next save cleans up after it
        assert _temporaries(tmp_path) == [], f"temporaries left after kill {kill}"
    assert left_behind > 0, "no kill landed inside a save: the test proved nothing"


def test_a_live_writers_temporary_and_other_programs_files_are_kept(tmp_path):
    import fcntl

    ours = tmp_path / ".demo.prg.abcd1234.tmp"
    ours.write_text("half a save")
    other = tmp_path / ".demo.prg.swp"                  # an editor's swap file
    other.write_text("vim")
    lookalike = tmp_path / ".demo.prg.tmp"               # not our pattern
    lookalike.write_text("x")
    with open(ours) as held:
        fcntl.flock(held.fileno(), fcntl.LOCK_EX)        # a writer at work
        assert remove_stale_temporaries(tmp_path) == []
    assert remove_stale_temporaries(tmp_path) == [ours]
    assert other.exists() and lookalike.exists()


def test_a_fifo_without_a_reader_is_refused_not_waited_for(tmp_path):
    import errno

    import pytest

    fifo = tmp_path / "report.json"
    os.mkfifo(fifo)
    with pytest.raises(OSError) as raised:
        atomic_write_text(fifo, "{}\n")
    assert raised.value.errno == errno.ENXIO

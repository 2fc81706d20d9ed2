"""fileio.atomic_write_chunks: the streamed twin of atomic_write_text (same temporary file and
rename, through symbolic links, straight to devices and pipes)."""

from __future__ import annotations

import os
import stat
import threading

import pytest

from scara_tui.core.fileio import atomic_write_chunks, atomic_write_text


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def pieces(*texts):
    return lambda: iter(texts)


def test_pieces_are_written_in_order_atomically_keeping_the_mode(tmp_path):
    target = tmp_path / "run.csv"
    target.write_text("old", encoding="utf-8")
    os.chmod(target, 0o640)
    inode = target.stat().st_ino
    atomic_write_chunks(target, pieces("t_s,q\n", "0,1\n", "", "1,2\n"))
    assert target.read_text(encoding="utf-8") == "t_s,q\n0,1\n1,2\n"
    assert target.stat().st_ino != inode and stat.S_IMODE(target.stat().st_mode) == 0o640
    assert leftovers(tmp_path) == []


def test_a_new_file_is_what_atomic_write_text_makes(tmp_path):
    atomic_write_text(tmp_path / "a.csv", "x,y\n1,2\n")
    atomic_write_chunks(tmp_path / "b.csv", pieces("x,y\n", "1,2\n"))
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    assert (tmp_path / "a.csv").stat().st_mode == (tmp_path / "b.csv").stat().st_mode


def test_a_failing_piece_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "run.csv"
    target.write_text("old\n", encoding="utf-8")

    def failing():
        yield "new header\n"
        raise RuntimeError("formatting failed")

    with pytest.raises(RuntimeError):
        atomic_write_chunks(target, failing)
    assert target.read_text(encoding="utf-8") == "old\n" and leftovers(tmp_path) == []


def test_a_symbolic_link_is_written_through_and_kept(tmp_path):
    real = tmp_path / "real.csv"
    real.write_text("old", encoding="utf-8")
    link = tmp_path / "link.csv"
    link.symlink_to(real.name)
    atomic_write_chunks(link, pieces("a\n", "b\n"))
    assert link.is_symlink() and real.read_text(encoding="utf-8") == "a\nb\n"
    assert leftovers(tmp_path) == []


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_pipe_is_written_directly_and_one_without_a_reader_is_refused(tmp_path):
    fifo = tmp_path / "series.fifo"
    os.mkfifo(fifo)
    with pytest.raises(OSError):                            # ENXIO: nobody reads it
        atomic_write_chunks(fifo, pieces("a\n"))
    received = []
    reader = threading.Thread(target=lambda: received.append(open(fifo, encoding="utf-8").read()))
    reader.start()
    for _ in range(200):                                    # until the reader has opened its end
        try:
            atomic_write_chunks(fifo, pieces("a\n", "b\n"))
            break
        except OSError:
            threading.Event().wait(0.01)
    reader.join(5)
    assert received == ["a\nb\n"] and stat.S_ISFIFO(os.stat(fifo).st_mode)

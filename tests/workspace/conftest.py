"""Helpers of the hostile-input tests: the screen tests' support module, and FIFO feeders."""

from __future__ import annotations

import os
import sys
import threading
from collections.abc import Iterator
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "screens"))


class FifoFeeder:
    """Opens a FIFO's writing end again and again (closing it at once) until stopped.

    Code that wrongly opens the FIFO for reading is thereby released (it reads an empty file)
    instead of waiting for ever, so a test of that code fails instead of hanging. Stopping opens
    the reading end without blocking, which releases the feeder's own pending open.
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        self.opened = 0
        self._stop = False
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop:
            fd = os.open(self.path, os.O_WRONLY)     # waits for a reader
            os.close(fd)
            self.opened += 1

    def stop(self) -> None:
        self._stop = True
        reader = os.open(self.path, os.O_RDONLY | os.O_NONBLOCK)
        try:
            self._thread.join()
        finally:
            os.close(reader)


@pytest.fixture
def fifo_at() -> Iterator:
    """``fifo_at(path)`` makes a FIFO at ``path`` with a :class:`FifoFeeder`; stopped afterwards."""
    feeders: list[FifoFeeder] = []

    def make(path: Path) -> FifoFeeder:
        os.mkfifo(path)
        feeder = FifoFeeder(path)
        feeders.append(feeder)
        return feeder

    yield make
    for feeder in feeders:
        feeder.stop()

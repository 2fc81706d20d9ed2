"""TEACH's cost per change of the point book: the undo history's bookkeeping (the table before
and after, compared) and the recovery file written atomically, for books of 10 to 20 000 points
(a points file may hold about 26 000 within its 2 MB).

Run by hand: ``.venv/bin/python benchmarks/bench_teach_recovery.py``.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from timing import best_of

from scara_tui.language.points import Point, points_to_text
from scara_tui.teaching import PointBook
from scara_tui.teaching.history import EditHistory
from scara_tui.teaching.points_file import points_to_json
from scara_tui.workspace.recovery import POINTS_SUFFIX, RecoveryStore

SIZES = (10, 100, 1000, 5000, 20000)


def book_of(count: int) -> PointBook:
    return PointBook({f"P{i}": Point(300.0 + i % 200, -150.0 + i % 300, 150.0, float(i % 90), "right")
                      for i in range(count)})


def main() -> None:
    print(f"{'points':>7} {'history per edit':>17} {'recovery write':>15} {'as YAML':>15} {'file':>9}")
    for count in SIZES:
        book = book_of(count)
        history = EditHistory()
        point = Point(350.0, 0.0, 200.0, 0.0, "right")
        counter = iter(range(10**9))

        def edit() -> None:
            name = f"N{next(counter)}"
            history.apply(book, f"record {name}", lambda: book.record(name, point))

        with tempfile.TemporaryDirectory() as folder:
            store = RecoveryStore(Path(folder), POINTS_SUFFIX)

            def write() -> None:
                store.save("points.yaml", points_to_json(book.as_dict()), None)

            def write_yaml() -> None:        # the points file's own text, as the first version wrote
                store.save("points.yaml", points_to_text(book.as_dict()), None)

            edit_s = best_of(edit, repeat=7, clock=time.process_time)
            yaml_s = best_of(write_yaml, repeat=3)
            write_s = best_of(write, repeat=7)
            size = store.path_for("points.yaml").stat().st_size
        print(f"{count:>7} {edit_s * 1000:>14.2f} ms {write_s * 1000:>12.2f} ms {yaml_s * 1000:>12.2f} ms "
              f"{size / 1e6:>6.2f} MB")


if __name__ == "__main__":
    main()

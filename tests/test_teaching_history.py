"""Undo and redo of the point book's edits (record, overwrite, rename, delete)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scara_tui.language.points import Point
from scara_tui.teaching import PointBook, TeachError
from scara_tui.teaching.history import EditHistory
from scara_tui.teaching.point_book import same_tables

NAMES = ["P1", "P2", "pick", "place", "via"]
points = st.builds(Point, st.integers(-500, 500).map(float), st.integers(-500, 500).map(float),
                   st.integers(0, 300).map(float), st.integers(-180, 180).map(float),
                   st.sampled_from(["right", "left", None]))
operations = st.lists(st.tuples(st.sampled_from(["record", "overwrite", "rename", "delete"]),
                                st.sampled_from(NAMES), st.sampled_from(NAMES), points), max_size=25)


def run(book: PointBook, history: EditHistory, op: str, name: str, other: str, point: Point) -> None:
    """One edit as TEACH makes it; refused edits raise TeachError and change nothing."""
    if op == "record":
        history.apply(book, f"record {name}", lambda: book.record(name, point))
    elif op == "overwrite":
        history.apply(book, f"overwrite {name}", lambda: book.record(name, point, overwrite=True))
    elif op == "rename":
        history.apply(book, f"rename {name}", lambda: book.rename(name, other))
    else:
        history.apply(book, f"delete {name}", lambda: book.delete(name))


@settings(max_examples=150, deadline=None)
@given(operations)
def test_undo_walks_back_through_every_state_and_redo_forward_again(ops):
    book = PointBook({"P1": Point(350.0, 0.0, 200.0, 0.0, "right")})
    history = EditHistory()
    states = [book.as_dict()]
    for op in ops:
        try:
            run(book, history, op[0], *op[1:])
        except TeachError:
            assert same_tables(book.as_dict(), states[-1])     # a refused edit changes nothing
            continue
        if not same_tables(book.as_dict(), states[-1]):
            states.append(book.as_dict())
    for state in reversed(states[:-1]):
        assert history.undo(book) is not None
        assert same_tables(book.as_dict(), state)
    assert history.undo(book) is None and not book.modified     # back at the start: nothing unsaved
    for state in states[1:]:
        assert history.redo(book) is not None
        assert same_tables(book.as_dict(), state)
    assert history.redo(book) is None


def test_each_kind_of_edit_is_undone_and_named():
    book = PointBook()
    history = EditHistory()
    a, b = Point(300.0, 0.0, 100.0, 0.0, "right"), Point(310.0, 5.0, 100.0, 45.0, "left")
    history.apply(book, "record P1", lambda: book.record("P1", a))
    history.apply(book, "overwrite P1", lambda: book.record("P1", b, overwrite=True))
    history.apply(book, "rename P1 to pick", lambda: book.rename("P1", "pick"))
    history.apply(book, "delete pick", lambda: book.delete("pick"))
    assert book.names() == []
    assert history.undo(book).label == "delete pick" and book.as_dict() == {"pick": b}
    assert history.undo(book).label == "rename P1 to pick" and book.as_dict() == {"P1": b}
    assert history.undo(book).label == "overwrite P1" and book.as_dict() == {"P1": a}
    assert history.undo(book).label == "record P1" and book.as_dict() == {}
    assert history.redo(book).label == "record P1" and book.as_dict() == {"P1": a}


def test_a_new_edit_forgets_the_redo_and_a_refused_or_empty_edit_is_not_kept():
    book = PointBook()
    history = EditHistory()
    point = Point(300.0, 0.0, 100.0)
    history.apply(book, "record P1", lambda: book.record("P1", point))
    history.undo(book)
    assert history.can_redo
    history.apply(book, "record P2", lambda: book.record("P2", point))
    assert not history.can_redo
    with pytest.raises(TeachError):
        history.apply(book, "record P2 again", lambda: book.record("p2", point))
    history.apply(book, "overwrite with the same", lambda: book.record("P2", point, overwrite=True))
    assert history.undo(book).label == "record P2"
    assert not history.can_undo


def test_the_history_keeps_at_most_its_limit():
    book = PointBook()
    history = EditHistory(limit=3)
    for i in range(5):
        history.apply(book, f"record P{i}", lambda i=i: book.record(f"P{i}", Point(float(i), 0.0, 0.0)))
    undone = [history.undo(book) for _ in range(4)]
    assert [e.label for e in undone if e] == ["record P4", "record P3", "record P2"]
    assert book.names() == ["P0", "P1"]


def test_undo_after_a_save_makes_the_book_unsaved_again():
    book = PointBook()
    history = EditHistory()
    history.apply(book, "record P1", lambda: book.record("P1", Point(1.0, 2.0, 3.0)))
    book.mark_saved()
    assert not book.modified
    history.undo(book)
    assert book.modified and book.names() == []
    history.redo(book)
    assert not book.modified

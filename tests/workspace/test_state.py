"""The workspace state file: round trip, bad content ignored with a notice, never outside."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from scara_tui.workspace.state import (
    MAX_STATE_RUNS,
    SCHEMA,
    STATE_FILE,
    STATE_FOLDER,
    WorkspaceState,
    load_state,
    parse_state,
    prune_run_copies,
    save_state,
    state_path,
)

names = st.text(st.characters(codec="utf-8", exclude_characters="\x00"), min_size=1, max_size=30)


@given(program=st.none() | names, runs=st.lists(names, max_size=MAX_STATE_RUNS),
       numbers=st.dictionaries(st.sampled_from(["program", "command"]), st.integers(0, 10**6)),
       draft=st.none() | st.fixed_dictionaries({"values": st.dictionaries(names, names, max_size=3),
                                               "switches": st.dictionaries(names, st.booleans(), max_size=3)}))
def test_a_state_survives_its_file(tmp_path_factory, program, runs, numbers, draft):
    folder = tmp_path_factory.mktemp("ws")
    state = WorkspaceState(program=program, runs=tuple(runs), run_numbers=numbers,
                           controller={"bandwidth_rad_s": 40.0, "payload_known": False}, controller_draft=draft)
    save_state(folder, state)
    loaded, notice = load_state(folder)
    assert notice is None
    assert loaded == state


def test_no_file_is_an_empty_state_without_a_notice(tmp_path):
    state, notice = load_state(tmp_path)
    assert state.is_empty and notice is None
    assert not (tmp_path / STATE_FOLDER).exists()        # reading writes nothing


def test_only_the_newest_runs_are_kept(tmp_path):
    runs = tuple(f"results/r{i}.json" for i in range(MAX_STATE_RUNS + 7))
    save_state(tmp_path, WorkspaceState(runs=runs))
    state, _ = load_state(tmp_path)
    assert state.runs == runs[-MAX_STATE_RUNS:]


@pytest.mark.parametrize(("content", "why"), [
    (b"{not json", "not JSON"),
    (b"\xff\xfe\x00", "not JSON"),
    (b"[1, 2]", "expected a JSON object"),
    (json.dumps({"schema": "scara-tui/state/99"}).encode(), "scara-tui/state/99"),
    (json.dumps({"schema": SCHEMA, "runs": "results/a.json"}).encode(), "'runs'"),
    (json.dumps({"schema": SCHEMA, "program": 3}).encode(), "'program'"),
    (json.dumps({"schema": SCHEMA, "run_numbers": {"program": -1}}).encode(), "'run_numbers'"),
    (json.dumps({"schema": SCHEMA, "run_numbers": {"program": True}}).encode(), "'run_numbers'"),
    (json.dumps({"schema": SCHEMA, "controller": [1]}).encode(), "'controller'"),
    (json.dumps({"schema": SCHEMA, "controller_draft": {"values": {}}}).encode(), "'controller_draft'"),
])
def test_bad_content_is_ignored_with_a_notice_naming_the_file(tmp_path, content, why):
    path = state_path(tmp_path)
    path.parent.mkdir()
    path.write_bytes(content)
    state, notice = load_state(tmp_path)
    assert state.is_empty
    assert notice is not None and f"{STATE_FOLDER}/{STATE_FILE}" in notice and why in notice


def test_a_fifo_is_ignored_not_waited_on(tmp_path):
    path = state_path(tmp_path)
    path.parent.mkdir()
    os.mkfifo(path)
    state, notice = load_state(tmp_path)
    assert state.is_empty and notice is not None


def test_a_state_folder_leading_outside_is_neither_read_nor_written(tmp_path):
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / STATE_FILE).write_text(json.dumps({"schema": SCHEMA, "program": "x.prg"}))
    ws = tmp_path / "ws"
    ws.mkdir()
    (ws / STATE_FOLDER).symlink_to(outside)
    state, notice = load_state(ws)
    assert state.is_empty and notice is not None and "outside" in notice
    from scara_tui.workspace.folder import WorkspaceError
    with pytest.raises(WorkspaceError):
        save_state(ws, WorkspaceState(program="y.prg"))
    assert json.loads((outside / STATE_FILE).read_text())["program"] == "x.prg"


def test_parse_state_accepts_a_minimal_document():
    assert parse_state({"schema": SCHEMA}) == WorkspaceState()


def test_pruning_removes_only_unlisted_copies_of_the_app(tmp_path):
    copies = tmp_path / STATE_FOLDER / "runs"
    copies.mkdir(parents=True)
    for stem in ("a", "b"):
        (copies / f"{stem}.json").write_text("{}")
        (copies / f"{stem}.csv").write_text("t\n")
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "c.json").write_text("{}")
    removed = prune_run_copies(tmp_path, (f"{STATE_FOLDER}/runs/a.json", "results/c.json"))
    assert sorted(p.name for p in removed) == ["b.csv", "b.json"]
    assert sorted(p.name for p in copies.iterdir()) == ["a.csv", "a.json"]
    assert (tmp_path / "results" / "c.json").exists()


def test_a_state_folder_that_cannot_be_read_is_ignored_with_a_notice(tmp_path, monkeypatch):
    real_exists = Path.exists

    def exists(path: Path) -> bool:
        if STATE_FOLDER in path.parts:
            raise PermissionError(13, "Permission denied")
        return real_exists(path)

    monkeypatch.setattr(Path, "exists", exists)
    state, notice = load_state(tmp_path)
    assert state == WorkspaceState() and "ignored" in notice and "Permission denied" in notice

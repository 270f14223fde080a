"""eval.store: the SQLite results store."""


import pytest

from eval.store import ResultsStore, RunKey, StoreError

KEY = RunKey("fourrooms_grid", "fair", "quick", "random", 0, "abc")
RECORD = {"metrics": {"diffusion_time": [1]}, "episodes": [[]], "config": {}, "provenance": {}, "wall_seconds": 1.0}


def test_store_round_trip_and_no_duplicates(tmp_path):
    store = ResultsStore(tmp_path)
    assert not store.has(KEY)
    store.put(KEY, RECORD)
    store.put(KEY, RECORD)
    assert store.has(KEY) and len(store.runs()) == 1
    assert store.runs()[0]["metrics"] == RECORD["metrics"]
    assert store._db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    store.close()


def test_store_refuses_another_schema_version_and_leaves_it_untouched(tmp_path):
    store = ResultsStore(tmp_path)
    store.put(KEY, RECORD)
    with store._db:
        store._db.execute("UPDATE meta SET value = '99' WHERE key = 'schema_version'")
    store._db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    store.close()
    before = (tmp_path / "results.sqlite").read_bytes()
    with pytest.raises(StoreError, match="schema version 99"):
        ResultsStore(tmp_path)
    assert (tmp_path / "results.sqlite").read_bytes() == before


def test_store_refuses_a_corrupt_file_and_leaves_it_untouched(tmp_path):
    (tmp_path / "results.sqlite").write_bytes(b"not a database, just bytes" * 100)
    with pytest.raises(StoreError, match="left untouched"):
        ResultsStore(tmp_path)
    assert (tmp_path / "results.sqlite").read_bytes() == b"not a database, just bytes" * 100


def test_store_out_that_is_a_file_is_an_error(tmp_path):
    path = tmp_path / "file"
    path.write_text("x")
    with pytest.raises(ValueError, match="is a file"):
        ResultsStore(path)

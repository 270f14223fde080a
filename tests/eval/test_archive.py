"""Run archives (eval.archive) and pooling them with stores (eval.pooling, eval.leaderboard)."""

import gzip

import pytest

from eval import archive, leaderboard
from eval.pooling import pooled_runs
from eval.store import ResultsStore, RunKey


def _arm_record(seed: int, returns, arm="dsaa", digest="h", overrides=()) -> dict:
    return {"metrics": {"return": list(returns), "final_return": returns[-1], "steps_to_first_success": None},
            "episodes": [[{"env_steps": 1000 * (i + 1), "episode_return": r, "success": r > 0, "options_run": 2,
                           "option_successes": 1} for i, r in enumerate(returns)]],
            "config": {"seed": seed}, "provenance": {"overrides": list(overrides), "git_commit": "abc",
                                                     "pretrain": {"iterations": [{"iteration": 0, "balance": 0.5}]}},
            "wall_seconds": 3.0}


def _store(folder, runs) -> None:
    store = ResultsStore(folder)
    for method, seed, returns, overrides in runs:
        store.put(RunKey("arm2d_hard", "fair", "quick", method, seed, "h"), _arm_record(seed, returns,
                                                                                       overrides=overrides))
    store.close()


def test_a_store_archived_and_read_back_is_the_same_store(tmp_path):
    _store(tmp_path / "a", [("dsaa", 0, [0.0, 5.0], ()), ("dsaa", 1, [0.0, 0.0], ()), ("soft_q", 0, [1.0, 0.0], ())])
    runs = ResultsStore(tmp_path / "a").runs()
    path = archive.write(tmp_path / "x.jsonl.gz", "demo", [archive.run_record(r, r["method"]) for r in runs])
    again = archive.write(tmp_path / "y.jsonl.gz", "demo", [archive.run_record(r, r["method"]) for r in runs[::-1]])
    assert path.read_bytes() == again.read_bytes()  # deterministic: no timestamp, sorted records
    header, records = archive.read(path)
    assert header["experiment"] == "demo" and [r["seed"] for r in records] == [0, 1, 0]
    assert archive.into_store(path, tmp_path / "b") == 3
    assert ResultsStore(tmp_path / "b").runs() == [{**r, "finished_at": r2["finished_at"]} for r, r2 in
                                                   zip(runs, ResultsStore(tmp_path / "b").runs())]
    assert [r["metrics"] for r in ResultsStore(tmp_path / "b").runs()] == [r["metrics"] for r in runs]


def test_an_archive_refuses_two_records_of_one_run_and_files_that_are_not_archives(tmp_path):
    one, other = ({"kind": "run", "arm": "dsaa", "task": "t", "protocol": "p", "preset": "q", "seed": 0, "x": x}
                  for x in (1, 2))
    with pytest.raises(archive.ArchiveError, match="two different records"):
        archive.write(tmp_path / "a.jsonl.gz", "demo", [one, other])
    with pytest.raises(archive.ArchiveError, match="kind 'movie'"):
        archive.write(tmp_path / "a.jsonl.gz", "demo", [{"kind": "movie"}])
    (tmp_path / "b.jsonl.gz").write_bytes(b"not gzip")
    with pytest.raises(archive.ArchiveError, match="is not a run archive"):
        archive.read(tmp_path / "b.jsonl.gz")
    (tmp_path / "c.jsonl.gz").write_bytes(gzip.compress(b'{"kind": "archive", "schema_version": 99}\n'))
    with pytest.raises(archive.ArchiveError, match="schema version 99"):
        archive.read(tmp_path / "c.jsonl.gz")
    with pytest.raises(archive.ArchiveError, match="no run archive at"):
        archive.read(tmp_path / "missing.jsonl.gz")


def test_merging_keeps_a_resumed_run_and_refuses_one_with_other_results(tmp_path):
    _store(tmp_path / "a", [("dsaa", 0, [0.0, 5.0], ())])
    [run] = ResultsStore(tmp_path / "a").runs()
    record = archive.run_record(run, "dsaa")
    later = {**record, "finished_at": "2030-01-01 00:00:00", "wall_seconds": 9.0,
             "provenance": {**record["provenance"], "git_commit": "def"}}
    assert archive.merged([record], [later], "x") == [record]  # the same run, finished again elsewhere
    changed = {**record, "metrics": {**record["metrics"], "final_return": 1.0}}
    with pytest.raises(archive.ArchiveError, match="other results than the store's"):
        archive.merged([record], [changed], "x")


def test_a_run_converted_from_an_export_is_pooled_but_not_loaded_into_a_store(tmp_path):
    converted = {"kind": "run", "arm": "dsaa", "task": "arm2d_hard", "protocol": "fair", "preset": "paper",
                 "method": "dsaa", "seed": 0, "config_hash": None, "config": None, "wall_seconds": None,
                 "finished_at": None, "episodes": [[]], "metrics": {"return": [0.0], "final_return": 0.0},
                 "provenance": {"overrides": [], "converted_from": "docs/results/x"}}
    path = archive.write(tmp_path / "old.jsonl.gz", "demo", [converted])
    with pytest.raises(archive.ArchiveError, match="converted from exports"):
        archive.into_store(path, tmp_path / "store")
    assert [r["method"] for r in pooled_runs(archives=[path])] == ["dsaa"]


def test_an_archive_pools_with_a_store_under_its_arm_names(tmp_path, capsys):
    """An archive's arms (two settings of DSAA) stand side by side; a run in both a store and an archive,
    or a method whose runs differ in overrides, is an error."""
    _store(tmp_path / "walk", [("dsaa", s, r, ("dsaa.walk.epsilon=1",)) for s, r in ((0, [0.0, 1.0]), (1, [0.0, 0.0]))])
    walk = [archive.run_record(r, "dsaa_walk_only") for r in ResultsStore(tmp_path / "walk").runs()]
    path = archive.write(tmp_path / "walk.jsonl.gz", "ablation", walk)
    _store(tmp_path / "full", [("dsaa", 0, [0.0, 300.0], ()), ("dsaa", 1, [0.0, 0.0], ())])
    assert leaderboard.main(["--runs", str(tmp_path / "full"), "--archives", str(path), "--out",
                             str(tmp_path / "pool")]) == 0
    markdown = (tmp_path / "pool" / "leaderboard.md").read_text()
    assert "| arm2d_hard | fair | quick | mean_return | dsaa_walk_only | 0.62 |" in markdown  # (1 + .5 + .5 + 0.5)/4
    assert leaderboard.main(["--archives", str(path), "--focus", "dsaa_walk_only", "--out",
                             str(tmp_path / "focus")]) == 0
    with pytest.raises(SystemExit):
        leaderboard.main(["--archives", str(path), "--focus", "soft_q", "--out", str(tmp_path / "nope")])
    assert "--focus 'soft_q': the pool has no runs of it; it holds dsaa_walk_only" in capsys.readouterr().err
    twice = archive.write(tmp_path / "twice.jsonl.gz", "ablation",
                          [archive.run_record(r, "dsaa") for r in ResultsStore(tmp_path / "full").runs()])
    for argv, message in ((["--runs", str(tmp_path / "full"), "--archives", str(twice)], "pool each run once"),
                          (["--runs", str(tmp_path / "full"), str(tmp_path / "walk")], "different --set overrides")):
        with pytest.raises(SystemExit):
            leaderboard.main([*argv, "--out", str(tmp_path / "bad")])
        assert message in capsys.readouterr().err
    assert not (tmp_path / "bad").exists()


def test_a_pool_of_some_seeds_refuses_a_seed_that_a_method_lacks(tmp_path, capsys):
    """`--seeds` scores every method on the same seeds: an ablation run on fewer seeds is compared on those."""
    _store(tmp_path / "full", [("dsaa", s, [0.0, float(s)], ()) for s in range(3)])
    _store(tmp_path / "walk", [("dsaa", s, [0.0, 1.0], ("dsaa.walk.epsilon=1",)) for s in range(2)])
    walk = archive.write(tmp_path / "walk.jsonl.gz", "ablation", [archive.run_record(r, "dsaa_walk_only")
                                                                   for r in ResultsStore(tmp_path / "walk").runs()])
    with pytest.raises(SystemExit):
        leaderboard.main(["--runs", str(tmp_path / "full"), "--archives", str(walk), "--seeds", "0", "1", "2",
                          "--out", str(tmp_path / "pool")])
    assert "dsaa_walk_only of arm2d_hard has no run of seed 2 in the pool (it has seeds 0, 1)" in \
        capsys.readouterr().err
    assert leaderboard.main(["--runs", str(tmp_path / "full"), "--archives", str(walk), "--seeds", "0", "1",
                             "--out", str(tmp_path / "pool")]) == 0
    assert sorted({(r["method"], r["seed"]) for r in pooled_runs([tmp_path / "full"], [walk], seeds=[0, 1])}) == [
        ("dsaa", 0), ("dsaa", 1), ("dsaa_walk_only", 0), ("dsaa_walk_only", 1)]

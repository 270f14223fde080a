"""eval.leaderboard: the leaderboard's tables, curves and probabilities from a store."""

import csv

import pytest

from eval import leaderboard
from eval.store import ResultsStore, RunKey

RECORD = {"metrics": {"diffusion_time": [1]}, "episodes": [[]], "config": {}, "provenance": {}, "wall_seconds": 1.0}


def test_leaderboard_cli_rebuilds_from_the_store(tmp_path, capsys):
    store = ResultsStore(tmp_path)
    for seed, times in enumerate(([1, 3], [2, 21])):
        store.put(RunKey("fourrooms_grid", "fair", "quick", "random", seed, "h"),
                  {**RECORD, "metrics": {"diffusion_time": times, "solved": [t <= 20 for t in times]}})
    store.close()
    assert leaderboard.main(["--runs", str(tmp_path)]) == 0
    text = (tmp_path / "leaderboard.md").read_text()
    assert "| fourrooms_grid | fair | quick | random | diffusion_time | 4 | 6.75 |" in text
    assert text.count("\n") >= 3 and "| 1 |" in text  # one unsolved task, counted
    with pytest.raises(SystemExit):
        leaderboard.main(["--runs", str(tmp_path / "empty")])
    assert "no results store" in capsys.readouterr().err


def _put_arm_run(store, method: str, seed: int, returns: list[float], overrides=()) -> None:
    first = 2000 if any(returns) else None
    store.put(RunKey("arm2d_hard", "fair", "quick", method, seed, "h"),
              {**RECORD, "metrics": {"return": returns, "final_return": returns[-1], "steps_to_first_success": first},
               "episodes": [[{"env_steps": 1000 * (i + 1), "episode_return": r, "success": r > 0,
                              "options_run": 3 + i, "option_successes": i} for i, r in enumerate(returns)]],
               "provenance": {"overrides": list(overrides),
                              "pretrain": {"iterations": [{"iteration": 1, "balance": 0.25},
                                                          {"iteration": 0, "balance": 0.5}]}}})


def test_arm_leaderboard_reports_the_last_and_the_mean_episode_return(tmp_path):
    store = ResultsStore(tmp_path)
    for seed, returns in enumerate(([0.0, 300.0, 0.0], [0.0, 0.0, 0.0])):  # seed 0 succeeds once, not at the end
        _put_arm_run(store, "dsaa", seed, returns)
    store.close()
    result = leaderboard.build(tmp_path)
    with (tmp_path / "per_episode.csv").open() as handle:
        episodes = list(csv.DictReader(handle))
    assert [(e["seed"], e["episode"], e["episode_return"], e["success"], e["options_run"], e["option_successes"])
            for e in episodes[:3]] == [("0", "1", "0.0", "False", "3", "0"), ("0", "2", "300.0", "True", "4", "1"),
                                       ("0", "3", "0.0", "False", "5", "2")]
    assert len(episodes) == 6 and list(episodes[0]) == ["task", "protocol", "preset", "method", "seed", "episode",
                                                        "env_steps", "episode_return", "success", "options_run",
                                                        "option_successes"]
    with (tmp_path / "per_iteration.csv").open() as handle:
        iterations = list(csv.DictReader(handle))
    assert [(i["seed"], i["iteration"], i["balance"]) for i in iterations] == [
        ("0", "0", "0.5"), ("0", "1", "0.25"), ("1", "0", "0.5"), ("1", "1", "0.25")]
    rows = {row["metric"]: row for row in result["rows"]}
    assert set(rows) == {"final_return", "mean_return"}
    assert rows["final_return"]["mean"] == 0.0  # the last episode misses seed 0's success ...
    assert rows["mean_return"]["mean"] == pytest.approx(50.0)  # ... the mean over episodes counts it: (100 + 0) / 2
    assert rows["final_return"]["unsolved"] == rows["mean_return"]["unsolved"] == 1  # seed 1 never got a reward
    assert "returns.png" in result["pictures"]


def test_a_run_rewarded_in_an_episode_that_ends_above_the_line_is_not_unsolved(tmp_path):
    store = ResultsStore(tmp_path)
    store.put(RunKey("arm2d_hard", "fair", "quick", "dsaa", 0, "h"),  # the ball below the line, then back above
              {**RECORD, "metrics": {"return": [0.0, 37.0], "final_return": 37.0, "steps_to_first_success": None},
               "episodes": [[{"env_steps": 1000 * (i + 1), "episode_return": r, "success": False, "options_run": 0,
                              "option_successes": 0} for i, r in enumerate([0.0, 37.0])]]})
    _put_arm_run(store, "dsaa", 1, [0.0, 0.0])
    store.close()
    rows = {row["metric"]: row for row in leaderboard.build(tmp_path)["rows"]}
    assert rows["final_return"]["unsolved"] == rows["mean_return"]["unsolved"] == 1  # seed 1 alone


def test_arm_leaderboard_gives_the_probability_that_dsaa_earns_a_higher_mean_return(tmp_path):
    store = ResultsStore(tmp_path)
    for seed, returns in enumerate(([0.0, 300.0, 0.0], [0.0, 0.0, 0.0])):  # DSAA: one rewarded seed of two
        _put_arm_run(store, "dsaa", seed, returns)
    for seed in range(2):
        _put_arm_run(store, "soft_q", seed, [0.0, 0.0, 0.0])  # soft Q: never rewarded
    store.close()
    result = leaderboard.build(tmp_path)
    [row] = result["improvements"]
    assert (row["metric"], row["baseline"]) == ("mean_return", "soft_q")
    assert row["p_dsaa_better"] == pytest.approx(0.75)  # higher is better: (1 win + 1 tie * 0.5 per pair) / 2
    markdown = (tmp_path / "leaderboard.md").read_text()
    assert "| arm2d_hard | fair | quick | mean_return | soft_q | 0.75 |" in markdown
    with (tmp_path / "improvements.csv").open() as handle:
        assert list(csv.DictReader(handle)) == [{"task": "arm2d_hard", "protocol": "fair", "preset": "quick",
                                                 "metric": "mean_return", "baseline": "soft_q",
                                                 "p_dsaa_better": "0.75"}]


def test_the_leaderboard_says_a_quick_preset_is_no_result_and_flags_a_collapsed_abstraction(tmp_path):
    store = ResultsStore(tmp_path)
    _put_arm_run(store, "soft_q", 0, [0.0, 0.0])
    for seed, (edges, balance) in enumerate((([], 0.0), ([[0, 1], [1, 0]], 0.9), ([[0, 1]], 0.05))):
        store.put(RunKey("arm2d_hard", "fair", "quick", "dsaa", seed, "h"),
                  {**RECORD, "metrics": {"return": [0.0, 0.0], "final_return": 0.0, "steps_to_first_success": None},
                   "episodes": [[{"env_steps": 1000 * (i + 1), "episode_return": 0.0, "success": False,
                                  "options_run": 0, "option_successes": 0} for i in range(2)]],
                   "provenance": {"overrides": [], "pretrain": {"edges": edges, "balance": balance}}})
    store.close()
    (tmp_path / "videos").mkdir()
    (tmp_path / "videos" / "arm2d_hard_fair_quick_dsaa.mp4").write_bytes(b"")
    folder = tmp_path / "abstractions" / "arm2d_hard_fair_quick_dsaa"
    folder.mkdir(parents=True)
    for name in ("abstraction.png", "graph.png"):
        (folder / name).write_bytes(b"")
    leaderboard.build(tmp_path)
    markdown = (tmp_path / "leaderboard.md").read_text()
    assert markdown.startswith("**quick preset: a check of the pipeline, not a result")
    assert ("dsaa on arm2d_hard (fair protocol, quick preset): the final abstraction collapsed on seeds 0, 2 "
            "(balance below 0.2 or no graph edge)") in markdown
    assert "soft_q on arm2d_hard" not in markdown.split("collapsed")[0].split("Warning")[-1]  # no abstraction
    page = (tmp_path / "leaderboard.html").read_text()
    assert "quick preset: a check of the pipeline, not a result" in page and "collapsed on seeds 0, 2" in page
    assert "<figcaption>Episode return against online environment steps" in page  # every picture says what it is
    assert "<a href='abstractions/arm2d_hard_fair_quick_dsaa/graph.png'>its abstract graph</a>" in page
    assert "poses per state" not in page  # a picture that was not drawn is not linked
    assert "<a href='videos/arm2d_hard_fair_quick_dsaa.mp4'>arm2d_hard_fair_quick_dsaa</a>" in page

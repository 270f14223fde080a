"""docs/results.md, its figures and the README's table, rendered from the archives (eval.report)."""

import re
from pathlib import Path

import pytest

from eval import leaderboard, report

ROOT = Path(__file__).resolve().parents[2]


def test_the_committed_report_is_what_the_archives_render(capsys):
    """The formatter check: rendering the committed archives gives the committed files, byte for byte."""
    assert report.main(check=True) == 0, capsys.readouterr().err


def test_table_1_under_the_authors_protocol_comes_out_of_its_archive():
    rows = {r["method"]: r for r in leaderboard.table_rows(report.experiment_runs("table1_grid_paper"))
            if r["metric"] == "diffusion_time"}
    means = {method: round(row["mean"], 2) for method, row in rows.items()}
    assert means == {"dsaa": 1.73, "contrastive": 6.30, "eigenoptions": 11.60, "random": 27.70,
                     "successor_options": 27.47}
    assert round(rows["dsaa"]["std"], 2) == 1.71 and rows["dsaa"]["unsolved"] == 0


def _arm_run(method, seed, returns):
    return {"task": "arm2d_hard", "protocol": "fair", "preset": "paper", "method": method, "seed": seed,
            "config_hash": "h", "provenance": {}, "metrics": {"return": returns, "final_return": returns[-1]}}


def test_an_arm_verdict_says_better_only_when_the_intervals_are_apart():
    ahead = [_arm_run("dsaa", s, [100.0 + s, 200.0]) for s in range(6)]
    behind = [_arm_run("soft_q", s, [0.0, float(s % 2)]) for s in range(6)]
    assert "**better** than soft Q" in report._arm_verdict(ahead + behind, "dsaa", "soft_q")
    mixed = [_arm_run("dsaa", s, [0.0, 100.0 * (s % 2)]) for s in range(6)]
    assert "**not told apart** from soft Q" in report._arm_verdict(mixed + behind, "dsaa", "soft_q")
    assert report.seeds_rewarded(mixed) == [1, 3, 5] and report.rewarded_episodes(mixed) == (3, 12)


def test_the_readme_table_is_the_rendered_one_and_a_missing_marker_is_named():
    text = (ROOT / "README.md").read_text()
    assert report.readme_table() in text and report.quickstart_block() in text
    with pytest.raises(ValueError, match="no rendered results table"):
        report.render_readme("# a README without the markers\n")
    with pytest.raises(ValueError, match="no rendered main command's output"):
        report.render_readme(f"{report.README_BEGIN}\n{report.README_END}\n")


def test_the_readme_headline_says_every_rows_verdict():
    """The two sentences above the README's table are the table's verdicts, paper protocols then fair."""
    block = report.readme_table().splitlines()
    headline = block[2]
    rows = [line for line in block if line.startswith("| `")]
    assert headline.startswith("Under the paper's protocols: ") and ". Under the fair ones" in headline
    paper, fair = headline.split(". Under the fair ones")
    for row in rows:
        task, protocol, *_, verdict = [cell.strip() for cell in row.strip("|").split("|")]
        assert f"{task}: {verdict}" in (paper if protocol == "paper" else fair), row


@pytest.mark.parametrize("doc", ["README.md", "docs/results.md", "docs/history.md"])
def test_every_file_a_document_links_is_committed(doc):
    path = ROOT / doc
    targets = [t for t in re.findall(r"\]\(([^)#\s]+)", path.read_text()) if not t.startswith(("http:", "https:"))]
    assert targets
    assert [t for t in targets if not (path.parent / t).exists()] == []


def test_the_stopping_rule_finds_every_saved_run_of_the_authors_at_its_saved_length():
    """The authors' loops stopped at their rule (or at soft Q's cap of 999 episodes): applied to the lists
    they saved, as their code saw them, the rule first holds at each list's own length."""
    from eval.metrics import episodes_to_threshold

    _, records = report._records("authors_figure7e")
    assert len(records) == 4
    for record in records:
        method = record["name"].split("/")[0]
        for successes in record["rows"]:
            count, reached = episodes_to_threshold(successes, 10, report.AUTHORS_THRESHOLDS[method])
            assert (count, reached) == ((len(successes), True) if len(successes) < report.AUTHORS_CAP else
                                        (len(successes) + 1, False)), record["name"]
            if method == "dsaa":
                assert successes[0] is False  # their first entry, appended before any episode ran


def _paper_run(method, seed, successes):
    from eval.metrics import episodes_to_threshold

    episodes, met = episodes_to_threshold(successes)
    return {"task": "arm2d_easy_code", "protocol": "paper", "preset": "paper", "method": method, "seed": seed,
            "config_hash": "h", "provenance": {},
            "metrics": {"return": [float(s) for s in successes], "final_return": float(successes[-1]),
                        "success": successes, "episodes_to_threshold": episodes, "threshold_met": met,
                        "final_success_rate": sum(successes[-10:]) / 10, "stopped": met}}


def test_an_episode_stalls_where_it_earns_nothing_and_its_options_rarely_reach_their_target():
    def episode(reward, reached, run):
        return {"episode_return": reward, "option_successes": reached, "options_run": run}

    uniform, stalled, rewarded, moving = episode(0.0, 0, 0), episode(0.0, 5, 50), episode(9.0, 0, 50), episode(0, 6, 50)
    missed, met = _paper_run("dsaa", 1, [False] * 12), _paper_run("dsaa", 2, [False] * 2 + [True] * 10)
    missed["episodes"] = [[uniform, stalled, stalled, moving]]
    met["episodes"] = [[uniform, rewarded, stalled]]
    assert report.stalled_episodes(missed) == (2, 3) and report.stalled_episodes(met) == (1, 2)
    sentence, = report._stalled_sentences([missed, met, _paper_run("random", 1, [False] * 12)])
    assert sentence.endswith("of those that ran options: 2 of 3 on the seeds that missed the threshold (1); "
                             "1 of 2 on the seeds that met the threshold (2).")
    met["episodes"] = [[uniform]]
    assert report._stalled_sentences([met]) == []  # no option ran: nothing to say



def test_the_option_probe_verdict_asks_whether_the_options_lose_half_their_reach():
    def rows(variant, seed, reached, successes):
        first = {"variant": variant, "overrides": "", "seed": seed, "after": "retraining", "episode": 20,
                 "success": None, "reached": reached[0], "starts": 60}
        # an episode earned reward where it "succeeded"; what counts is the reward (the archived rows' success
        # is the last step's, fixed since): episode_return carries it
        return [first] + [{**first, "after": "episode", "episode": 20 + i, "success": False,
                           "episode_return": 50.0 if ok else 0.0, "reached": r}
                          for i, (r, ok) in enumerate(zip(reached[1:], successes))]

    groups = {("x400", 0): rows("x400", 0, [53, 25, 5], [True, False]),
              ("x400", 1): rows("x400", 1, [40, 30, 19], [False, True]),
              ("x1", 0): rows("x1", 0, [40, 51, 55], [True, True]),
              ("x1", 1): rows("x1", 1, [30, 16, 15], [False, False])}
    summary = report.option_reach_summary(groups)
    assert [(s["first"], s["last"], s["fewest"], s["rewarded"], s["last_episode"], s["degraded"]) for s in summary] \
        == [(53, 5, 5, 1, 22, True), (40, 19, 19, 1, 22, True), (40, 55, 51, 2, 22, False),
            (30, 15, 15, 0, 22, False)]  # 15 is half of 30: not fewer than half
    assert [s["mean"] for s in summary] == [15, 24.5, 53, 15.5]  # over the measurements after an episode
    # a second retraining resets what the episodes after it are held against
    retrained = rows("x1", 2, [40, 30, 10], [False, False])
    retrained[2] = {**retrained[2], "after": "retraining"}
    assert not report.option_reach_summary({("x1", 2): retrained + rows("x1", 2, [10, 6], [False])[1:]})[0][
        "degraded"]
    assert report._option_reach_verdict(summary).startswith("with the authors' task reward x 400 (`x400`) the "
                                                             "options' online learning **undoes them**")
    groups[("x1", 1)] = rows("x1", 1, [30, 16, 14], [False, False])
    assert report._option_reach_verdict(report.option_reach_summary(groups)) == (
        "mixed: the options lose half their reach within an iteration on `x400` seed 0, `x400` seed 1, `x1` seed 1")
    assert report._option_reward_contrast(summary) == []  # x1 reaches more on seed 0 only: no rule for every seed

    def result(variant, seed, mean, rewarded):
        return {"variant": variant, "seed": seed, "mean": mean, "rewarded": rewarded}

    as_run = [result("x400", 0, 6.8, 17), result("x400", 3, 12.2, 21)]
    contrast, = report._option_reward_contrast(as_run + [result("x1", 0, 23.6, 8), result("x1", 3, 28.0, 3)])
    assert contrast.startswith("with `x1` the options reach their target more often on every seed probed and yet "
                               "earn reward in fewer episodes")
    contrast, = report._option_reward_contrast(as_run + [result("x1", 0, 23.6, 18), result("x1", 3, 28.0, 22)])
    assert contrast.endswith("reach their target more often and earn reward in more episodes on every seed probed")
    assert report._option_reward_contrast(as_run + [result("x1", 5, 23.6, 8)]) == []  # no seed in common
    steady = {key: rows(*key, [40, 40, 40], [False, False]) for key in groups}
    assert report._option_reach_verdict(report.option_reach_summary(steady)).startswith("no measurable difference")

def test_the_retraining_probe_verdict_compares_each_later_retraining_with_the_first_abstraction(monkeypatch):
    def row(iteration, used, first_used, refused, steps=100_000, seed=9, balance=0.5, variant="as_run"):
        return {"variant": variant, "seed": seed, "iteration": iteration, "steps": steps,
                "joint_limit_moves": refused, "states_used": used, "balance": balance,
                "first_states_used": first_used, "first_balance": 0.75}

    rows = [row(1, 7, 7, 0), row(2, 1, 7, 40_000, balance=0.0), row(3, 2, 6, 20_000)]
    assert report.retraining_data_verdict(rows) == (
        "**the retraining loses abstract states**: every one of the 2 later retrainings probed left fewer abstract "
        "states on its data than the first abstraction labels it with (3 abstract states in all against the first "
        "abstraction's 13 on the same data, balance 0.25 against 0.75 on average); the arm refused 30% of the "
        "options' moves at a joint limit, against 0% of the uniform random iteration's")
    huber = [row(1, 7, 7, 0, variant="huber"), row(2, 5, 7, 10_000, variant="huber")]
    contrast, = report._retraining_variant_contrast({("as_run", 9): rows, ("huber", 9): huber,
                                                     ("huber", 4): huber})  # seed 4: no as_run to compare with
    assert contrast == ("`huber` against `as_run` after the first retraining (seed 9: 10% vs 30% of the moves "
                        "refused at a joint limit, 5 vs 3 abstract states retrained): fewer moves refused at a joint "
                        "limit on every seed probed")
    assert report._retraining_variant_contrast({("as_run", 9): rows}) == []
    assert report.retraining_data_verdict(rows[:1] + [row(2, 7, 7, 10)]).startswith(
        "the retraining keeps the abstract states: no later retraining left fewer")
    assert report.retraining_data_verdict(rows + [row(4, 6, 6, 0)]).startswith(
        "mixed: 2 of the 3 later retrainings left fewer")
    assert report.retraining_data_verdict(rows[:1]) == "no retraining after the first was probed"
    # the probe's repeat is checked against the archived run's retrainings, seed and retraining by seed
    archived_run = {"method": "dsaa", "seed": 9, "provenance": {"pretrain": {"online_iterations": [
        {"states_used": 7, "balance": 0.5}, {"states_used": 1, "balance": 0.0}]}}}
    monkeypatch.setattr(report, "experiment_runs", lambda name: [archived_run, {**archived_run, "method": "x"}])
    assert report._matching_archived_retrainings(rows + [row(1, 7, 7, 0, seed=4)], "dsaa", "e") == (2, 2)
    assert report._matching_archived_retrainings([row(1, 6, 7, 0)], "dsaa", "e") == (0, 1)


def test_the_planner_probe_verdict_says_where_the_way_back_to_the_reward_fails():
    def row(iteration, planning, reward, at_source=0, paid=0, route=(0, 0), no_path=0, first=None):
        return {"variant": "as_run", "seed": 3, "iteration": iteration, "episode_return": reward,
                "planning": planning, "pair": [1, 2] if planning else None, "route_options": route[0],
                "route_reached": route[1], "no_path": no_path, "at_source": at_source, "pair_paid": paid,
                "first_reward": first}

    rows = [row(1, False, 10.0, first="walk"), row(1, True, 0.0, route=(30, 3), no_path=2),
            row(1, True, 0.0, route=(20, 1)), row(1, True, 5.0, at_source=1, paid=1, route=(4, 2), first="pair"),
            row(2, False, 0.0), row(2, True, 0.0, at_source=3, route=(6, 3))]
    s = report.planner_route_summary(rows)
    assert (s["episodes"], s["rewarded"], s["planned"], s["planned_rewarded"], s["failed"]) == (6, 2, 4, 1, 3)
    assert (s["never_at_source"], s["ran_unpaid"], s["route_options"], s["route_reached"]) == (2, 1, 60, 9)
    assert (s["no_path"], s["at_source"], s["pair_paid"], s["self_loop_pairs"]) == (2, 4, 1, 0)
    assert s["first_reward"] == {"pair": 1, "route": 0, "walk": 1}  # the walk's: an episode not planned in
    assert report._planner_route_verdict([s]) == (
        "**the route fails**: in 2 of the 3 planned episodes that earned nothing the agent never reached the "
        "rewarded pair's source (its options toward the source reached their target in 9 of 60 tries, and 2 of "
        "its choices found no path; the pair's own action, run from its source, earned reward in 1 of 4 runs)")
    unpaid = report.planner_route_summary([row(1, True, 0.0, at_source=2), row(1, True, 0.0, at_source=1)])
    assert report._planner_route_verdict([unpaid]).startswith("**the pair fails**: in 2 of the 2 planned")
    both = report.planner_route_summary([row(1, True, 0.0, at_source=2), row(1, True, 0.0)])
    assert report._planner_route_verdict([both]).startswith("both: of the 2 planned episodes that earned nothing, "
                                                            "1 never reached")
    assert report._planner_route_verdict([report.planner_route_summary(rows[:1] + rows[3:4])]) == (
        "the planner brings the reward back in every episode it plans in")

    def seed(number, rewarded, paid=1):
        return {"seed": number, "rewarded": rewarded, "pair_paid": paid, "at_source": 10}

    as_run = [seed(3, 12), seed(9, 15)]
    contrast, = report._planner_variant_contrast({"as_run": as_run, "first": [seed(3, 20, 4), seed(9, 16)]})
    assert contrast == ("`first` against `as_run` (seed 3: 20 vs 12 episodes rewarded, the pair's runs earning "
                        "reward 4 of 10 vs 1 of 10, seed 9: 16 vs 15 episodes rewarded, the pair's runs earning "
                        "reward 1 of 10 vs 1 of 10): more episodes rewarded on every seed probed")
    contrast, = report._planner_variant_contrast({"as_run": as_run, "first": [seed(3, 20), seed(9, 14)]})
    assert contrast.endswith("no measurable difference in the episodes rewarded (neither more nor fewer on every "
                             "seed)")
    assert report._planner_variant_contrast({"as_run": as_run, "first": [seed(5, 20)]}) == []  # no seed in common


def test_the_figure7e_table_and_verdict_are_rules_over_the_runs():
    """Episodes to the threshold per seed (censored as >N), their median, and the target as a rule: 9 of 10
    seeds at the threshold within the authors' range, soft Q slower with the CIs apart; open with fewer."""
    fast = [_paper_run("dsaa", s, [False] * (30 + s) + [True] * 10) for s in range(10)]
    slow = [_paper_run("soft_q_authors", s, [False] * 200) for s in range(10)]
    lines, stats = report._figure7e_table(fast + slow)
    assert stats["dsaa"]["met"] == 10 and stats["dsaa"]["median"] == 42.5 and stats["soft_q_authors"]["met"] == 0
    assert any("| >200, >200," in line for line in lines)
    verdict = report._figure7e_verdict(stats, [33, 56])
    assert verdict.startswith("**reproduced**") and "needs more episodes, CIs apart" in verdict
    assert report._figure7e_verdict(stats, [33, 40]).startswith("**not reproduced**")  # median outside their range
    _, few = report._figure7e_table(fast[:3] + slow[:3])
    assert report._figure7e_verdict(few, [33, 56]).startswith("**open** (3 of 10 seeds run)")
    _, baselines_only = report._figure7e_table(slow[:2])  # an archive of the baselines' first seeds only
    assert report._figure7e_verdict(baselines_only, [33, 56]) == "**open** (0 of 10 seeds run): DSAA not run yet"
    close = [_paper_run("soft_q_authors", s, [False] * (32 + s) + [True] * 10) for s in range(10)]
    _, overlapping = report._figure7e_table(fast + close)  # soft Q as fast as DSAA: only DSAA's part holds
    verdict = report._figure7e_verdict(overlapping, [33, 56])
    assert verdict.startswith("**partly reproduced**") and "the CIs overlap" in verdict
    assert "10 inside that range, 0 below, 0 above" in verdict and "4 inside that range, 0 below, 6 above" in \
        report._figure7e_verdict(overlapping, [38, 41])
    stuck = [_paper_run("dsaa", s, [False] * 200) for s in range(2)]  # two misses: 9 of 10 is out of reach
    _, early = report._figure7e_table(stuck + fast[2:4] + slow)
    assert report._figure7e_verdict(early, [33, 56]).startswith("**not reproduced** (4 of 10 seeds run, 2 missed")
    _, one = report._figure7e_table(fast + slow[:1])
    assert "on 1 seed(s): too few to compare by intervals" in report._figure7e_verdict(one, [33, 56])


def test_the_one_action_verdict_is_a_rule_over_its_table(monkeypatch):
    """Whether a held action alone would meet the stopping rule's rate is computed, not written."""
    def rows(held):
        return [{"task": "arm2d_easy_code", "policy": "uniform", "episodes": 20, "successes": 1,
                 "median_first_reward_step": 3000},
                {"task": "arm2d_easy_code", "policy": "action 4", "episodes": 20, "successes": held,
                 "median_first_reward_step": 1500}]

    monkeypatch.setattr(report, "archived", lambda name: True)
    monkeypatch.setattr(report, "_provenance", lambda name, runs=None: "")
    for held, expected in ((7, "no held action succeeds as often as the stopping rule asks"),
                           (15, "a held action alone succeeds more often than the stopping rule asks (0.7) on "
                                "`arm2d_easy_code`")):
        monkeypatch.setattr(report, "table", lambda name, table_name, held=held: rows(held))
        summary = []
        text = "\n".join(report._one_action_block(summary))
        assert expected in text and f"(action 4) earns the reward in {held} of 20 episodes" in text
        assert "uniform actions in 1 of 20" in summary[0][2]


def test_the_fair_verdict_stays_open_until_every_declared_seed_ran(monkeypatch):
    """With fewer seeds than declared the fair protocol's verdict is open; from MIN_SEEDS_FOR_CI seeds on each
    side it adds the comparison so far; with every seed, the intervals decide."""
    ahead = [_arm_run("dsaa", s, [100.0 + s, 200.0]) for s in range(10)]
    behind = [_arm_run("soft_q", s, [0.0, float(s % 2)]) for s in range(10)]
    assert report._fair_verdict(ahead[:1] + behind[:1], 10) == \
        "**open** (1 of 10 seeds run): too few seeds to compare by intervals"
    assert report._fair_verdict(ahead[:4] + behind[:3], 10).startswith(
        "**open** (DSAA 4, soft Q 3 of 10 seeds run): so far DSAA better than soft Q (P = 1.00")
    assert report._fair_verdict(ahead[:2], 10) == "**open** (DSAA 2, soft Q 0 of 10 seeds run): soft Q not run yet"
    # with neither compared method run, the count says whose seeds it counts (random's may all be there)
    floor = [_arm_run("random", s, [0.0, 0.0]) for s in range(10)]
    assert report._fair_verdict(floor, 10) == \
        "**open** (0 of 10 seeds of DSAA and soft Q run): DSAA and soft Q not run yet"
    assert report._fair_verdict(ahead + behind, 10).startswith("DSAA **better** than soft Q")
    # the README's P(DSAA better) follows the same rule: none below MIN_SEEDS_FOR_CI seeds on either side
    for runs, expected in ((ahead[:4] + behind[:2], None), (ahead[:3] + behind[:3], 1.0)):
        monkeypatch.setattr(report, "experiment_runs", lambda name, runs=runs: runs)
        assert report.fair_result.__wrapped__("reward_arm2d_easy_code")[2] == expected
    table = report._success_table([_paper_run("dsaa", s, [False] * 30 + [True] * 10) for s in (0, 1, 2, 5)] +
                                  [_paper_run("soft_q", 0, [False] * 40)])
    assert table[2].startswith("| soft Q | 0 | 0 of 1 | 0.00 [0.00, 0.00] |")
    # at episode 38 the last 10 hold 8 successes: above 0.7
    assert table[3] == "| DSAA | 0,1,2,5 | 4 of 4 | 1.00 [1.00, 1.00] | 38.00 [38.00, 38.00] | 4 of 4 |"


def test_a_variant_is_counted_against_its_method_on_the_seeds_both_ran():
    base = [_arm_run("dsaa", s, [1.0, 0.0, 0.0]) for s in (0, 1, 2)]
    variant = [_arm_run("dsaa_keep_abstraction", s, [1.0, 2.0, 0.0]) for s in (1, 2, 7)]
    assert report.paired_rewarded(base + variant, "dsaa_keep_abstraction", "dsaa") == [(1, 2, 1, 3), (2, 2, 1, 3)]
    assert report.paired_rewarded(base, "dsaa_keep_abstraction", "dsaa") == []


def test_a_paper_protocol_variant_is_paired_by_episodes_to_the_threshold():
    base = [_paper_run("dsaa", 1, [False] * 200), _paper_run("dsaa", 3, [False] * 30 + [True] * 10)]
    variant = [_paper_run("dsaa_keep_abstraction", s, [False] * 40 + [True] * 10) for s in (1, 3, 4)]
    pairs = report._paired_runs(base + variant, "dsaa_keep_abstraction", "dsaa")
    assert [(mine["seed"], report._episodes_cell(mine), report._episodes_cell(theirs)) for mine, theirs in pairs] == [
        (1, "48", ">200"), (3, "48", "38")]
    sentence, = report._paired_threshold_sentences(base + variant)
    assert "(1,3): at the threshold on 2 of 2 against DSAA's 1; " in sentence and sentence.endswith(
        "48 vs >200, 48 vs 38; episodes rewarded per seed, of those run (variant vs base): "
        "10 of 50 vs 0 of 200, 10 of 50 vs 10 of 40.")
    assert report._paired_threshold_sentences(base) == []


def test_the_retraining_table_counts_each_retrainings_states_over_the_seeds_that_got_there():
    def run(seed, used):
        iterations = [{"iteration": i + 1, "states_used": n} for i, n in enumerate(used)]
        return {**_arm_run("dsaa", seed, [0.0]), "config": {"abstraction": {"n_states": 8}},
                "provenance": {"pretrain": {"online_iterations": iterations}}}

    runs = [run(0, [8, 1, 3]), run(1, [6, 2]), _arm_run("soft_q", 0, [0.0])]
    assert report.retraining_states(runs, "dsaa") == [[8, 6], [1, 2], [3]]
    assert report.retraining_states(runs, "soft_q") == []
    assert report._retraining_table(runs)[-1] == "| DSAA | 7 [6, 8], 0 of 2 | 1.5 [1, 2], 1 of 2 | 3 [3, 3], 0 of 1 |"


def test_episodes_are_blocked_by_dsaas_iteration_and_a_good_block_is_followed_up():
    def run(method, seed, returns, walk=None):
        return {**_arm_run(method, seed, returns), "config": {"walk": walk} if walk else {},
                "metrics": {"return": returns, "online_steps": 10 * len(returns)}}

    # iterations of 30 steps, episodes of 10 steps: blocks of 3 episodes, the last one short
    dsaa = run("dsaa", 0, [0.0, 5.0, 1.0, 0.0, 0.0, 0.0, 2.0], {"iteration_steps": 30})
    soft_q = run("soft_q", 0, [1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 0.0])
    assert report.iteration_episodes([soft_q, dsaa]) == 3
    assert report.block_rewarded([dsaa, soft_q], "dsaa", 3) == [[2, 0, 1]]
    assert report.block_rewarded([dsaa, soft_q], "soft_q", 3) == [[2, 3, 0]]
    # a block counts as good from half its episodes up (2 of 3 here); the last block has no block after it
    assert report.after_good_block([[2, 0, 1], [2, 3, 0], [1, 2, 2]], 3) == [0, 3, 0, 2]
    with pytest.raises(ValueError, match="no online DSAA run"):
        report.iteration_episodes([soft_q])
    lines = report._iteration_table([dsaa, soft_q])
    assert lines[2] == "| method | 1-3 | 4-6 | 7-9 |"
    assert "| DSAA | 2 [2, 2] | 0 [0, 0] | 1 [1, 1] |" in lines
    assert lines[-1] == ("In the block after one where at least 2 of 3 episodes earned reward: soft Q a median "
                         "1.5 (2 such blocks); DSAA a median 0 (1 such blocks).")


def test_the_longest_streak_is_the_earliest_of_the_longest_runs_of_successes():
    assert report.longest_streak([False, True, True, False, True, True, True, False]) == (4, 6)
    assert report.longest_streak([True, True, False, True, True]) == (0, 1)  # equal lengths: the earliest
    assert report.longest_streak([False, True]) == (1, 1)
    assert report.longest_streak([False, False]) is None


def test_the_soft_q_phases_split_each_seed_around_its_longest_streak():
    def row(seed, episode, ok, value):
        return {"seed": seed, "episode": episode, "success": ok, "episode_return": 10.0 * ok, "start_value": value,
                "start_entropy": 1.0, "mean_entropy": 1.0, "td_loss": None if episode == 0 else 0.5,
                "replay_rewarded": 0.1 * episode}
    rows = [row(0, e, ok, float(e)) for e, ok in enumerate([False, False, True, True, True, False, False])]
    rows.append(row(1, 0, False, 0.0))  # a seed never rewarded has no phases
    phases = report.soft_q_loss_phases(rows)
    assert [(p["phase"], p["episodes"], p["rewarded"], p["n"]) for p in phases] == [
        ("before the first reward", "1-2", 0, 2), ("first episode of the longest streak", "3", 1, 1),
        ("last episode of the streak", "5", 1, 1), ("the episode after it", "6", 0, 1),
        ("every episode after it", "6-7", 0, 2)]
    assert phases[0]["start_value"] == 0.5 and phases[0]["td_loss"] == 0.5  # a missing loss is left out
    assert phases[-1]["replay_rewarded"] == pytest.approx(0.55)


def test_the_soft_q_probe_verdict_is_a_rule_over_its_variants():
    def rows(variant, sets, values, successes):
        return [{"variant": variant, "overrides": sets, "seed": seed, "episode": e, "mean_value": value,
                 "success": ok} for seed in (0, 1) for e, (value, ok) in enumerate(zip(values, successes))]
    steps = 13
    first = rows(report.SOFT_Q_FIRST, "soft_q.learner.gamma=0.999", [100.0 * 2 ** e for e in range(steps)],
                 [True] * 3 + [False] * (steps - 3))  # 1179 is the bound: passed twice over at episode 6
    kept = rows("gamma_0.99", "soft_q.learner.gamma=0.99", [110.0] * steps, [False] + [True] * (steps - 1))
    variants = report.soft_q_variant_rows({"gamma_0.99": kept, report.SOFT_Q_FIRST: first})
    assert [v["variant"] for v in variants] == [report.SOFT_Q_FIRST] * 2 + ["gamma_0.99"] * 2
    assert variants[0]["passed"] == 6 and variants[0]["last_10"] == 0 and round(variants[0]["bound"]) == 1179
    assert variants[2]["passed"] is None and variants[2]["last_10"] == 10 and variants[2]["streak"] == steps - 1
    after = [{"phase": "the episode after it", "replay_rewarded": 0.9}]
    _, verdict = report._soft_q_loss_verdict(after, variants)
    assert "**diverges**" in verdict and "`gamma_0.99` keeps its values bounded" in verdict
    assert "not the replay forgetting" in verdict
    steady = report.soft_q_variant_rows({report.SOFT_Q_FIRST: rows(report.SOFT_Q_FIRST, "", [50.0] * steps,
                                                                   [True] * steps)})
    assert "does not show" in report._soft_q_loss_verdict(after, steady)[1]


def test_the_arms_soft_q_discount_is_the_one_the_probe_found_keeping_its_values_and_the_reward():
    """ARM_GAMMA's comment: 0.999 diverged and lost the reward, 0.99 kept both (the archived probe)."""
    from agents.baselines.flat_soft_q import ARM_GAMMA

    variants = report.soft_q_variant_rows(report.soft_q_probe_tables())
    default = [v for v in variants if v["overrides"] == f"soft_q.learner.gamma={ARM_GAMMA}"]
    assert default and all(v["passed"] is None and v["last_10"] == 10 for v in default)
    assert all(v["passed"] is not None and v["last_10"] < 10 for v in variants if v["variant"] == report.SOFT_Q_FIRST)


def test_the_authors_runs_are_counted_within_the_paper_protocols_cap(monkeypatch):
    monkeypatch.setattr(report, "authors_dsaa_counts", lambda task: [30, 200, 201, 250] if task == "hard" else [40])
    assert report._authors_under_cap("figure7e_hard") == ("Within this cap of 200 episodes the authors' own DSAA met "
                                                          "the rule on 2 of their 4 seeds (their longest took 250: "
                                                          "their runs went on past it).")
    assert report._authors_under_cap("figure7e_easy").endswith("on 1 of their 1 seeds.")

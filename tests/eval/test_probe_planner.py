"""eval.probe_planner: DSAA's runs repeated through an agent that writes down its planner's choices."""

import numpy as np
import torch
from conftest import rewarded_arm_env, small_arm_dsaa_config

from agents.dsaa.reward_agent import DSAARewardAgent
from eval import probe_planner as probe


def _watched(seed: int = 0) -> probe.PlannerWatchedDSAA:
    env = rewarded_arm_env()
    return probe.PlannerWatchedDSAA(env.observation_space, int(env.action_space.n), seed, small_arm_dsaa_config())


def test_watching_changes_nothing_the_run_computes():
    watched = _watched(3)
    records = watched.solve(rewarded_arm_env(), 5, None, seed=3)
    env = rewarded_arm_env()
    plain = DSAARewardAgent(env.observation_space, int(env.action_space.n), 3, small_arm_dsaa_config())
    expected = plain.solve(env, 5, None, seed=3)
    assert [vars(r) for r in records] == [vars(r) for r in expected]
    for name, tensor in plain.options.net.state_dict().items():
        assert torch.equal(tensor, watched.options.net.state_dict()[name]), name
    assert np.array_equal(plain.rewarding, watched.rewarding)


def test_one_row_per_episode_with_options_and_its_counts_add_up():
    watched = _watched()
    records = watched.solve(rewarded_arm_env(), 6, None, seed=0)
    rows = watched.rows
    assert [r["episode"] for r in rows] == [2, 3, 4, 5]  # the first 2 episodes are uniform random actions
    assert [r["iteration"] for r in rows] == [1, 1, 2, 2]
    assert [r["episode_return"] for r in rows] == [r.episode_return for r in records[2:]]
    assert [r["success"] for r in rows] == [r.success for r in records[2:]]  # any reward, as the run counts it
    for row in rows:
        assert 0 <= row["route_reached"] <= row["route_options"] and 0 <= row["pair_paid"] <= row["at_source"]
        assert (row["first_reward"] is None) == (row["episode_return"] == 0)
        assert row["first_reward"] in (*probe.CHOICES, None)
        if not row["planning"]:  # nothing rewarded yet in this iteration: the planner never chose
            assert row["pair"] is None and row["route_options"] == row["at_source"] == row["no_path"] == 0
            assert row["first_reward"] in ("walk", None)
    # the line is just above the start: an iteration's second episode plans to a pair its first rewarded
    assert [row["planning"] for row in rows] == [False, True, False, True]
    assert all(row["route_options"] + row["at_source"] > 0 for row in rows if row["planning"])


def _planning_agent():
    """An agent after its first retraining, with the pair (source, its first neighbour) rewarded."""
    watched = _watched()
    watched.solve(rewarded_arm_env(), 2, None, seed=0)
    watched.retrain()
    watched._row = {"route_options": 0, "route_reached": 0, "no_path": 0, "at_source": 0, "pair_paid": 0,
                    "first_reward": None}
    source = next(s for s in range(watched.graph.n_states) if watched.graph.neighbours(s))
    watched.rewarding[source, watched.graph.neighbours(source)[0]] = 5.0
    return watched, source


def test_at_the_source_the_choice_is_the_pair_elsewhere_the_route_or_no_path(monkeypatch):
    watched, source = _planning_agent()
    assert watched.choose(source) == watched.rewarded_pair()[1] and watched._choice == "pair"
    watched.credit(source, watched.rewarded_pair()[1], reward=1.0, earned=0.0)
    assert watched._row["at_source"] == 1 and watched._row["pair_paid"] == 1 and watched._row["first_reward"] == "pair"
    monkeypatch.setattr(watched.graph, "plan", lambda s, t: [s, 99])
    other = (source + 1) % watched.graph.n_states
    assert watched.choose(other) == 99 and watched._choice == "route"
    monkeypatch.setattr(watched.graph, "plan", lambda s, t: None)
    watched.choose(other)
    assert watched._choice == "walk" and watched._row["no_path"] == 1


def test_a_choice_after_the_first_reward_is_not_the_planners():
    watched, source = _planning_agent()
    watched.choose(source, earned=3.0)  # the episode has earned: the planner stands aside
    assert watched._choice == "walk"
    watched.credit(source, source, reward=1.0, earned=3.0)
    assert watched._row["first_reward"] is None and watched._row["at_source"] == 0


def test_the_declared_probe_repeats_figure7e_hard_from_its_arm_and_with_the_first_reward_credited():
    from eval.experiments import PLANNER_VARIANTS, get

    args = probe.make_parser().parse_args(["--out", "unused", *get("planner_route").args])
    assert (args.experiment, args.seeds, args.variants) == ("figure7e_hard", "3,9", PLANNER_VARIANTS)
    assert probe.probe_cli.parse_variants(PLANNER_VARIANTS) == {"as_run": (),
                                                                "first": ("dsaa.walk.reward_credit=first",)}
    spec, env = probe.probe_cli.arm_run("dsaa", (), 3, args.experiment)
    assert env.unwrapped.task_line == 11  # the authors' hard line
    assert spec["budget"]["stop_threshold"] == 0.7 and spec["seed"] == 3

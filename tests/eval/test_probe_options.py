"""eval.probe_options: DSAA's runs repeated through an agent that measures its options' reach."""

import pytest
import torch
from conftest import rewarded_arm_env, small_arm_dsaa_config

from agents.dsaa.reward_agent import DSAARewardAgent
from eval import probe_cli
from eval import probe_options as probe


def test_watching_changes_nothing_the_run_computes():
    env = rewarded_arm_env()
    watched = probe.WatchedDSAA(env.observation_space, int(env.action_space.n), 3, small_arm_dsaa_config(), starts=4)
    records = watched.solve(env, 4, None, seed=3)
    plain = DSAARewardAgent(env.observation_space, int(env.action_space.n), 3, small_arm_dsaa_config())
    expected = plain.solve(rewarded_arm_env(), 4, None, seed=3)
    assert [vars(r) for r in records] == [vars(r) for r in expected]
    for name, tensor in plain.options.net.state_dict().items():
        assert torch.equal(tensor, watched.options.net.state_dict()[name]), name


def test_one_row_after_the_retraining_and_after_each_episode_with_options():
    env = rewarded_arm_env()
    watched = probe.WatchedDSAA(env.observation_space, int(env.action_space.n), 0, small_arm_dsaa_config(), starts=5)
    records = watched.solve(env, 4, None, seed=0)
    rows = watched.rows
    assert [(r["after"], r["episode"]) for r in rows] == [("retraining", 2), ("episode", 2), ("episode", 3)]
    assert rows[0]["episode_return"] is None and rows[0]["options_run"] is None
    assert [r["episode_return"] for r in rows[1:]] == [records[2].episode_return, records[3].episode_return]
    assert [r["options_run"] for r in rows[1:]] == [records[2].options_run, records[3].options_run]
    assert all(0 <= r["reached"] <= r["starts"] <= 5 for r in rows)


def test_a_measurement_repeats_and_leaves_the_options_random_stream_as_it_was():
    env = rewarded_arm_env()
    watched = probe.WatchedDSAA(env.observation_space, int(env.action_space.n), 0, small_arm_dsaa_config(), starts=6)
    watched.solve(env, 3, None, seed=0)
    before = watched.options.generator.get_state()
    assert watched.reach() == watched.reach()  # the same starting points, the same network
    assert torch.equal(before, watched.options.generator.get_state())


def test_an_option_that_never_leaves_its_state_reaches_nothing(monkeypatch):
    env = rewarded_arm_env()
    watched = probe.WatchedDSAA(env.observation_space, int(env.action_space.n), 0, small_arm_dsaa_config(), starts=6)
    watched.solve(env, 3, None, seed=0)
    monkeypatch.setattr(watched, "assign", lambda obs: 0)  # every observation in abstract state 0
    monkeypatch.setattr(watched.graph, "neighbours", lambda s: [1])
    assert watched.reach() == {"starts": 6, "reached": 0}


def test_bad_arguments_are_refused_with_the_bad_value(capsys):
    for argv, message in ((["--seeds", "a"], "--seeds"), (["--episodes", "0"], "--episodes must be"),
                          (["--starts", "-1"], "--starts must be"),
                          (["--variants", "x:dsaa.options.no_such_field=1"], "no_such_field")):
        with pytest.raises(SystemExit):
            probe.main([*argv, "--out", "unused"])
        assert message in capsys.readouterr().err


def test_the_declared_variants_are_the_arm_as_run_and_its_options_task_reward_x1():
    from agents import registry
    from eval import overrides
    from eval.experiments import OPTION_VARIANTS, get

    variants = probe_cli.parse_variants(OPTION_VARIANTS)
    assert variants == {"x400": (), "x1": ("dsaa.options.task_reward_scale=1",)}
    assert get("option_reach").args[-1] == OPTION_VARIANTS
    default = registry.default_config("dsaa", probe.TASK)
    assert default.options.task_reward_scale == 400  # "x400" names the arm's default
    changed = overrides.apply(default, overrides.parse(variants["x1"][0], ("dsaa",)))
    assert changed.options.task_reward_scale == 1


def test_a_row_counts_an_episode_with_any_reward_as_a_success():
    env = rewarded_arm_env()
    watched = probe.WatchedDSAA(env.observation_space, int(env.action_space.n), 0, small_arm_dsaa_config(), starts=2)
    records = watched.solve(env, 6, None, seed=0)
    episodes = [r for r in watched.rows if r["after"] == "episode"]
    assert [r["success"] for r in episodes] == [r.success for r in records[2:]]
    assert any(r["success"] and r["episode_return"] > 0 for r in episodes)

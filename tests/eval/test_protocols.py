"""The arms' protocols (eval.presets, eval.runner): budgets, the stopping rule and its cap, the metrics a
reward run records, and the video of a run that a rule may end early."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import suite
from agents.base import EpisodeRecord, Method
from eval import runner
from eval.presets import AUTHORS_STOP, QUICK_EPISODES, Budget, budget
from eval.video import LastEpisodeRecorder


@pytest.mark.parametrize("task", ["arm2d_easy", "arm2d_hard_code", "arm10_easy"])
def test_every_method_gets_the_same_online_budget_on_the_arms(task):
    """No reward-free data: every step of a run is online, with the reward; the paper protocol adds the
    authors' stopping rule, with the fair protocol's 200 episodes as its cap."""
    fair, paper, quick = budget(task, "paper", "fair"), budget(task, "paper", "paper"), budget(task, "quick", "fair")
    assert (fair.reward_free_steps, fair.n_episodes, fair.episode_steps, fair.stop_threshold) == (0, 200, 5000, None)
    assert fair.online_steps == 1_000_000 and fair.n_seeds == 10
    assert (paper.n_episodes, paper.stop_threshold) == (200, AUTHORS_STOP) and AUTHORS_STOP == 0.7
    assert (quick.reward_free_steps, quick.n_episodes, quick.stop_threshold) == (0, QUICK_EPISODES, None)


# The Budget fields FourRooms' stored runs were hashed with. A field added since must be left out of the hash
# at its default (metadata omit_at_default), or every stored run would stop resuming.
STORED_BUDGET_FIELDS = ("reward_free_steps", "n_seeds", "n_tasks", "n_episodes", "episode_steps", "training_scale",
                        "exploration_iterations")


def test_a_budget_at_its_added_fields_defaults_hashes_as_before(tmp_path):
    """Fields added after runs were stored (stop_threshold while None, online_update_scale while 1, and any
    later one) are left out of the hash: FourRooms' stored runs still resume."""
    spec, = runner.make_specs("fourrooms_grid", ["random"], [0], "fair", "paper", budget("fourrooms_grid", "paper",
                              "fair"), str(tmp_path), False)
    added = [f.name for f in dataclasses.fields(Budget) if f.name not in STORED_BUDGET_FIELDS]
    assert {"stop_threshold", "online_update_scale"} <= set(added) and all(k in spec["budget"] for k in added)
    assert spec["config_hash"] == runner.config_hash(
        {"budget": {k: spec["budget"][k] for k in STORED_BUDGET_FIELDS}, "config": spec["config"],
         "tasks": spec["tasks"]})


def _records(returns):
    steps = np.cumsum([100] * len(returns))
    return [EpisodeRecord(r > 0, float(r), 100, env_steps=int(s)) for r, s in zip(returns, steps)]


def test_a_reward_runs_metrics_count_any_reward_and_censor_the_threshold():
    plan = budget("arm2d_easy_code", "paper", "paper")
    met = runner.reward_metrics(_records([0] * 3 + [5] * 9), plan)
    assert met["success"] == [False] * 3 + [True] * 9 and met["episodes_to_threshold"] == 11 and met["threshold_met"]
    assert met["final_success_rate"] == 0.9 and met["online_steps"] == 1200 and met["stopped"]
    never = runner.reward_metrics(_records([0, 2, 0, 0]), budget("arm2d_easy", "paper", "fair"))
    assert (never["episodes_to_threshold"], never["threshold_met"], never["stopped"]) == (5, False, False)
    assert never["final_success_rate"] == 0.25 and never["steps_to_first_success"] == 200


class _Counting(Method):
    """Succeeds from its fourth episode on; counts the episodes it was allowed to run."""

    name = "counting"

    def pretrain(self, dataset):
        return {}

    def solve(self, env, n_episodes, reset_options, seed, stop=None):
        records = []
        for index in range(n_episodes):
            records.append(EpisodeRecord(index >= 3, 1.0 if index >= 3 else 0.0, 10, env_steps=10 * (index + 1)))
            if stop is not None and stop(records):
                break
        return records


def test_the_paper_protocol_stops_a_run_at_the_authors_rule_and_caps_it():
    method = _Counting(None, 4, 0)
    stopped = runner.solve_reward_task(method, "counting", None, budget("arm2d_easy_code", "paper", "paper"), 0)
    assert len(stopped) == 11  # the first count above 10 episodes whose last 10 succeed more than 70%
    assert len(runner.solve_reward_task(method, "counting", None, budget("arm2d_easy", "paper", "fair"), 0)) == 200

    class NoStop(_Counting):
        def solve(self, env, n_episodes, reset_options, seed):
            return super().solve(env, n_episodes, reset_options, seed)

    with pytest.raises(ValueError, match="method 'mine': its solve\\(\\) takes no `stop`"):
        runner.solve_reward_task(NoStop(None, 4, 0), "mine", None, budget("arm2d_easy", "paper", "paper"), 0)


def test_the_video_of_a_run_that_may_stop_early_is_the_start_of_its_last_episode():
    env = LastEpisodeRecorder(suite.make("fourrooms_grid", render_mode="rgb_array", max_episode_steps=20), None, 5,
                              label="random, seed 0")
    for episode in range(3):
        env.reset(seed=episode)
        for _ in range(8 + episode):
            env.step(0)
    assert env.episode == 2 and len(env.frames) == 5  # the last episode's first frames only
    band = env.frames[-1][:12]  # the overlay: white text on a black band along the top
    assert band.max() > 200 and np.mean(band == 0) > 0.5 and env.frames[-1].shape == env.env.render().shape
    with pytest.raises(ValueError, match="max_frames must be a positive integer or None, got 0"):
        LastEpisodeRecorder(env.env, None, 0)

"""eval.probe_one_action: what one action, held with the authors' 30% forced random actions, reaches."""

import json

import numpy as np
import pytest

import suite
from eval import probe_one_action as probe


class _Counting:
    """A stand-in arm env whose reward is 1 on every step with action 4 after the 3rd: only a policy that
    holds action 4 often enough earns it."""

    action_space = suite.make("arm2d_easy_code").action_space

    def reset(self, seed=None):
        self.steps, self.fours = 0, 0
        return np.zeros(5, np.float32), {}

    def step(self, action):
        self.steps += 1
        self.fours += action == 4
        return np.zeros(5, np.float32), float(self.fours > 3), False, self.steps >= 10, {}


def test_the_held_action_earns_where_uniform_rarely_does_and_the_counts_repeat_from_the_seed():
    env = _Counting()
    held = probe.run_policy(env, 4, episodes=5, seed=0)
    assert held == probe.run_policy(env, 4, episodes=5, seed=0)  # seeded: the same counts again
    assert held["policy"] == "action 4" and held["successes"] == 5 and 4 <= held["median_first_reward_step"] <= 10
    never = probe.run_policy(env, 0, episodes=5, seed=0)
    assert never["successes"] <= 1 and never["policy"] == "action 0"  # 4 only among the forced 30%, 1/6 each
    assert probe.run_policy(env, None, episodes=5, seed=0)["policy"] == "uniform"


def test_the_probe_writes_one_row_per_task_and_policy(tmp_path):
    probe.main(["--tasks", "arm2d_easy_code", "--episodes", "1", "--out", str(tmp_path)])
    rows = json.loads((tmp_path / "one_action.json").read_text())
    assert [r["policy"] for r in rows] == ["uniform"] + [f"action {a}" for a in range(6)]
    assert all(r["task"] == "arm2d_easy_code" and r["episodes"] == 1 for r in rows)


@pytest.mark.parametrize("argv, message", [
    (["--tasks", "fourrooms_grid"], "--tasks: fourrooms_grid; valid: arm2d_easy"),
    (["--episodes", "0"], "--episodes must be a positive integer, got 0"),
])
def test_bad_arguments_are_clear_errors(argv, message, tmp_path, capsys):
    with pytest.raises(SystemExit):
        probe.main([*argv, "--out", str(tmp_path)])
    assert message in capsys.readouterr().err

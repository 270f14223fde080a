"""eval.probe_soft_q: soft Q's runs repeated through a learner that writes down what it held."""

import math

import gymnasium
import numpy as np
import pytest
import torch

from agents.baselines.flat_soft_q import SoftQAgent, SoftQAgentConfig
from agents.common.soft_q_learner import SoftQConfig
from eval import probe_cli
from eval import probe_soft_q as probe

SMALL = SoftQAgentConfig(learner=SoftQConfig(hidden=(16,), batch_size=8, buffer_size=25, learning_starts=8,
                                             gamma=0.9), updates_per_step=0.5)


class _Held(gymnasium.Env):
    """Reward 1 on every step once action 4 was taken 3 times in the episode; 10 steps an episode."""

    observation_space = gymnasium.spaces.Box(-1, 1, (5,), np.float32)
    action_space = gymnasium.spaces.Discrete(6)

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        self.steps, self.fours = 0, 0
        return self._obs(), {"success": False}

    def step(self, action):
        self.steps += 1
        self.fours += action == 4
        reward = float(self.fours >= 3)
        return self._obs(), reward, False, self.steps >= 10, {"success": reward > 0}

    def _obs(self):
        return np.full(5, self.steps / 10, np.float32)


def test_watching_changes_nothing_the_run_computes():
    records, watched = probe.watch(_Held(), SMALL, seed=3, episodes=6)
    plain = SoftQAgent(_Held.observation_space, 6, 3, SMALL)
    expected = plain.solve(_Held(), 6, None, seed=3)
    assert [vars(r) for r in records] == [vars(r) for r in expected]
    for name, tensor in plain.learner.q.state_dict().items():
        assert torch.equal(tensor, watched.learner.q.state_dict()[name]), name


def test_one_row_per_episode_with_the_replay_and_the_policy_as_they_were():
    records, watched = probe.watch(_Held(), SMALL, seed=0, episodes=4)
    rows = watched.rows
    assert len(rows) == 4
    assert [r["replay_size"] for r in rows] == [10, 20, 25, 25]  # the buffer holds 25
    # the replay's rewarded share at the first episode's end is that episode's rewarded steps over 10
    assert rows[0]["replay_rewarded"] == pytest.approx(records[0].episode_return / 10)
    # the output layer starts at zero: at the first observation Q = 0, so V = alpha log 6 and the policy uniform
    assert rows[0]["start_value"] == pytest.approx(SMALL.learner.alpha * math.log(6), rel=1e-6)
    assert rows[0]["start_entropy"] == pytest.approx(math.log(6), rel=1e-6)
    assert all(0 <= r["mean_entropy"] <= math.log(6) + 1e-6 for r in rows)
    assert rows[0]["td_loss"] is not None  # 0.5 updates a step from the 8th transition on


def test_changes_keeps_each_seeds_first_row_and_every_switch_of_success():
    rows = [{"seed": s, "episode": e, "success": ok} for s, e, ok in
            [(0, 0, False), (0, 1, False), (0, 2, True), (0, 3, True), (0, 4, False), (1, 0, False), (1, 1, True)]]
    assert [(r["seed"], r["episode"]) for r in probe.changes(rows)] == [(0, 0), (0, 2), (0, 4), (1, 0), (1, 1)]


def test_the_value_bound_is_the_discounted_sum_of_the_largest_reward_and_entropy_bonus():
    config = SoftQAgentConfig(learner=SoftQConfig(gamma=0.999, alpha=0.1))
    assert probe.value_bound(config) == pytest.approx((1 + 0.1 * math.log(6)) * 1000)
    # a policy earning 1 a step with the uniform policy's entropy forever has exactly that value
    steps = 200_000
    assert sum(0.999 ** t * (1 + 0.1 * math.log(6)) for t in range(steps)) == pytest.approx(probe.value_bound(config))


def test_variants_are_named_override_lists():
    assert probe_cli.parse_variants("as_run;gamma_0.99:soft_q.learner.gamma=0.99+soft_q.learner.lr=0.01") == {
        "as_run": (), "gamma_0.99": ("soft_q.learner.gamma=0.99", "soft_q.learner.lr=0.01")}
    for bad in ("", "a;a", "x y:soft_q.learner.gamma=0.9"):
        with pytest.raises(ValueError, match="--variants"):
            probe_cli.parse_variants(bad)


@pytest.mark.parametrize("argv, message", [
    (["--seeds", "a"], "--seeds: comma-separated non-negative integers, got 'a'"),
    (["--seeds", "-1"], "--seeds: comma-separated non-negative integers, got '-1'"),
    (["--episodes", "0"], "--episodes must be a positive integer, got 0"),
    (["--variants", "v:soft_q.learner.gama=2"], "SoftQConfig has no field 'gama'; its fields: gamma"),
])
def test_bad_arguments_are_clear_errors(argv, message, tmp_path, capsys):
    with pytest.raises(SystemExit):
        probe.main([*argv, "--out", str(tmp_path)])
    assert message in capsys.readouterr().err

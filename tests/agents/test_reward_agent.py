"""DSAA's reward agent as the authors' Figure 7e loop runs it: online iterations, the task reward in the
options, the planner to the most rewarded abstract action, the self-loop by the option network; and the
pieces of the arms' protocols every method shares (success as any reward, the stopping rule, the authors'
soft Q schedule). Each defect named in issue 44 has a test here that failed before its fix."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import torch
from gymnasium import spaces

from conftest import small_arm_dsaa_config

import suite
from agents.base import EpisodeRecord, run_episodes
from agents.baselines.flat_soft_q import SoftQAgent, authors_config
from agents.common.smdp import OptionRun
from agents.common.soft_q_learner import SoftQConfig, SoftQLearner
from agents.dsaa.abstract_options import OptionConfig, option_loss
from agents.dsaa.abstraction import AbstractionConfig, train_abstraction
from agents.dsaa.agent import DSAAConfig, WalkConfig
from agents.dsaa.graph import AbstractGraph
from agents.dsaa.reward_agent import DSAARewardAgent
from eval.metrics import episodes_to_threshold, threshold_met


def test_the_arms_default_to_the_authors_loop_and_fourrooms_keeps_its_config():
    arm, maze = DSAAConfig.for_task("arm2d_hard"), DSAAConfig.for_task("fourrooms_grid")
    assert (arm.walk.iteration_steps, arm.walk.replay_steps, arm.walk.plan_to_reward, arm.walk.self_loop) == \
        (100_000, 100_000, True, "option")
    assert (arm.options.task_reward_scale, arm.options.self_loop_penalty) == (400.0, 5.0)
    assert (maze.walk.iteration_steps, maze.walk.self_loop, maze.options.self_loop_penalty) == (0, "random", None)
    with pytest.raises(ValueError, match="self_loop 'option' .* options.self_loop_penalty"):
        DSAAConfig(walk=WalkConfig(self_loop="option"))
    with pytest.raises(ValueError, match="WalkConfig.self_loop must be one of random, option, got 'learned'"):
        WalkConfig(self_loop="learned")


def test_the_first_iteration_is_uniform_and_the_options_replay_keeps_its_task_reward():
    """Before the fix, the options' replay held reward 0 for every pretraining transition, the ball below
    the line or not. Now a run without reward-free data starts with uniform random actions, and after the
    first iteration the options train on each transition's own task reward."""
    line = 13.05  # just above the ball's start (y = 13): every step is rewarded until a push moves it up
    env = suite.make("arm2d_easy", line=line, max_episode_steps=200, terminate_on_success=False)
    agent = DSAARewardAgent(env.observation_space, int(env.action_space.n), seed=0, config=small_arm_dsaa_config(400))
    records = agent.solve(env, 3, None, seed=0)
    assert [r.options_run for r in records[:2]] == [0, 0]  # iteration 1: primitives only
    assert len(agent.history) == 1 and agent.history[0]["online_steps"] == 400 and records[2].length == 200
    agent.solve(env, 1, None, seed=1)  # steps 600-800: the second retraining is due after the run's last episode
    assert len(agent.history) == 1 and agent.online_steps == 800  # and is not made: no episode follows
    stored = agent.options.buffer.contents()
    np.testing.assert_array_equal(stored["reward"][:400], (stored["next_obs"][:400, -1] < line).astype(np.float32))
    assert stored["reward"].sum() > 0
    assert agent.options.config.rewarded and agent.options.updates >= agent.config.options.n_updates


def _retrained_twice(**walk):
    """(agent, its first retraining's abstraction, that abstraction's weights then): a small arm DSAA with
    these `walk` settings, run through two retrainings."""
    env = suite.make("arm2d_easy", max_episode_steps=200, terminate_on_success=False)
    config = small_arm_dsaa_config(200)
    config = replace(config, walk=replace(config.walk, **walk))
    agent = DSAARewardAgent(env.observation_space, int(env.action_space.n), seed=0, config=config)
    agent.solve(env, 2, None, seed=0)
    first = agent.abstraction
    first_weights = [p.detach().clone() for p in first.parameters()]
    agent.solve(env, 1, None, seed=1)  # the second retraining
    assert len(agent.history) == 2
    return agent, first, first_weights


@pytest.mark.parametrize("keep", [False, True])
def test_a_retraining_goes_on_from_the_last_abstraction_only_when_asked(keep):
    """The authors' loop trains one phi and psi through every iteration (experiments/dsaa.py); the paper's
    Algorithm 1 initializes them each call. `walk.keep_abstraction` picks the first: the same model, its
    Adam state counting every iteration's updates; else each retraining builds a new one."""
    agent, first, first_weights = _retrained_twice(keep_abstraction=keep)
    assert (agent.abstraction is first) == keep
    n_updates = agent.config.abstraction.n_updates
    adam_steps = {int(state["step"]) for state in agent._abstraction_training.optimizer.state.values()}
    assert adam_steps == {2 * n_updates if keep else n_updates}
    if keep:  # trained on: its weights moved from the first retraining's
        assert any(not torch.equal(a, b) for a, b in zip(first_weights, first.parameters()))


def test_without_retraining_the_abstraction_stays_the_first_one_and_the_rest_is_retrained_on_it():
    """`walk.retrain_abstraction=False`: the abstraction of the first retraining (on the uniform random
    iteration) stays, weights and all; the options' data is relabelled by it."""
    agent, first, first_weights = _retrained_twice(retrain_abstraction=False)
    assert agent.abstraction is first
    assert all(torch.equal(a, b) for a, b in zip(first_weights, first.parameters()))
    data, relabelled = agent.replay.contents(), agent.options.buffer.contents()
    np.testing.assert_array_equal(relabelled["obs"], data["obs"])  # the options' data: the latest, as before
    np.testing.assert_array_equal(relabelled["state"], first.assign(data["obs"]))


def test_resuming_an_abstraction_needs_the_config_it_was_made_with():
    obs = np.random.default_rng(0).uniform(-1, 1, (16, 3)).astype(np.float32)
    space = spaces.Box(-1, 1, (3,), np.float32)
    config = AbstractionConfig(n_states=2, batch_size=4, n_updates=3)
    first = train_abstraction(obs, obs, np.zeros(16), space, config, seed=0)
    again = train_abstraction(obs, obs, np.zeros(16), space, config, seed=1, resume=first)
    assert again.model is first.model and again.optimizer is first.optimizer
    with pytest.raises(ValueError, match="resume: the model to go on training was made with"):
        train_abstraction(obs, obs, np.zeros(16), space, replace(config, n_states=3), seed=1, resume=first)


def test_the_huber_option_loss_is_the_authors_smooth_l1_and_bounds_a_far_targets_gradient():
    """The authors' options learn by smooth_l1_loss (update_models.py); with the task reward x 400 a target lies
    thousands away, where the squared loss's gradient is thousands times the Huber's."""
    config = OptionConfig(soft_q=SoftQConfig(gamma=0.5), success_reward=200.0, rewarded=True, task_reward_scale=400.0)
    huber = replace(config, loss="huber")
    args = (torch.zeros(1, 3), torch.tensor([0]), torch.tensor([1]), torch.tensor([1.0]), torch.tensor([False]))
    gradients = {}
    for name, c in (("squared", config), ("huber", huber)):
        q_taken = torch.zeros(1, 3, requires_grad=True)
        loss = option_loss(q_taken, *args, c)
        loss.backward()
        gradients[name] = q_taken.grad.abs().max().item()
        if name == "huber":  # heads 1 (target 600) and 2 (target 400): |error| - 0.5 each, averaged
            assert loss.item() == pytest.approx(((600 - 0.5) + (400 - 0.5)) / 2)
    assert gradients["huber"] == pytest.approx(0.5) and gradients["squared"] == pytest.approx(600.0)
    near = torch.tensor([[0.0, 599.5, 399.8]])  # within 1 of the targets: half the squared error
    assert option_loss(near, *args, huber).item() == pytest.approx((0.5**2 / 2 + 0.2**2 / 2) / 2, rel=1e-4)
    with pytest.raises(ValueError, match="loss"):
        OptionConfig(loss="l1")


def test_the_task_reward_outweighs_reaching_a_target_in_every_head():
    """The authors add 2 x 200 per rewarded step to every head; the project's +1 could not steer an option."""
    config = OptionConfig(soft_q=SoftQConfig(gamma=0.5), success_reward=200.0, rewarded=True, task_reward_scale=400.0)
    q_taken = torch.zeros(1, 3, requires_grad=True)
    loss = option_loss(q_taken, torch.zeros(1, 3), torch.tensor([0]), torch.tensor([1]), torch.tensor([1.0]),
                       torch.tensor([False]), config)
    # heads 1 and 2 (head 0 is the source, left out): entering 1 earns 200 + 400, head 2 only the 400
    assert loss.item() == pytest.approx((600**2 + 400**2) / 2)


def test_the_self_loop_head_learns_to_stay_when_it_has_a_penalty():
    config = OptionConfig(soft_q=SoftQConfig(gamma=0.5), success_reward=200.0, self_loop_penalty=5.0)
    stay = option_loss(torch.zeros(1, 2), torch.zeros(1, 2), torch.tensor([0]), torch.tensor([0]),
                       torch.tensor([0.0]), torch.tensor([False]), config)
    leave = option_loss(torch.zeros(1, 2), torch.zeros(1, 2), torch.tensor([0]), torch.tensor([1]),
                        torch.tensor([0.0]), torch.tensor([False]), config)
    assert stay.item() == pytest.approx(0.0)  # own head: staying is worth 0 (+ gamma * 0); head 1: 0 too
    assert leave.item() == pytest.approx((5**2 + 200**2) / 2)  # own head: -5 on leaving; head 1: entered, 200


def _agent_on_a_star_graph(**walk) -> DSAARewardAgent:
    """A reward agent whose graph is state 0 with neighbours 1, 2, 3 (no training needed)."""
    config = DSAAConfig(abstraction=AbstractionConfig(n_states=4), walk=WalkConfig(plan_to_reward=True, **walk))
    agent = DSAARewardAgent(spaces.Box(-1, 1, (2,)), 4, 0, config)
    states, next_states = np.array([0, 0, 0, 1, 2, 3] * 10), np.array([1, 2, 3, 0, 0, 0] * 10)
    agent.graph = AbstractGraph.from_transitions(states, next_states, 4)
    return agent


def test_the_planner_heads_for_the_most_rewarded_abstract_action_until_the_episode_earns():
    """Before the fix nothing routed the agent back to where the reward was (the authors'
    `rewarding_options`): the SMDP table alone matched the lazy walk."""
    agent = _agent_on_a_star_graph(epsilon=0.0)
    agent.rewarding[2, 0] = 7.0  # "from 2, go to 0" collected the most reward
    agent.rewarding[3, 3] = 1.0
    assert agent.choose(1) == 0  # the path 1 -> 0 -> 2 starts with 0
    assert agent.choose(0) == 2
    assert agent.choose(2) == 0  # at the pair's source: its abstract action
    agent.q[2, 2] = 1.0  # once the episode has earned, the SMDP values choose again
    assert agent.choose(2, earned=3.0) == 2
    off = _agent_on_a_star_graph(epsilon=0.0)
    off.config = replace(off.config, walk=replace(off.config.walk, plan_to_reward=False))
    off.rewarding[2, 0], off.q[2, 2] = 7.0, 1.0
    assert off.choose(2) == 2


@pytest.mark.parametrize("credit", ["all", "first"])
def test_the_planner_counts_the_reward_after_an_episodes_first_only_when_asked(credit):
    """The authors' planner sums every reward an abstract action collected, also once the episode has earned
    (the ball already below the line): its most rewarded pair may then be one that ran afterwards, not the one
    that earned the first reward. `reward_credit="first"` counts only the latter."""
    agent = _agent_on_a_star_graph(epsilon=0.0)
    agent.config = replace(agent.config, walk=replace(agent.config.walk, reward_credit=credit))
    agent.credit(1, 0, 0.0, earned=0.0)  # no reward yet
    agent.credit(0, 2, 3.0, earned=0.0)  # the episode's first reward: the push
    agent.credit(2, 2, 90.0, earned=3.0)  # staying inside 2 with the ball below the line
    expected = {"all": (3.0, 90.0, (2, 2)), "first": (3.0, 0.0, (0, 2))}[credit]
    assert (agent.rewarding[0, 2], agent.rewarding[2, 2]) == expected[:2]
    assert agent.choose(1) == 0 and agent.choose(expected[2][0]) == expected[2][1]
    with pytest.raises(ValueError, match="reward_credit must be one of all, first, got 'last'"):
        WalkConfig(reward_credit="last")


def test_the_self_loop_is_driven_by_the_option_network_in_the_authors_setting():
    """Before the fix the self-loop was uniform random for up to 100 steps; the authors use the option
    network's own head."""
    agent = _agent_on_a_star_graph()
    config = replace(agent.config, options=replace(agent.config.options, self_loop_penalty=5.0),
                     walk=replace(agent.config.walk, self_loop="option", explore_steps=3))
    agent.config = config
    calls = []

    class Heads:
        def act(self, obs, state, target):
            calls.append((state, target))
            return 1

    agent.options = Heads()
    agent.assign = lambda obs: 2  # never leaves abstract state 2
    env = suite.make("arm2d_easy", max_episode_steps=50)
    obs, info = env.reset(seed=0)
    run = agent.run_abstract_action(env, obs, info, 2, 2)
    assert run.steps == 3 and calls == [(2, 2)] * 3 and [t[1] for t in run.transitions] == [1, 1, 1]


def test_online_option_updates_count_short_abstract_actions():
    """0.1 updates per step is one update per 10 steps however the steps fall into abstract actions
    (before the fix a run of 1-4 steps rounded to no update at all)."""
    agent = _agent_on_a_star_graph()
    updates = []
    agent.abstraction = type("Abs", (), {"assign": staticmethod(lambda obs: np.zeros(len(obs), np.int64))})()
    agent.options = type("Opts", (), {"add": lambda *a: None, "update": lambda self: updates.append(1)})()
    run = OptionRun(obs=None, info={}, steps=3,
                    transitions=[(np.zeros(2, np.float32), 0, 0.0, np.zeros(2, np.float32), False)] * 3)
    for _ in range(10):
        agent._learn(run)
    assert len(updates) == 3


def test_an_episode_that_earned_reward_is_a_success_and_the_stopping_rule_ends_a_run():
    """Before the fix success was read at an episode's last step: a ball pushed below the line and back
    above it earned reward in a failed episode. The authors count any reward."""
    returns = iter([0.0, 3.0, 5.0, 5.0])
    env = suite.make("fourrooms_grid")
    records = run_episodes(env, 4, None, 0, lambda obs, info: EpisodeRecord(False, next(returns), 1),
                           stop=lambda records: sum(r.success for r in records) == 2)
    assert [r.success for r in records] == [False, True, True]  # stopped after the second success
    assert not threshold_met([True] * 10) and threshold_met([False] + [True] * 10)  # more than 10 episodes
    assert not threshold_met([False] * 4 + [True] * 7 + [False] * 3)  # 7 of the last 10: not above 0.7
    for successes in ([False] * 3 + [True] * 9, [True, False] * 20, [False] * 5 + [True] * 11):
        stopped = next((n for n in range(1, len(successes) + 1) if threshold_met(successes[:n])), None)
        episodes, met = episodes_to_threshold(successes)
        assert (episodes if met else None) == stopped  # the rule that stops a run is the metric's


def test_soft_q_as_the_authors_ran_it_updates_once_per_episode(monkeypatch):
    updates = []
    real = SoftQLearner.update
    monkeypatch.setattr(SoftQLearner, "update", lambda self: updates.append(len(self.buffer)) or real(self))
    config = authors_config("arm2d_hard_code")
    config = replace(config, learner=replace(config.learner, batch_size=16, learning_starts=250))
    env = suite.make("arm2d_hard_code", max_episode_steps=200, terminate_on_success=False)
    agent = SoftQAgent(env.observation_space, int(env.action_space.n), 0, config)
    records = agent.solve(env, 3, None, seed=0)
    assert [r.length for r in records] == [200] * 3 and updates == [400, 600]  # after episodes 2 and 3 only
    assert (authors_config("x").learner.lr, authors_config("x").learner.alpha, authors_config("x").reward_scale,
            authors_config("x").random_action_prob) == (0.01, 0.01, 100.0, 0.3)


@pytest.mark.parametrize("task", ["arm2d_easy_code", "arm2d_hard_code", "arm2d_easy", "arm2d_hard", "arm10_easy",
                                  "arm10_hard"])
def test_the_arms_flat_learner_discounts_less_than_the_appendix_whose_095_cannot_credit_the_reward(task):
    """Soft Q's gamma 0.95 weighs a reward at the scripted sweep's distance from the reset (668 steps or more)
    by 1e-15: no flat learner credits that. The arms' discount is longer (which one: the soft Q probe's,
    tests/eval/test_report.py)."""
    from agents.registry import default_config
    from suite.scripted import scripted_policy

    env = suite.make(task)
    obs, info = env.reset(seed=0)
    policy = scripted_policy(env)
    for steps in range(1, 5001):
        obs, reward, _, _, info = env.step(policy(obs, info))
        if reward > 0:
            break
    assert reward > 0 and steps >= 600  # the reward is far from the reset on every arm
    assert 0.95 ** steps < 1e-12 and default_config("soft_q", task).learner.gamma > 0.95
    assert default_config("dsaa", task).options.soft_q.gamma == 0.95  # DSAA's options keep the authors' value


def test_the_authors_graph_has_every_transition_seen_and_grows_while_acting():
    """`graph_edges="observed"` (the authors' experiments/dsaa.py): a transition seen once is an edge, and a
    crossing made while acting becomes one at once; the default prunes rare ones and adds none."""
    once = AbstractGraph.from_transitions(np.array([0, 0, 0, 1]), np.array([1, 1, 1, 2]), 3, min_count=1,
                                          min_fraction=0.0)
    assert once.edges() == [(0, 1), (1, 2)] and AbstractGraph.from_transitions(
        np.array([0, 0, 0, 1]), np.array([1, 1, 1, 2]), 3).edges() == [(0, 1)]
    once.add(2, 0)
    once.add(0, 1)  # an edge stays as it is
    assert once.edges() == [(0, 1), (1, 2), (2, 0)] and once.graph.edges[0, 1]["count"] == 3
    with pytest.raises(ValueError, match="abstract state 3 out of range: the graph has states 0-2"):
        once.add(0, 3)
    with pytest.raises(ValueError, match="graph_edges must be one of pruned, observed, got 'all'"):
        WalkConfig(graph_edges="all")
    env = suite.make("arm2d_easy", line=13.05, max_episode_steps=200, terminate_on_success=False)
    for edges in ("pruned", "observed"):
        config = small_arm_dsaa_config()
        config = replace(config, walk=replace(config.walk, graph_edges=edges))
        agent = DSAARewardAgent(env.observation_space, int(env.action_space.n), seed=0, config=config)
        agent.solve(env, 2, None, seed=0)
        agent.retrain()
        retrained = set(agent.graph.edges())
        agent.solve(env, 2, None, seed=1)
        stored = agent.options.buffer.contents()  # the retraining's data, then the transitions acted since
        crossings = {(int(s), int(t)) for s, t in zip(stored["state"], stored["next_state"]) if s != t}
        if edges == "observed":
            assert crossings <= set(agent.graph.edges()) and crossings - retrained  # some added while acting
        else:
            assert set(agent.graph.edges()) == retrained and crossings - retrained  # rare ones left out

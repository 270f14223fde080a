"""The math of DSAA's pieces, on cases small enough to check by hand."""

import json
import math
from dataclasses import replace

import numpy as np
import pytest
import torch

from agents.dsaa.abstraction import (AbstractionConfig, AbstractionModel, balance, gumbel_softmax, marginal_negentropy,
                                negative_entropy, per_sample_negentropy, sr_target, sr_td_loss)
from agents.dsaa.graph import AbstractGraph
from agents.common.networks import flush_denormals
from agents.dsaa.abstract_options import OptionConfig, option_loss
from agents.common.replay import ReplayBuffer
from agents.common.smdp import OptionRun
from agents.common.soft_q_learner import SoftQConfig, soft_policy, soft_value, td_target


def test_marginal_negentropy_of_uniform_and_of_collapsed_assignments():
    one_hot = torch.eye(4)  # four samples, each in its own state: the marginal is uniform
    assert marginal_negentropy(one_hot).item() == pytest.approx(-math.log(4))
    collapsed = torch.tensor([[1.0, 0, 0, 0]] * 4)
    assert marginal_negentropy(collapsed).item() == pytest.approx(0.0)


def test_marginal_and_per_sample_entropy_disagree_where_they_should():
    one_hot = torch.eye(4)
    assert per_sample_negentropy(one_hot).item() == pytest.approx(0.0)  # each sample is certain
    uniform = torch.full((4, 4), 0.25)
    assert per_sample_negentropy(uniform).item() == pytest.approx(-math.log(4))
    assert marginal_negentropy(uniform).item() == pytest.approx(-math.log(4))


def test_negative_entropy_has_a_finite_gradient_where_a_probability_is_exactly_zero():
    p = torch.tensor([0.5, 0.5, 0.0], requires_grad=True)
    value = negative_entropy(p)
    value.backward()
    assert value.item() == pytest.approx(-math.log(2))
    assert torch.isfinite(p.grad).all()  # torch.xlogy(p, p) alone gives NaN here
    assert p.grad[2].item() == 0.0 and p.grad[0].item() == pytest.approx(math.log(0.5) + 1)
    q = torch.tensor([0.7, 0.2, 0.1], requires_grad=True)  # no zero: exactly xlogy's value and gradient
    reference = q.detach().clone().requires_grad_(True)
    negative_entropy(q).backward()
    torch.sum(torch.xlogy(reference, reference)).backward()
    assert torch.equal(q.grad, reference.grad)


def test_assign_in_chunks_gives_the_labels_of_one_pass(monkeypatch):
    import agents.dsaa.abstraction as abstraction
    from gymnasium import spaces

    space = spaces.Box(0, 255, (6, 6, 3), np.uint8)
    model = AbstractionModel(space, AbstractionConfig(n_states=4))
    images = np.random.default_rng(0).integers(0, 256, (10, 6, 6, 3), dtype=np.uint8)
    whole = model.assign(images)
    monkeypatch.setattr(abstraction, "ASSIGN_ONE_PASS_VALUES", 6 * 6 * 3 * 4)  # more than 4 rows: chunks
    monkeypatch.setattr(abstraction, "ASSIGN_CHUNK", 3)
    chunked = model.assign(images)
    assert chunked.shape == (10,) and np.array_equal(chunked, whole)
    assert model.assign(images[0]) == whole[0]  # a single observation


def test_a_diverged_abstraction_is_an_error_not_one_abstract_state():
    from gymnasium import spaces

    from agents.dsaa.abstraction import train_abstraction

    obs = np.full((8, 2), np.nan, np.float32)
    space = spaces.Box(-1.0, 1.0, (2,), np.float32)
    with pytest.raises(FloatingPointError, match="the abstraction loss is nan at update 0 of 3"):
        train_abstraction(obs, obs, np.zeros(8), space, AbstractionConfig(n_states=2, batch_size=4, n_updates=3),
                          seed=0)


def test_sr_target_holds_no_gradient_and_stops_at_terminals():
    z = torch.tensor([[1.0, 0.0], [0.0, 1.0]], requires_grad=True)
    psi_next = torch.tensor([[2.0, 3.0], [4.0, 5.0]], requires_grad=True)
    target = sr_target(z, psi_next, 0.5, torch.tensor([False, True]))
    assert not target.requires_grad
    torch.testing.assert_close(target, torch.tensor([[2.0, 1.5], [0.0, 1.0]]))


def test_sr_td_loss_sums_components_and_averages_the_batch():
    psi = torch.tensor([[1.0, 2.0], [0.0, 0.0]])
    target = torch.tensor([[0.0, 0.0], [0.0, 3.0]])
    assert sr_td_loss(psi, target).item() == pytest.approx(((1 + 4) + 9) / 2)


def test_the_sr_of_a_fixed_abstraction_is_what_td_converges_to():
    # A two-state chain that stays with probability 0.9: psi = (I - gamma P)^-1 for one-hot z.
    gamma, p_stay = 0.9, 0.9
    P = np.array([[p_stay, 1 - p_stay], [1 - p_stay, p_stay]])
    exact = np.linalg.inv(np.eye(2) - gamma * P)
    psi = torch.zeros(2, 2)
    for _ in range(2000):  # expected TD updates, lr 0.1
        z = torch.eye(2)
        expected_next = torch.as_tensor(P, dtype=torch.float32) @ psi
        psi = psi + 0.1 * (sr_target(z, expected_next, gamma, torch.zeros(2)) - psi)
    np.testing.assert_allclose(psi.numpy(), exact, rtol=1e-3)


def test_gumbel_softmax_is_seeded_and_tempered():
    logits = torch.tensor([[2.0, 0.0, -1.0]]).repeat(4000, 1)
    a = gumbel_softmax(logits, 0.5, torch.Generator().manual_seed(3))
    b = gumbel_softmax(logits, 0.5, torch.Generator().manual_seed(3))
    torch.testing.assert_close(a, b)
    torch.testing.assert_close(a.sum(-1), torch.ones(4000))
    # argmax of a Gumbel sample is distributed as softmax(logits)
    freq = np.bincount(a.argmax(-1).numpy(), minlength=3) / 4000
    np.testing.assert_allclose(freq, torch.softmax(logits[0], 0).numpy(), atol=0.03)


def test_assign_is_the_argmax_of_phi():
    from gymnasium import spaces

    model = AbstractionModel(spaces.Box(-1, 1, (3,)), AbstractionConfig(n_states=5))
    x = np.random.default_rng(0).uniform(-1, 1, (50, 3)).astype(np.float32)
    np.testing.assert_array_equal(model.assign(x), model.phi(torch.as_tensor(x)).argmax(-1).numpy())
    assert model.assign(x[0]) == model.assign(x)[0]


def test_config_rejects_bad_values():
    with pytest.raises(ValueError, match=r"AbstractionConfig.entropy must be one of marginal, per_sample, got 'joint'"):
        AbstractionConfig(entropy="joint")
    with pytest.raises(ValueError, match=r"AbstractionConfig.gamma must be a discount in \[0, 1\), got 1.0"):
        AbstractionConfig(gamma=1.0)
    with pytest.raises(ValueError, match="AbstractionConfig.n_states must be an integer >= 2, got 1"):
        AbstractionConfig(n_states=1)
    with pytest.raises(ValueError, match="AbstractionConfig.beta must be a number >= 0, got -2.0"):
        AbstractionConfig(beta=-2.0)


def test_paper_presets():
    fourrooms = AbstractionConfig.for_task("fourrooms_grid")
    assert (fourrooms.n_states, fourrooms.tau, fourrooms.gamma, fourrooms.batch_size, fourrooms.n_updates,
            fourrooms.beta, fourrooms.lr) == (4, 0.75, 0.9, 1024, 5000, 10.0, 1e-3)
    arm = AbstractionConfig.for_task("arm2d_hard")
    assert (arm.n_states, arm.tau, arm.gamma, arm.batch_size, arm.n_updates, arm.beta) == \
        (8, 0.5, 0.95, 512, 20000, 25.0)


def test_balance():
    assert balance(np.array([0, 1, 2, 3]), 4) == pytest.approx(1.0)
    assert balance(np.array([2, 2, 2]), 4) == pytest.approx(0.0)
    assert str(balance(np.array([2, 2, 2]), 4)) == "0.0"  # not "-0.0" in the exported tables


def test_soft_value_is_alpha_logsumexp():
    q = torch.tensor([[1.0, 2.0, 3.0]])
    for alpha in (0.1, 1.0, 5.0):
        expected = alpha * math.log(sum(math.exp(v / alpha) for v in (1.0, 2.0, 3.0)))
        assert soft_value(q, alpha).item() == pytest.approx(expected, rel=1e-6)
    assert soft_value(q, 1e-3).item() == pytest.approx(3.0, abs=1e-2)  # alpha -> 0: the max
    torch.testing.assert_close(soft_policy(q, 1.0).sum(-1), torch.ones(1))


def test_td_target_discounts_and_terminates():
    target = td_target(torch.tensor([1.0, 1.0]), torch.tensor([10.0, 10.0]), 0.9, torch.tensor([False, True]))
    torch.testing.assert_close(target, torch.tensor([10.0, 1.0]))
    k = torch.tensor([1.0, 3.0])  # an SMDP transition of k steps discounts by gamma^k
    torch.testing.assert_close(td_target(torch.zeros(2), torch.ones(2), 0.5 ** k, torch.zeros(2)),
                               torch.tensor([0.5, 0.125]))


def test_option_run_discounted_return():
    run = OptionRun(obs=None, info={}, rewards=[1.0, 0.0, 2.0])
    assert run.discounted_return(0.5) == pytest.approx(1.0 + 0.0 + 0.25 * 2.0)


def test_option_loss_rewards_the_target_head_and_terminates_on_leaving():
    config = OptionConfig(soft_q=SoftQConfig(gamma=0.5), success_reward=200.0)
    # Two transitions from abstract state 0: one stays in 0, one enters 2.
    state, next_state = torch.tensor([0, 0]), torch.tensor([0, 2])
    next_value = torch.full((2, 3), 10.0)
    q_taken = torch.zeros(2, 3, requires_grad=True)
    loss = option_loss(q_taken, next_value, state, next_state, torch.zeros(2), torch.zeros(2), config)
    loss.backward()
    # heads 1 and 2 count (head 0 is the source); targets: stay -> 0.5 * 10 = 5 for both heads;
    # enter 2 -> terminal: head 1 gets 0, head 2 gets 200.
    expected = (5**2 + 5**2 + 0**2 + 200**2) / 4
    assert loss.item() == pytest.approx(expected)
    assert q_taken.grad[:, 0].abs().sum() == 0  # the source head is left out


def test_option_loss_adds_the_task_reward_when_rewarded():
    config = OptionConfig(soft_q=SoftQConfig(gamma=0.5), success_reward=0.0, rewarded=True)
    loss = option_loss(torch.zeros(1, 2), torch.zeros(1, 2), torch.tensor([0]), torch.tensor([0]),
                       torch.tensor([3.0]), torch.tensor([True]), config)
    assert loss.item() == pytest.approx(9.0)  # head 1: target = task reward 3, terminal


def test_graph_counts_prunes_and_plans():
    states = np.array([0] * 100 + [1] * 100 + [0, 0])
    next_states = np.array([0] * 90 + [1] * 10 + [1] * 90 + [2] * 10 + [2, 2])  # 0 -> 2 seen twice: pruned
    graph = AbstractGraph.from_transitions(states, next_states, 3)
    assert graph.edges() == [(0, 1), (1, 2)]
    assert (0, 0) in graph.edges(self_loops=True)
    assert graph.plan(0, 2) == [0, 1, 2] and graph.plan(2, 0) is None
    graph.record(0, 1, "timeout")
    assert graph.success_rate(0, 1) == pytest.approx(1 / 3)
    graph.record(0, 1, "reached")
    graph.record(0, 1, "other")
    assert graph.success_rate(0, 1) == pytest.approx(2 / 5)
    assert graph.graph.edges[0, 1]["other"] == 1
    with pytest.raises(ValueError, match=r"no edge 0 -> 2"):
        graph.record(0, 2, "reached")
    with pytest.raises(ValueError, match=r"unknown outcome 'won'; valid outcomes: reached, other, timeout"):
        graph.record(0, 1, "won")
    again = AbstractGraph.from_json(json.loads(json.dumps(graph.to_json())))
    assert again.edges(self_loops=True) == graph.edges(self_loops=True)
    assert again.success_rate(0, 1) == graph.success_rate(0, 1)


def test_replay_buffer_ring_and_sampling():
    buffer = ReplayBuffer(3)
    buffer.add_batch(x=np.arange(5), y=np.arange(5) * 10)
    assert len(buffer) == 3
    batch = buffer.sample(100, np.random.default_rng(0))
    assert set(batch["x"]) == {2, 3, 4} and np.all(batch["y"] == batch["x"] * 10)
    with pytest.raises(ValueError, match="differ"):
        buffer.add(x=1)


def _reward_agent_on_a_star_graph():
    """A reward agent whose graph is state 0 with neighbours 1, 2, 3 (no training needed)."""
    from gymnasium import spaces

    from agents.dsaa.agent import DSAAConfig
    from agents.dsaa.reward_agent import DSAARewardAgent

    agent = DSAARewardAgent(spaces.Box(-1, 1, (2,)), 4, 0, DSAAConfig(abstraction=AbstractionConfig(n_states=4)))
    states = np.array([0, 0, 0, 1, 2, 3] * 10)
    next_states = np.array([1, 2, 3, 0, 0, 0] * 10)
    agent.graph = AbstractGraph.from_transitions(states, next_states, 4)
    return agent


def test_smdp_update_discounts_by_gamma_to_the_k():
    agent = _reward_agent_on_a_star_graph()
    walk = agent.config.walk
    agent.q[2, [2, 0]] = [1.0, 4.0]  # from state 2 the best abstract action is worth 4
    run = OptionRun(obs=None, info={}, steps=3, rewards=[0.0, 0.0, 1.0])
    agent.smdp_update(0, 2, run, next_state=2)
    expected = walk.smdp_lr * (walk.smdp_gamma**2 * 1.0 + walk.smdp_gamma**3 * 4.0)
    assert agent.q[0, 2] == pytest.approx(expected)
    run.terminated = True  # no bootstrap after termination
    agent.q[1, 0] = 0.0
    agent.smdp_update(1, 0, run, next_state=2)
    assert agent.q[1, 0] == pytest.approx(walk.smdp_lr * walk.smdp_gamma**2)


def test_lazy_walk_frequencies_follow_the_authors_rule():
    agent = _reward_agent_on_a_star_graph()
    visits = np.array([0, 5, 1, 9])  # state 2 is the least visited neighbour of 0
    picks = np.bincount([agent.lazy_walk(0, visits, 0.25) for _ in range(8000)], minlength=4) / 8000
    np.testing.assert_allclose(picks, [0.25, 0.5 / 3, 0.25 + 0.5 / 3, 0.5 / 3], atol=0.02)


def test_reward_agent_acts_greedily_once_it_has_values():
    agent = _reward_agent_on_a_star_graph()
    agent.config = replace(agent.config, walk=replace(agent.config.walk, epsilon=0.0))
    agent.q[0, 3] = 1.0
    assert {agent.choose(0) for _ in range(50)} == {3}


def test_flush_denormals_zeroes_denormal_results_inside_and_leaves_the_default_after():
    tiny = torch.tensor([1e-39])  # below float32's smallest normal, 1.18e-38
    assert (tiny * 1.0).item() != 0.0
    with flush_denormals():
        assert (tiny * 1.0).item() == 0.0
        assert (torch.tensor([1e-37]) * 1.0).item() == pytest.approx(1e-37)  # normal floats are untouched
    assert (tiny * 1.0).item() != 0.0  # torch's default is back, also for code that runs after


def test_train_abstraction_flushes_denormals_for_images_only_and_restores_the_default():
    from gymnasium import spaces

    from agents.dsaa.abstraction import train_abstraction

    seen = []

    def progress(update):
        seen.append((torch.tensor([1e-39]) * 1.0).item() == 0.0)

    config = AbstractionConfig(n_states=2, batch_size=4, n_updates=1)
    images = np.zeros((8, 5, 5, 1), np.uint8)
    image_space = spaces.Box(0, 255, (5, 5, 1), np.uint8)
    train_abstraction(images, images, np.zeros(8), image_space, config, seed=0, progress=progress)
    vectors = np.zeros((8, 2), np.float32)
    vector_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
    train_abstraction(vectors, vectors, np.zeros(8), vector_space, config, seed=0, progress=progress)
    assert seen == [True, False]  # flushed while the CNN trains; the MLP keeps torch's default
    assert (torch.tensor([1e-39]) * 1.0).item() != 0.0


def test_iteration_seeds_give_every_seed_and_iteration_streams_of_its_own():
    """Iterative DSAA's seeds: before 2026-12-17 ("offset") iteration k of seed s reused iteration k-1 of seed
    s+1's agent and walk seeds; "independent" shares none across the paper's 10 seeds and 10 iterations."""
    from agents.dsaa.agent import iteration_seeds

    pairs = [(seed, iteration) for seed in range(10) for iteration in range(10)]
    for seed, iteration in pairs[1:]:
        if iteration:  # the flaw the old scheme is kept to reproduce
            assert iteration_seeds(seed, iteration, "offset") == iteration_seeds(seed + 1, iteration - 1, "offset")
    seeds = [iteration_seeds(seed, iteration) for seed, iteration in pairs]
    assert len({agent for agent, _ in seeds}) == len({walk for _, walk in seeds}) == len(pairs)
    assert not {agent for agent, _ in seeds} & {walk for _, walk in seeds}
    # iteration 0's agent is a one-iteration run's (seeded by the run's seed), in both schemes
    assert all(iteration_seeds(seed, 0)[0] == iteration_seeds(seed, 0, "offset")[0] == seed for seed in range(10))
    assert iteration_seeds(3, 4) == iteration_seeds(3, 4)  # a pure function of (seed, iteration)
    with pytest.raises(ValueError, match="unknown seeding 'random'; valid: independent, offset"):
        iteration_seeds(0, 1, "random")

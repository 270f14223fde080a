"""The baselines, each on a case small enough to check by hand or in closed form, and all methods through
the one interface `eval` drives."""

from dataclasses import replace

import networkx as nx
import numpy as np
import pytest
import torch
from gymnasium import spaces

import suite
from agents.base import EpisodeRecord, run_episodes
from agents.baselines.contrastive import Contrastive, ContrastiveConfig, contrastive_loss
from agents.dsaa.agent import DSAAConfig
from agents.baselines.eigenoptions import (Eigenoptions, graph_drawing_loss, laplacian_eigenvectors, state_graph,
                                          with_both_signs)
from agents.common.explore import collect
from agents.baselines.option_methods import NeuralOptionAgent, OptionAgentConfig
from agents.registry import METHODS, default_config, make_method
from agents.common.soft_q_learner import SoftQConfig, SoftQLearner
from agents.baselines.successor_options import SuccessorOptions, successor_representation_td
from agents.baselines.tabular import option_by_value_iteration, potential_reward, transition_model

GOAL_TASK = {"start": (2, 2), "goal": (4, 4)}  # an easy goal: the same room, 4 steps away


@pytest.fixture(scope="module")
def grid():
    env = suite.make("fourrooms_grid")
    return env, env.layout


# ---------------------------------------------------------------------------- closed-form cases


def test_cycle_eigenvectors_are_the_fourier_modes():
    n = 12
    values, vectors = laplacian_eigenvectors(nx.cycle_graph(n), 4)
    # the normalized Laplacian of a cycle is I - (shift + shift^T) / 2: eigenvalues 1 - cos(2 pi k / n), twice each
    expected = 1 - np.cos(2 * np.pi * np.array([1, 1, 2, 2]) / n)
    np.testing.assert_allclose(values, expected, atol=1e-10)
    angles = 2 * np.pi * np.arange(n) / n
    modes = np.stack([np.cos(angles), np.sin(angles)])  # the k = 1 eigenspace
    projection = vectors[:2] @ np.linalg.pinv(modes) @ modes
    np.testing.assert_allclose(projection, vectors[:2], atol=1e-10)


def test_two_room_fiedler_vector_separates_the_rooms():
    env = suite.make("fourrooms_grid", layout="tworooms")
    layout = env.layout
    # the graph of every move on the layout (the data of a complete exploration)
    cells = layout.free_cells
    states = np.repeat(np.arange(len(cells)), 4)
    next_states = np.array([layout.cell_index[layout.step(c, a)] for c in cells for a in range(4)])
    _, vectors = laplacian_eigenvectors(state_graph(states, next_states, len(cells)), 1)
    fiedler = vectors[0]
    left = [fiedler[i] for i, c in enumerate(cells) if c[1] < 9]
    right = [fiedler[i] for i, c in enumerate(cells) if c[1] > 9]
    assert (max(left) < 0 < min(right)) or (max(right) < 0 < min(left))


def test_wall_bumps_are_not_self_loops_so_no_eigenvector_is_constant():
    # a 1x3 corridor: bumping either end wall stays put (the authors counted that as a self-loop)
    states = np.array([0, 0, 1, 1, 2, 2])
    next_states = np.array([0, 1, 0, 2, 1, 2])
    graph = state_graph(states, next_states, 3)
    assert nx.number_of_selfloops(graph) == 0
    values, vectors = laplacian_eigenvectors(graph, 2)
    assert np.all(values > 1e-8) and np.all(np.ptp(vectors, axis=1) > 1e-6)
    np.testing.assert_allclose(with_both_signs(vectors)[1], -vectors[0])


def test_too_many_eigenvectors_is_a_clear_error():
    with pytest.raises(ValueError, match="only 2 non-trivial"):
        laplacian_eigenvectors(nx.path_graph(3), 3)


def test_value_iteration_option_climbs_a_chain_and_terminates_at_the_top():
    # a 5-state chain, actions 0 = left, 1 = right; potential rises to state 3 and falls after it
    model = np.array([[0, 1], [0, 2], [1, 3], [2, 4], [3, 4]])
    potential = np.array([0.0, 1.0, 2.0, 3.0, 2.5])
    option = option_by_value_iteration(model, potential_reward(model, potential), gamma=0.9)
    assert option.policy[:3].tolist() == [1, 1, 1] and option.policy[4] == 0
    assert option.terminates.tolist() == [False, False, False, True, False]
    np.testing.assert_allclose(option.values[2], 1.0)  # one step up, then terminate
    assert option.stops(99)  # a state it never saw


def test_transition_model_keeps_the_most_frequent_successor_and_marks_untried_pairs():
    model = transition_model(np.array([0, 0, 0, 1]), np.array([1, 1, 1, 0]), np.array([1, 1, 0, 0]), 2, 2)
    assert model.tolist() == [[-1, 1], [0, -1]]


def test_successor_representation_by_td_matches_the_closed_form():
    # a 3-cycle walked deterministically: M = (I - gamma P)^-1
    states = np.tile([0, 1, 2], 3000)
    next_states = np.roll(states, -1)
    sr = successor_representation_td(states, next_states, np.zeros(len(states), bool), 3, 0.5, 0.1, 1)
    transition = np.roll(np.eye(3), 1, axis=1)
    np.testing.assert_allclose(sr, np.linalg.inv(np.eye(3) - 0.5 * transition), atol=1e-6)


def test_graph_drawing_loss_is_zero_at_orthonormal_constant_features():
    f = torch.ones(8, 1)
    assert graph_drawing_loss(f, f, f, f, beta=5.0).item() == pytest.approx(0.0)
    g = torch.zeros(8, 1)  # the collapsed solution pays the orthonormality term
    assert graph_drawing_loss(g, g, g, g, beta=5.0).item() == pytest.approx(5.0)


def test_contrastive_loss_pulls_pairs_and_pushes_random_states():
    z = torch.zeros(4, 2)
    assert contrastive_loss(z, z, z, z).item() == pytest.approx(1.0)  # all in one point: exp(0)
    far = torch.tensor([[10.0, 0.0]] * 4)
    assert contrastive_loss(z, z, z, far).item() == pytest.approx(np.exp(-10.0))
    assert contrastive_loss(z, far, z, far).item() == pytest.approx(100.0 + np.exp(-10.0))


def test_smdp_transitions_are_discounted_by_gamma_to_the_k(monkeypatch):
    """The neural agent stores an option that ran k steps with reward sum_i gamma^i r_i and discount gamma^k."""

    class Chain:  # obs = position; an action moves right; reward 1 per step
        observation_space = spaces.Box(0, 100, (1,), np.float32)

        def reset(self, seed=None, options=None):
            self.x = 0.0
            return np.array([self.x], np.float32), {"success": False}

        def step(self, action):
            self.x += 1
            return np.array([self.x], np.float32), 1.0, False, self.x >= 5, {"success": False}

    class ThreeStepOption:
        n_options = 1

        def act(self, k, obs):
            return 0

        def stopper(self, k, obs):
            start = float(obs[0])
            return lambda o: float(o[0]) - start >= 3

    config = OptionAgentConfig(learner=SoftQConfig(gamma=0.9, learning_starts=10_000, hidden=(8,)))
    agent = NeuralOptionAgent(Chain.observation_space, ThreeStepOption(), 1, config, seed=0)
    monkeypatch.setattr(agent.learner, "act", lambda obs: 1)  # always the option
    env = Chain()
    obs, info = env.reset()
    record = agent.episode(env, obs, info)
    assert record.length == 5 and record.options_run == 2
    stored = agent.learner.buffer.sample(1000, np.random.default_rng(0))
    option_rows = stored["action"] == 1
    first = option_rows & (stored["obs"][:, 0] == 0)
    assert stored["discount"][first][0] == pytest.approx(0.9**3)
    assert stored["reward"][first][0] == pytest.approx(1 + 0.9 + 0.81)
    primitive = (stored["action"] == 0) & (stored["obs"][:, 0] == 0)  # its steps teach the primitive too
    assert stored["discount"][primitive][0] == pytest.approx(0.9)


def test_soft_q_learner_default_discount_is_gamma():
    learner = SoftQLearner(spaces.Box(0, 1, (1,), np.float32), 2, SoftQConfig(gamma=0.7, learning_starts=100,
                                                                              hidden=(4,)), seed=0)
    learner.observe(np.zeros(1, np.float32), 0, 0.0, np.zeros(1, np.float32), False)
    assert learner.buffer.sample(1, np.random.default_rng(0))["discount"][0] == pytest.approx(0.7)


# ---------------------------------------------------------------------------- learned on FourRooms


def test_eigenoptions_are_neither_constant_nor_dead_and_run_for_many_steps(uniform_data, grid):
    env, layout = grid
    method = Eigenoptions(uniform_data.obs_space, 4, seed=0)
    summary = method.pretrain(uniform_data)
    assert summary["representation"] == "tabular" and summary["options"] == 8
    rng = np.random.default_rng(0)
    for k, option in enumerate(method.option_set.options):
        live = np.flatnonzero(~option.terminates)
        assert len(live) > 10, f"option {k} is dead almost everywhere"
        lengths = []
        for start in rng.choice(live, 10):
            state, steps = int(start), 0
            while not option.stops(state) and steps < 200:
                state = int(method.option_set.index(env.observation_at(layout.step(
                    tuple(int(v) for v in method.option_set.index.observations[state]), option.act(state)))))
                steps += 1
            lengths.append(steps)
        assert np.mean(lengths) > 1, f"option {k} lasts {lengths} steps"


def test_eigenoptions_agent_runs_options_for_more_than_one_step(uniform_data):
    method = Eigenoptions(uniform_data.obs_space, 4, seed=0)
    method.pretrain(uniform_data)
    records = method.solve(suite.make("fourrooms_grid"), 5, {"start": (2, 2), "goal": (15, 15)}, seed=0)
    options = sum(r.options_run for r in records)
    assert options > 0
    primitives_and_option_steps = sum(r.length for r in records)
    assert primitives_and_option_steps > options + 5  # options really ran; the authors' lasted one step


def test_successor_option_subgoals_fall_in_four_different_rooms(uniform_data, grid):
    _, layout = grid
    method = SuccessorOptions(uniform_data.obs_space, 4, seed=0)
    method.pretrain(uniform_data)
    rooms = {layout.room_of(tuple(int(v) for v in obs)) for obs in method.subgoal_obs}
    assert rooms == {0, 1, 2, 3}


def test_contrastive_latent_keeps_neighbours_closer_than_far_states(uniform_data, grid):
    env, layout = grid
    config = replace(ContrastiveConfig(), n_updates=1000)
    method = Contrastive(uniform_data.obs_space, 4, seed=0, config=config)
    method.pretrain(uniform_data)
    cells = layout.free_cells
    z = method.latent(np.array([env.observation_at(c) for c in cells]))
    index = layout.cell_index
    near = [np.linalg.norm(z[index[c]] - z[index[layout.step(c, a)]]) for c in cells for a in range(4)
            if layout.step(c, a) != c]
    rng = np.random.default_rng(0)
    pairs = rng.integers(len(cells), size=(2000, 2))
    far = [np.linalg.norm(z[i] - z[j]) for i, j in pairs
           if abs(cells[i][0] - cells[j][0]) + abs(cells[i][1] - cells[j][1]) > 12]
    assert np.mean(near) < 0.25 * np.mean(far)


def test_contrastive_refuses_a_task_without_a_goal_observation(uniform_data):
    method = Contrastive(uniform_data.obs_space, 4, seed=0, config=replace(ContrastiveConfig(), n_updates=5))
    method.pretrain(uniform_data)
    with pytest.raises(ValueError, match="goal observation"):
        method.solve(suite.make("fourrooms_grid"), 1, {"start": (2, 2), "goal": None}, seed=0)


# ---------------------------------------------------------------------------- the one interface

SMALL_CONFIGS = {  # the defaults at a fraction of their training budgets, so that every method runs in seconds
    "contrastive": lambda task: replace(default_config("contrastive", task), n_updates=500),
    "dsaa": lambda task: replace(DSAAConfig.for_task(task),
                                 abstraction=replace(DSAAConfig.for_task(task).abstraction, n_updates=1500,
                                                     batch_size=512),
                                 options=replace(DSAAConfig.for_task(task).options, n_updates=2000)),
}


def _small_method(name, task, data, n_actions, seed):
    config = SMALL_CONFIGS[name](task) if name in SMALL_CONFIGS else None
    return make_method(name, task, data.obs_space, n_actions, seed, config)


@pytest.mark.slow
@pytest.mark.parametrize("name", METHODS)
def test_every_method_solves_an_easy_goal_seeded_and_deterministic(name, uniform_data):
    runs = []
    for _ in range(2):
        method = _small_method(name, "fourrooms_grid", uniform_data, 4, seed=0)
        method.pretrain(uniform_data)
        runs.append(method.solve(suite.make("fourrooms_grid"), 10, GOAL_TASK, seed=3))
    first, second = runs
    assert [vars(r) for r in first] == [vars(r) for r in second]
    assert all(isinstance(r, EpisodeRecord) for r in first)
    assert any(r.success for r in first), f"{name} never reached the goal in 10 episodes"
    assert first[-1].env_steps == sum(r.length for r in first)


def test_unknown_method_lists_the_valid_ones():
    with pytest.raises(ValueError, match="valid methods: random, eigenoptions"):
        make_method("eigen", "fourrooms_grid", spaces.Box(0, 18, (2,)), 4, seed=0)
    with pytest.raises(ValueError, match="representation"):
        OptionAgentConfig(representation="table")


def test_every_method_is_built_in_one_constructor_order_with_its_config_optional():
    """Class(obs_space, n_actions, seed, config): the registry's table builds every method so, and a method
    built without a config takes its defaults (DSAA's reward agent included)."""
    from agents.registry import METHODS, _TABLE

    space = spaces.Box(-1, 1, (2,))
    for name in METHODS:
        for task in ("fourrooms_grid", "arm2d_hard"):
            method_class = _TABLE[name].method_class(task)
            method = method_class(space, 4, 7)
            assert (method.n_actions, method.seed) == (4, 7), (name, task)
            assert make_method(name, task, space, 4, seed=7).name == name


def test_solving_before_pretraining_is_an_error(uniform_data):
    for name in ("eigenoptions", "contrastive", "dsaa"):
        method = make_method(name, "fourrooms_grid", uniform_data.obs_space, 4, seed=0)
        with pytest.raises(RuntimeError, match="pretrain"):
            method.solve(suite.make("fourrooms_grid"), 1, GOAL_TASK, seed=0)


def test_run_episodes_seeds_the_first_reset_only_and_counts_steps():
    env = suite.make("fourrooms_grid", max_episode_steps=3)

    def starts(seed):
        seen = []

        def episode(obs, info):
            seen.append(info["start"])
            for _ in range(3):
                env.step(0)
            return EpisodeRecord(False, 0.0, 3)

        records = run_episodes(env, 4, None, seed=seed, episode=episode)
        assert [r.env_steps for r in records] == [3, 6, 9, 12]
        return seen

    first = starts(11)
    assert first == starts(11) and len(set(first)) > 1  # same seed, same starts; each episode a new draw


@pytest.mark.slow
@pytest.mark.parametrize("name", ["eigenoptions", "successor_options"])
def test_learned_options_on_the_point_mass_run_and_stop(name):
    data = collect("fourrooms", "uniform", n_steps=5_000, seed=0)
    method = make_method(name, "fourrooms", data.obs_space, 4, seed=0)
    method.method_config = replace(method.method_config, **({"laplacian": replace(
        method.method_config.laplacian, n_updates=500)} if name == "eigenoptions" else {"sf_updates": 500}))
    method.config = replace(method.config, feature_options=replace(method.config.feature_options, n_updates=300))
    summary = method.pretrain(data)
    assert summary["representation"] == "neural"
    records = method.solve(suite.make("fourrooms"), 2, {"start": (2, 2), "goal": (15, 15)}, seed=0)
    assert sum(r.options_run for r in records) > 0
    assert sum(r.option_successes for r in records) > 0  # some options stopped on their own


def test_option_paths_follow_the_policy_until_termination():
    from agents.baselines.tabular import option_paths

    model = np.array([[0, 1], [0, 2], [1, 3], [2, 4], [3, 4]])
    potential = np.array([0.0, 1.0, 2.0, 3.0, 2.5])
    option = option_by_value_iteration(model, potential_reward(model, potential), gamma=0.9)
    paths = option_paths(model, [option], max_steps=10)
    assert paths[0] == [[1, 2, 3]] and paths[4] == [[3]] and paths[3] == []  # it terminates in 3
    assert option_paths(model, [option], max_steps=2)[0] == [[1, 2]]

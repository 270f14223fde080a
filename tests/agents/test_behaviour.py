"""DSAA learns on small budgets: rooms recovered, options that reach their targets, goals solved quickly."""

import json
from dataclasses import replace

import numpy as np
import pytest
import torch

import suite
from agents.dsaa import abstraction as abstraction_module
from agents.dsaa.abstraction import (AbstractionConfig, abstraction_metrics, load_checkpoint, save_checkpoint,
                                train_abstraction)
from agents.dsaa.agent import DSAAConfig, DSAAGoalAgent
from agents.common.explore import TransitionDataset, collect
from agents.common.smdp import run_option

SMALL = dict(n_updates=1500, batch_size=512)  # the paper's FourRooms model at a fraction of its budget


@pytest.fixture(scope="module")
def grid_cells():
    env = suite.make("fourrooms_grid")
    cells = env.layout.free_cells
    return env, np.array([env.observation_at(c) for c in cells]), np.array([env.room_of(c) for c in cells])


def _train(data, seed=0, **overrides):
    config = AbstractionConfig.for_task("fourrooms_grid", **{**SMALL, **overrides})
    return train_abstraction(data.obs, data.next_obs, data.terminated, data.obs_space, config, seed=seed)


@pytest.mark.slow
def test_uniform_data_and_four_states_recover_the_four_rooms(uniform_data, grid_cells):
    # Not every seed gets there: at this budget seeds 0-9 gave ARI 1.0 for 8 of them, 0.67 for seed 6 and
    # 0.21 for seed 7, whose loss is the lowest of all (the near-constant phi; see the README). So the
    # test asks for most seeds, not all, and says how many did.
    _, obs, rooms = grid_cells
    scores = []
    for seed in range(4):
        metrics = abstraction_metrics(_train(uniform_data, seed=seed).model.assign(obs), 4, rooms)
        scores.append(metrics["adjusted_rand_index"])
        if metrics["adjusted_rand_index"] > 0.9:
            assert metrics["balance"] > 0.95 and metrics["empty_states"] == 0
    assert sum(score > 0.9 for score in scores) >= 3, scores


def test_training_is_deterministic_for_a_seed(uniform_data):
    a = _train(uniform_data, seed=3, n_updates=50)
    b = _train(uniform_data, seed=3, n_updates=50)
    c = _train(uniform_data, seed=4, n_updates=50)
    for (name, x), (_, y) in zip(a.model.state_dict().items(), b.model.state_dict().items()):
        torch.testing.assert_close(x, y, rtol=0, atol=0, msg=name)
    assert not torch.equal(a.model.phi.net[0].weight, c.model.phi.net[0].weight)
    assert a.history == b.history


@pytest.mark.slow
def test_marginal_and_per_sample_entropy_flags_really_differ(uniform_data, grid_cells):
    _, obs, rooms = grid_cells
    marginal = _train(uniform_data, n_updates=500)
    per_sample = _train(uniform_data, n_updates=500, entropy="per_sample")
    assert marginal.history[-1]["negentropy"] == pytest.approx(-np.log(4), abs=0.05)  # marginal is uniform
    # per-sample entropy pushes every assignment towards uniform: the marginal term no longer holds the
    # states apart, so the partition differs
    assert not np.array_equal(marginal.model.assign(obs), per_sample.model.assign(obs))
    assert per_sample.history[-1]["negentropy"] != pytest.approx(marginal.history[-1]["negentropy"], abs=0.05)


def test_ablation_flags_train(uniform_data, grid_cells):
    _, obs, _ = grid_cells
    for overrides in ({"relaxation": "softmax", "beta": 1.0}, {"decoder": "reconstruction"}):
        result = _train(uniform_data, n_updates=50, **overrides)
        labels = result.model.assign(obs)
        assert labels.shape == (260,) and labels.min() >= 0 and labels.max() < 4
        assert np.isfinite(result.history[-1]["loss"])


@pytest.mark.slow
def test_pixel_input_learns_a_sensible_abstraction():
    data = collect("fourrooms_grid", "uniform", n_steps=30_000, seed=0, obs_type="pixels")
    env = suite.make("fourrooms_grid", obs_type="pixels")
    obs = np.array([env.observation_at(c) for c in env.layout.free_cells])
    rooms = np.array([env.room_of(c) for c in env.layout.free_cells])
    config = AbstractionConfig.for_task("fourrooms_grid", "pixels", n_updates=1500, batch_size=256)
    result = train_abstraction(data.obs, data.next_obs, data.terminated, data.obs_space, config, seed=0)
    metrics = abstraction_metrics(result.model.assign(obs), 4, rooms)
    assert metrics["adjusted_rand_index"] > 0.5 and metrics["balance"] > 0.5, metrics


def test_a_centred_cnn_subtracts_the_data_mean_image_and_keeps_it_in_its_checkpoint(tmp_path, capsys):
    from agents.dsaa.abstraction import AbstractionModel, main
    from agents.common.networks import CNNEncoder

    data = collect("fourrooms", "uniform", n_steps=200, seed=0, obs_type="pixels")
    config = AbstractionConfig.for_task("fourrooms", "pixels", n_updates=2, batch_size=16, centre_pixels=True)
    model = train_abstraction(data.obs, data.next_obs, data.terminated, data.obs_space, config, seed=0).model
    np.testing.assert_allclose(model.phi.mean_image.numpy(), data.obs.mean(axis=0), atol=1e-4)
    plain = CNNEncoder(data.obs_space, config.phi_hidden, config.n_states)  # the same weights, no centring
    plain.load_state_dict({k: v for k, v in model.phi.state_dict().items() if k != "mean_image"})
    images = torch.as_tensor(data.obs[:8])
    with torch.no_grad():
        torch.testing.assert_close(model.phi(images), plain(images.float() - model.phi.mean_image))
        assert not torch.allclose(model.phi(images), plain(images))
    save_checkpoint(model, tmp_path / "centred")
    loaded = load_checkpoint(tmp_path / "centred")
    assert loaded.config.centre_pixels
    np.testing.assert_array_equal(loaded.assign(data.obs), model.assign(data.obs))

    with pytest.raises(ValueError, match="needs a CNNEncoder built with centred=True"):
        plain.set_mean_image(data.obs)
    with pytest.raises(ValueError, match=r"images of shape \(64, 64\) for an encoder of \(64, 64, 3\) inputs"):
        model.phi.set_mean_image(data.obs[..., 0])
    proprio = collect("fourrooms", "uniform", n_steps=10, seed=0).obs_space
    with pytest.raises(ValueError, match="centred encoders are for images"):
        AbstractionModel(proprio, config)
    with pytest.raises(SystemExit):
        main(["--task", "fourrooms", "--centre-pixels", "--out", str(tmp_path / "refused")])
    assert "--centre-pixels needs --obs-type pixels, got --obs-type proprio" in capsys.readouterr().err


@pytest.fixture(scope="module")
def pretrained(uniform_data):
    """DSAA pretrained once for the module; solving changes an agent, so tests take copies (from_pretrained)."""
    config = DSAAConfig.for_task("fourrooms_grid")
    config = replace(config, abstraction=replace(config.abstraction, **SMALL))
    agent = DSAAGoalAgent(uniform_data.obs_space, 4, seed=0, config=config)
    agent.pretrain(uniform_data)
    return agent


@pytest.fixture(scope="module")
def agent(pretrained):
    return DSAAGoalAgent.from_pretrained(pretrained)


@pytest.mark.slow
def test_learned_options_reach_their_target_from_random_starts(agent, grid_cells):
    env, obs, _ = grid_cells
    labels = agent.abstraction.assign(obs)
    rng = np.random.default_rng(0)
    reached = tried = 0
    assert len(agent.graph.edges()) == 8  # the four rooms' ring, both ways
    for source, target in agent.graph.edges():
        starts = [cell for cell, label in zip(env.layout.free_cells, labels) if label == source]
        for k in range(10):
            start = starts[int(rng.integers(len(starts)))]
            first, info = env.reset(seed=k, options={"start": start, "goal": None})
            run = run_option(env, first, info, lambda o, s=source, t=target: agent.options.act(o, s, t),
                             lambda o, s=source: agent.assign(o) != s, max_steps=100)
            reached += agent.assign(run.obs) == target
            tried += 1
            assert run.steps > 1 or agent.assign(run.obs) == target  # no option is dead on arrival
    assert reached / tried > 0.85


@pytest.mark.slow
@pytest.mark.parametrize("goal", [(3, 15), (15, 3)])
def test_goal_in_another_room_is_solved_within_a_few_episodes(agent, goal):
    env = suite.make("fourrooms_grid")
    records = agent.solve(env, n_episodes=5, reset_options={"start": (2, 2), "goal": goal}, seed=0)
    first_success = next(i for i, r in enumerate(records, 1) if r.success)
    assert first_success <= 3
    assert records[-1].success  # and it keeps getting there


def test_goal_agent_uses_only_the_goal_observation(agent, monkeypatch):
    env = suite.make("fourrooms_grid")
    seen = []
    monkeypatch.setattr(agent, "assign", lambda obs, inner=agent.assign: seen.append(np.asarray(obs)) or inner(obs))
    agent.solve(env, n_episodes=1, reset_options={"start": (2, 2), "goal": (3, 15)}, seed=0)
    assert any(np.array_equal(o, env.observation_at((3, 15))) for o in seen)


# ----------------------------------------------------------------------------- datasets and checkpoints


def test_datasets_behave_as_named():
    expert = collect("fourrooms_grid", "expert", n_steps=3000, seed=0)
    corner_room = np.mean([suite.make("fourrooms_grid").room_of(tuple(c)) == 3 for c in expert.next_cells])
    assert corner_room > 0.35  # the expert spends its time on the way to, and in, the bottom-right room
    options = collect("fourrooms_grid", "options", n_steps=20_000, seed=0)
    uniform = collect("fourrooms_grid", "uniform", n_steps=20_000, seed=0)
    env = suite.make("fourrooms_grid")

    def exit_rate(data):  # how often a step in the first room leaves it
        inside = [env.room_of(tuple(c)) == 0 for c in data.cells]
        leaves = [i and env.room_of(tuple(n)) != 0 for i, n in zip(inside, data.next_cells)]
        return sum(leaves) / sum(inside)

    assert exit_rate(options) > 3 * exit_rate(uniform)
    noisy = collect("fourrooms_grid", "noisy", n_steps=1000, seed=0)
    assert noisy.obs.shape == (1000, 3) and set(np.unique(noisy.obs[:, 2])) == {0.0, 1.0}
    np.testing.assert_array_equal(noisy.obs[1:], noisy.next_obs[:-1])  # one bit per visit, kept along it
    assert noisy.obs_space.shape == (3,)


def test_dataset_start_cell_and_transitions_are_consistent():
    data = collect("fourrooms_grid", "uniform", n_steps=500, seed=1)
    assert tuple(data.cells[0]) == (2, 2)
    np.testing.assert_array_equal(data.obs[1:], data.next_obs[:-1])  # one walk, no resets
    np.testing.assert_array_equal(data.obs.astype(int), data.cells)


def test_dataset_round_trip_and_bad_files(tmp_path):
    data = collect("arm2d_easy", "uniform", n_steps=300, seed=2)
    path = data.save(tmp_path / "arm.npz")
    loaded = TransitionDataset.load(path)
    for name in ("obs", "actions", "next_obs", "terminated", "cells", "next_cells"):
        np.testing.assert_array_equal(getattr(loaded, name), getattr(data, name))
    assert loaded.meta == json.loads(json.dumps(data.meta))
    assert loaded.meta["env_id"] == "dsaa/Arm2D-Easy-v0" and loaded.meta["mujoco_version"]
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    with pytest.raises(ValueError, match="corrupt or truncated|cannot read"):
        TransitionDataset.load(truncated)
    other = tmp_path / "other.npz"
    np.savez(other, weights=np.zeros(3))
    with pytest.raises(ValueError, match="not a dsaa-bench dataset: missing obs"):
        TransitionDataset.load(other)


def test_dataset_arguments_are_checked():
    with pytest.raises(ValueError, match=r"unknown dataset 'greedy'; valid datasets: uniform, expert"):
        collect("fourrooms_grid", "greedy", n_steps=10)
    with pytest.raises(ValueError, match="needs a FourRooms task"):
        collect("arm2d_easy", "expert", n_steps=10)


def test_checkpoint_round_trip_and_bad_checkpoints(tmp_path, uniform_data, grid_cells):
    _, obs, _ = grid_cells
    model = _train(uniform_data, n_updates=20).model
    save_checkpoint(model, tmp_path / "ok")
    loaded = load_checkpoint(tmp_path / "ok")
    np.testing.assert_array_equal(loaded.assign(obs), model.assign(obs))
    assert loaded.config == model.config

    (tmp_path / "cut").mkdir()
    for suffix in (".json",):
        (tmp_path / "cut" / f"abstraction{suffix}").write_text((tmp_path / "ok" / f"abstraction{suffix}").read_text())
    weights = (tmp_path / "ok" / "abstraction.pt").read_bytes()
    (tmp_path / "cut" / "abstraction.pt").write_bytes(weights[: len(weights) // 2])
    with pytest.raises(ValueError, match="corrupt or truncated"):
        load_checkpoint(tmp_path / "cut")

    meta = json.loads((tmp_path / "ok" / "abstraction.json").read_text())
    meta["config"]["n_states"] = 8
    (tmp_path / "mismatch").mkdir()
    (tmp_path / "mismatch" / "abstraction.pt").write_bytes(weights)
    (tmp_path / "mismatch" / "abstraction.json").write_text(json.dumps(meta))
    with pytest.raises(ValueError, match="does not match an abstraction model"):
        load_checkpoint(tmp_path / "mismatch")
    with pytest.raises(ValueError, match="not found"):
        load_checkpoint(tmp_path / "missing")


def test_abstraction_cli_writes_its_outputs(tmp_path, capsys):
    out = tmp_path / "run"
    code = abstraction_module.main(["--task", "fourrooms_grid", "--n-states", "4", "--dataset", "uniform",
                                    "--seed", "0", "--steps", "5000", "--updates", "30", "--batch-size", "128",
                                    "--out", str(out)])
    assert code == 0
    for name in ("abstraction.png", "graph.png", "metrics.json", "abstraction.pt", "abstraction.json"):
        assert (out / name).is_file(), name
    metrics = json.loads((out / "metrics.json").read_text())
    assert {"adjusted_rand_index", "balance", "empty_states", "final_sr_loss", "edges", "train_seconds"} <= set(metrics)
    assert "wrote" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        abstraction_module.main(["--task", "fourrooms_grid", "--dataset", "greedy"])
    for flag, value in (("--seed", "-1"), ("--steps", "0"), ("--updates", "0")):
        with pytest.raises(SystemExit):  # named, before any data is collected
            abstraction_module.main(["--task", "fourrooms_grid", flag, value])
        assert f"{flag} must be an integer >=" in capsys.readouterr().err


def test_abstraction_cli_on_an_arm(tmp_path):
    out = tmp_path / "arm"
    argv = ["--task", "arm2d_easy", "--steps", "2000", "--updates", "20", "--out", str(out)]
    assert abstraction_module.main(argv) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert "adjusted_rand_index" not in metrics and 0 <= metrics["balance"] <= 1


@pytest.mark.slow
def test_reward_maximization_learns_to_reach_the_reward(pretrained):
    from agents.dsaa.reward_agent import DSAARewardAgent

    agent = DSAARewardAgent.from_pretrained(pretrained)  # the agent that its own pretraining would build
    env = suite.make("fourrooms_grid")
    task = {"start": (2, 2), "goal": (15, 15)}  # two rooms away
    records = agent.solve(env, n_episodes=15, reset_options=task, seed=0)
    # The same budget of uniformly random actions, for reference.
    rng, random_successes = np.random.default_rng(0), 0
    for episode in range(15):
        env.reset(seed=episode, options=task)
        for _ in range(200):
            _, _, terminated, truncated, _ = env.step(int(rng.integers(4)))
            if terminated or truncated:
                random_successes += terminated
                break
    successes = sum(r.success for r in records)
    assert successes >= 4 and successes > 2 * random_successes, (successes, random_successes)
    goal_state = agent.assign(env.observation_at((15, 15)))
    assert agent.q[:, goal_state].max() > 0  # the value of heading for the goal's abstract state


def test_iterative_dsaa_explores_with_its_options():
    from agents.dsaa.agent import iterative_dsaa

    config = DSAAConfig.for_task("arm2d_easy")
    config = replace(config, abstraction=replace(config.abstraction, n_updates=100),
                     options=replace(config.options, n_updates=20))
    agent, history = iterative_dsaa("arm2d_easy", n_iterations=2, steps_per_iteration=1500, config=config, seed=0)
    assert [h["policy"] for h in history] == ["uniform", "dsaa_options"]
    for h in history:
        assert {"distinct_poses", "ball_pushed", "balance", "edges"} <= set(h)
        assert h["seeding"] == "independent"  # the records say which seeding made them
    assert agent.abstraction is not None and agent.options.updates == 20
    with pytest.raises(ValueError, match="unknown seeding 'offst'; valid: independent, offset"):
        iterative_dsaa("arm2d_easy", n_iterations=2, steps_per_iteration=1500, config=config, seed=0, seeding="offst")


def _tiny_arm_setup():
    """Data, action count and a DSAA config on arm2d_easy small enough for a unit test."""
    data = collect("arm2d_easy", "uniform", n_steps=300, seed=0)
    n_actions = int(suite.make("arm2d_easy").action_space.n)
    config = DSAAConfig.for_task("arm2d_easy")
    config = replace(config, abstraction=replace(config.abstraction, n_updates=20),
                     options=replace(config.options, n_updates=5, soft_q=replace(config.options.soft_q, batch_size=32)))
    return data, n_actions, config


def test_reward_agent_checkpoint_keeps_its_smdp_values_and_visit_counts(tmp_path):
    from agents.dsaa.reward_agent import DSAARewardAgent

    data, n_actions, config = _tiny_arm_setup()
    agent = DSAARewardAgent(data.obs_space, n_actions, seed=0, config=config)
    agent.pretrain(data)
    agent.q[0, 1] = 2.5  # as if learned online
    agent.save(tmp_path)
    restored = DSAARewardAgent(data.obs_space, n_actions, seed=0, config=config)
    restored.load(tmp_path)
    np.testing.assert_array_equal(restored.q, agent.q)
    np.testing.assert_array_equal(restored.visits, agent.visits)  # the data's abstract states, counted
    assert restored.visits.sum() == len(data) and restored.options.config.rewarded
    (tmp_path / "smdp.json").unlink()  # a goal agent's checkpoint has none
    with pytest.raises(ValueError, match="has no reward agent's smdp.json"):
        DSAARewardAgent(data.obs_space, n_actions, seed=0, config=config).load(tmp_path)
    agent.save(tmp_path)
    wider = replace(config, abstraction=replace(config.abstraction, n_states=config.abstraction.n_states + 1))
    with pytest.raises(ValueError, match="SMDP values of shape"):
        DSAARewardAgent(data.obs_space, n_actions, seed=0, config=wider).load(tmp_path)


def test_an_agent_from_another_kinds_pretraining_is_the_agent_its_own_pretraining_builds(tmp_path):
    from agents.dsaa.agent import DSAA
    from agents.dsaa.reward_agent import DSAARewardAgent

    data, n_actions, config = _tiny_arm_setup()
    goal = DSAAGoalAgent(data.obs_space, n_actions, seed=3, config=config)
    goal.pretrain(data)
    pretrained = DSAARewardAgent(data.obs_space, n_actions, seed=3, config=config)
    pretrained.pretrain(data)
    copied = DSAARewardAgent.from_pretrained(goal)
    np.testing.assert_array_equal(copied.visits, pretrained.visits)
    assert copied.options.config.rewarded and not goal.options.config.rewarded  # the source is left as it was
    before = {k: v.clone() for k, v in goal.options.net.state_dict().items()}
    env = suite.make("arm2d_easy", max_episode_steps=100)
    solved = [[vars(r) for r in agent.solve(env, 2, None, seed=0)] for agent in (copied, pretrained)]
    assert solved[0] == solved[1]  # the same networks, graph and random streams: the same episodes
    assert copied.options.updates > config.options.n_updates  # it learned online, on its own networks:
    for name, weights in goal.options.net.state_dict().items():
        torch.testing.assert_close(weights, before[name], rtol=0, atol=0, msg=name)
    back = DSAAGoalAgent.from_pretrained(copied)  # a copy of a reward agent that has solved: as it is now
    assert not back.options.config.rewarded and back.graph.to_json() == copied.graph.to_json()

    with pytest.raises(ValueError, match="this DSAAGoalAgent was never pretrained"):
        DSAA.from_pretrained(DSAAGoalAgent(data.obs_space, n_actions, seed=0, config=config))
    goal.save(tmp_path)
    loaded = DSAAGoalAgent(data.obs_space, n_actions, seed=0, config=config)
    loaded.load(tmp_path)
    with pytest.raises(ValueError, match="has no dataset"):
        DSAARewardAgent.from_pretrained(loaded)


@pytest.mark.slow
def test_agent_checkpoint_round_trip(agent, tmp_path, grid_cells):
    _, obs, _ = grid_cells
    agent.save(tmp_path)
    restored = DSAAGoalAgent(agent.obs_space, 4, seed=0, config=agent.config)
    restored.load(tmp_path)
    np.testing.assert_array_equal(restored.abstraction.assign(obs), agent.abstraction.assign(obs))
    states = torch.as_tensor(agent.abstraction.assign(obs))
    torch.testing.assert_close(restored.options.net(torch.as_tensor(obs), states),
                               agent.options.net(torch.as_tensor(obs), states))
    assert restored.graph.edges(self_loops=True) == agent.graph.edges(self_loops=True)
    wrong = DSAAGoalAgent(agent.obs_space, 6, seed=0, config=agent.config)  # six actions: a different option head
    with pytest.raises(ValueError, match="does not match this agent"):
        wrong.load(tmp_path)

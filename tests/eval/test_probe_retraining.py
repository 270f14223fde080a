"""eval.probe_retraining: DSAA's runs repeated through an agent that writes down each retraining's data."""

import numpy as np
import torch
from conftest import rewarded_arm_env, small_arm_dsaa_config

from agents.dsaa.abstraction import balance
from agents.dsaa.reward_agent import DSAARewardAgent
from eval import probe_retraining as probe


def _watched(seed: int = 0):
    env = probe.MoveCounter(rewarded_arm_env())
    agent = probe.RetrainingWatchedDSAA(env.observation_space, int(env.action_space.n), seed,
                                        small_arm_dsaa_config(), moves=env)
    return agent, env


def test_watching_changes_nothing_the_run_computes():
    watched, env = _watched(3)
    records = watched.solve(env, 5, None, seed=3)
    plain_env = rewarded_arm_env()
    plain = DSAARewardAgent(plain_env.observation_space, int(plain_env.action_space.n), 3, small_arm_dsaa_config())
    expected = plain.solve(plain_env, 5, None, seed=3)
    assert [vars(r) for r in records] == [vars(r) for r in expected]
    timeless = lambda history: [{k: v for k, v in e.items() if k != "seconds"} for e in history]  # noqa: E731
    assert timeless(watched.history) == timeless(plain.history)
    for name, tensor in plain.options.net.state_dict().items():
        assert torch.equal(tensor, watched.options.net.state_dict()[name]), name


def test_one_row_per_retraining_with_the_moves_of_the_iteration_before_it():
    watched, env = _watched()
    moves = []  # every step's move outcome, read beside the counter
    step = env.env.step

    def recording_step(action):
        result = step(action)
        moves.append(result[4]["move"])
        return result

    env.env.step = recording_step
    watched.solve(env, 5, None, seed=0)  # retrainings before episodes 2 and 4 (400 steps apart)
    rows = watched.rows
    assert [r["iteration"] for r in rows] == [1, 2] and [r["online_steps"] for r in rows] == [400, 800]
    for row, iteration_moves in zip(rows, (moves[:400], moves[400:800])):
        assert row["steps"] == 400
        assert row["joint_limit_moves"] == iteration_moves.count("joint_limit")
        assert row["self_contact_moves"] == iteration_moves.count("self_contact")
    for row, entry in zip(rows, watched.history):
        assert {k: row[k] for k in ("transitions", "rewarded_transitions", "states_used", "balance")} == {
            k: entry[k] for k in ("transitions", "rewarded_transitions", "states_used", "balance")}
    first = rows[0]  # the first retraining's abstraction is the one run
    assert (first["first_states_used"], first["first_balance"]) == (first["states_used"], first["balance"])


def test_the_first_abstractions_labels_are_of_the_data_retrained_on():
    watched, env = _watched()
    watched.solve(env, 2, None, seed=0)
    watched.retrain()
    first = watched.abstraction
    watched.solve(env, 2, None, seed=1)
    watched.retrain()
    labels = first.assign(watched.replay.contents()["obs"])
    n = watched.config.abstraction.n_states
    assert watched.rows[-1]["first_states_used"] == len(np.unique(labels))
    assert watched.rows[-1]["first_balance"] == balance(labels, n)


def test_the_declared_probe_repeats_figure7e_hard_through_its_second_retraining_as_run_and_two_variants():
    from eval.experiments import get

    args = probe.make_parser().parse_args(["--out", "unused", *get("retraining_data").args])
    assert (args.experiment, args.seeds, args.episodes) == ("figure7e_hard", "5,9", 41)
    assert probe.probe_cli.parse_variants(args.variants) == {
        "as_run": (), "huber": ("dsaa.options.loss=huber",), "self_loop_random": ("dsaa.walk.self_loop=random",)}
    spec, env = probe.probe_cli.arm_run("dsaa", (), 9, args.experiment)
    assert env.unwrapped.task_line == 11 and spec["seed"] == 9  # the authors' hard line
    assert spec["method_config"].walk.iteration_steps * 2 == 40 * spec["budget"]["episode_steps"]

"""Same seed, same trajectory: in one process, across processes, across the three APIs."""

import hashlib
import subprocess
import sys
import textwrap

import gymnasium
import numpy as np
import pytest

import suite

from conftest import MUJOCO_TASKS, flatten, random_actions, rollout

N_STEPS = 1000


def _digest(task: str, seed: int = 3) -> str:
    env = suite.make(task, max_episode_steps=150)  # short episodes: resets inside the 1000 steps
    trace = rollout(env, random_actions(env, N_STEPS, seed=seed), seed=seed)
    return hashlib.sha256(flatten(trace).tobytes()).hexdigest()


def test_same_seed_same_trajectory(task):
    assert _digest(task) == _digest(task)


def test_different_seed_different_trajectory(task):
    assert _digest(task, seed=3) != _digest(task, seed=4)


def test_same_trajectory_in_a_second_process(task):
    code = textwrap.dedent(f"""
        import sys; sys.path[:0] = {[str(p) for p in (__import__('pathlib').Path(__file__).parent,
                                                          __import__('pathlib').Path(__file__).parents[1])]!r}
        from test_determinism import _digest
        print(_digest({task!r}))
    """)
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == _digest(task)


def test_seeded_reset_then_unseeded_resets_are_reproducible():
    def starts_and_goals():
        env = suite.make("fourrooms_grid")
        first = env.reset(seed=11)[1]
        return [(first["start"], first["goal"])] + [
            (info["start"], info["goal"]) for info in (env.reset()[1] for _ in range(20))
        ]

    a, b = starts_and_goals(), starts_and_goals()
    assert a == b and len(set(a)) > 15


def test_three_apis_give_the_same_trajectory(task):
    actions = random_actions(suite.make(task), 300, seed=1)
    direct = rollout(suite.make(task, max_episode_steps=100), actions, seed=7)
    registered = rollout(gymnasium.make(suite.gym_id(task), max_episode_steps=100), actions, seed=7)
    np.testing.assert_array_equal(flatten(direct), flatten(registered))

    dm = suite.load(task, seed=7, max_episode_steps=100)
    observations = [dm.reset().observation]
    for action in actions:
        step = dm.step(action)
        observations.append(step.observation)
        if step.last():
            observations.append(dm.step(action).observation)  # dm_env resets on the step after LAST
    direct_obs = [item[0] if isinstance(item, tuple) else item for item in direct]
    np.testing.assert_array_equal(np.concatenate(direct_obs), np.concatenate(observations[: len(direct_obs)]))


@pytest.mark.parametrize("task_name", MUJOCO_TASKS)
def test_reset_restores_the_whole_physics_state(task_name):
    env = suite.make(task_name, max_episode_steps=1000)
    start_options = {"start": (2, 2), "goal": (16, 16)} if task_name == "fourrooms" else None
    env.reset(seed=0, options=start_options)
    initial = env.get_state()
    for action in random_actions(env, 300, seed=2):
        env.step(action)
    assert not np.array_equal(env.get_state(), initial)
    env.reset(seed=0, options=start_options)
    np.testing.assert_array_equal(env.get_state(), initial)
    fresh = suite.make(task_name)
    fresh.reset(seed=0, options=start_options)
    np.testing.assert_array_equal(fresh.get_state(), initial)


@pytest.mark.parametrize("task_name", MUJOCO_TASKS)
def test_set_state_reproduces_the_future(task_name):
    env = suite.make(task_name, max_episode_steps=1000)
    env.reset(seed=0, options={"goal": None} if task_name == "fourrooms" else None)
    for action in random_actions(env, 50, seed=5):
        env.step(action)
    state = env.get_state()
    actions = random_actions(env, 50, seed=6)
    first = [env.step(a)[0] for a in actions]
    env.set_state(state)
    second = [env.step(a)[0] for a in actions]
    np.testing.assert_array_equal(np.array(first), np.array(second))


def test_set_state_rejects_a_wrong_size():
    env = suite.make("arm2d_easy")
    with pytest.raises(ValueError, match=r"state must have shape"):
        env.set_state(np.zeros(3))

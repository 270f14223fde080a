"""Shared fixtures: every test builds its envs through the public routes."""

from __future__ import annotations

import numpy as np
import pytest

import suite

# the *_code tasks are Arm2D with another line (tests/suite/test_api.py checks them): the API, physics and
# rendering tests run once per env, not once per line
MUJOCO_TASKS = tuple(t for t in suite.TASKS if t != "fourrooms_grid" and not t.endswith("_code"))
ARM_TASKS = tuple(t for t in MUJOCO_TASKS if t.startswith("arm"))


def rollout(env, actions, seed=0, options=None):
    """Observations, rewards and flags of a fixed action sequence, resetting at episode ends."""
    obs, _ = env.reset(seed=seed, options=options)
    trace = [obs]
    for action in actions:
        obs, reward, terminated, truncated, _ = env.step(action)
        trace.append((obs, reward, terminated, truncated))
        if terminated or truncated:
            obs, _ = env.reset()
            trace.append(obs)
    return trace


def small_arm_dsaa_config(iteration_steps: int = 400):
    """The arms' DSAA config (the authors' loop) on a unit test's budget: a retraining every
    `iteration_steps` online steps (400: 2 episodes of `rewarded_arm_env`)."""
    from dataclasses import replace

    from agents.dsaa.agent import DSAAConfig

    config = DSAAConfig.for_task("arm2d_easy_code")
    return replace(config, abstraction=replace(config.abstraction, n_updates=20),
                   options=replace(config.options, n_updates=5, soft_q=replace(config.options.soft_q, batch_size=32)),
                   walk=replace(config.walk, iteration_steps=iteration_steps))


def rewarded_arm_env():
    """Arm2D with its line just above the ball's start: most steps are rewarded, so a reward agent has some to
    learn from and plan to in 200-step episodes."""
    return suite.make("arm2d_easy", line=13.05, max_episode_steps=200, terminate_on_success=False)


def random_actions(env, n, seed=0):
    env.action_space.seed(seed)
    return [env.action_space.sample() for _ in range(n)]


def flatten(trace) -> np.ndarray:
    parts = []
    for item in trace:
        obs = item[0] if isinstance(item, tuple) else item
        parts.append(np.asarray(obs, dtype=np.float64).ravel())
        if isinstance(item, tuple):
            parts.append(np.array(item[1:], dtype=np.float64))
    return np.concatenate(parts)


@pytest.fixture(params=suite.TASKS)
def task(request):
    return request.param


@pytest.fixture(scope="session")
def uniform_data():
    """The paper's reward-free data on fourrooms_grid (a uniform walk from (2, 2)) at a quarter of its 200k steps."""
    from agents.common.explore import collect

    return collect("fourrooms_grid", "uniform", n_steps=50_000, seed=0)

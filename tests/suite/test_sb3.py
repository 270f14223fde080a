"""Stable-Baselines3 as a real client: its env checker passes and DQN trains on the tasks."""

import numpy as np
import pytest
from stable_baselines3 import DQN
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import suite


@pytest.mark.parametrize("obs_type", ["proprio", "both"])
def test_sb3_check_env(task, obs_type):
    sb3_check_env(suite.make(task, obs_type=obs_type), warn=False, skip_render_check=True)


@pytest.mark.slow
@pytest.mark.parametrize("task_name, steps", [("fourrooms_grid", 3000), ("arm2d_easy", 3000)])
def test_sb3_dqn_runs(task_name, steps, monkeypatch, tmp_path):
    monkeypatch.setenv("SB3_LOGDIR", str(tmp_path))  # SB3 makes its log folder even when it logs nothing
    env = suite.make(task_name, max_episode_steps=500)
    model = DQN("MlpPolicy", env, learning_starts=500, buffer_size=5000, seed=0, device="cpu")
    model.learn(total_timesteps=steps)
    assert model.num_timesteps == steps and model._n_updates > 0
    obs, _ = env.reset(seed=1)
    action, _ = model.predict(obs, deterministic=True)
    assert env.action_space.contains(int(action))
    assert np.isfinite(model.q_net(model.q_net.obs_to_tensor(obs)[0]).detach().numpy()).all()

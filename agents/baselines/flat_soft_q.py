"""Flat soft Q-learning (Haarnoja et al. 2017) on the task reward: the paper's Arm2D baseline.

One `agents.common.soft_q_learner.SoftQLearner` over primitive actions, with the appendix's network sizes, a target
network and one update per environment step. It uses no reward-free data (pretraining is a no-op), so
it sees only the online episodes; `shaped_reward` is the hook the contrastive method fills in.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import suite
from agents.base import EpisodeRecord, Method, run_episodes
from agents.common.config_checks import check_ranges
from agents.common.soft_q_learner import SoftQConfig, SoftQLearner, goal_learner_config


@dataclass(frozen=True)
class SoftQAgentConfig:
    # the appendix's soft-Q trunk (64-128-256-512), gamma 0.95, alpha 0.1, batch 512, target copy every 20
    # updates, lr 1e-3: the authors' Arm2D config (agents.common.soft_q_learner.SoftQConfig defaults)
    learner: SoftQConfig = field(default_factory=SoftQConfig)
    updates_per_step: int = 1  # this project

    def __post_init__(self):
        check_ranges(self, non_negative_count=("updates_per_step",))

    @classmethod
    def for_task(cls, task: str) -> "SoftQAgentConfig":
        """FourRooms: the learner DSAA uses inside the goal's abstract state (agents.dsaa.agent), so that every
        goal-reaching method learns the task with the same learner; the arms: the paper's baseline."""
        if suite.is_goal_task(task):
            return cls(learner=goal_learner_config())
        return cls()


class SoftQAgent(Method):
    name = "soft_q"

    def __init__(self, obs_space, n_actions: int, seed: int, config: SoftQAgentConfig | None = None):
        super().__init__(obs_space, n_actions, seed)
        self.config = config or SoftQAgentConfig()

    def pretrain(self, dataset) -> dict:
        return {}

    def shaped_reward(self, obs, reward: float, next_obs, terminated: bool) -> float:
        """The reward the learner learns from (the task reward here)."""
        return reward

    def begin_task(self, info: dict) -> None:
        """Called at each reset with its info (the contrastive method reads the goal there)."""

    def solve(self, env, n_episodes: int, reset_options: dict | None, seed: int) -> list[EpisodeRecord]:
        learner = SoftQLearner(self.obs_space, self.n_actions, self.config.learner, seed=seed)

        def episode(obs, info) -> EpisodeRecord:
            self.begin_task(info)
            total, length, done = 0.0, 0, False
            while not done:
                action = learner.act(obs)
                next_obs, reward, terminated, truncated, info = env.step(action)
                learner.observe(obs, action, self.shaped_reward(obs, float(reward), next_obs, terminated), next_obs,
                                terminated, updates=self.config.updates_per_step)
                obs, total, length, done = next_obs, total + float(reward), length + 1, terminated or truncated
            return EpisodeRecord(bool(info["success"]), total, length)

        return run_episodes(env, n_episodes, reset_options, seed, episode)

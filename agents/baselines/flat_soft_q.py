"""Flat soft Q-learning (Haarnoja et al. 2017) on the task reward: the paper's Arm2D baseline.

One `agents.common.soft_q_learner.SoftQLearner` over primitive actions, with the appendix's network sizes, a target
network and, as this project runs it on the arms (`soft_q`), a discount of 0.99 and one update every 10
environment steps (`SoftQAgentConfig.for_task`). It uses no reward-free
data (pretraining is a no-op), so it sees only the online episodes; `shaped_reward` is the hook the
contrastive method fills in.

`soft_q_authors` is the same agent as the authors' experiments/baseline.py ran it for Figure 7e
(`authors_config`): one update per 5000-step episode, 30% forced random actions, the reward x 100, lr
0.01 and entropy 0.01. Their soft value was a softmax-weighted Q minus a clipped log; this one is the
canonical logsumexp (agents.common.soft_q_learner), so the learner is theirs in schedule, not bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

import suite
from agents.base import EpisodeRecord, Method, run_episodes
from agents.common.config_checks import check_ranges
from agents.common.soft_q_learner import SoftQConfig, SoftQLearner, goal_learner_config


OMIT = {"omit_at_default": True}  # added after results were stored: the hash of a default config is unchanged


@dataclass(frozen=True)
class SoftQAgentConfig:
    # the appendix's soft-Q trunk (64-128-256-512), gamma 0.95, alpha 0.1, batch 512, target copy every 20
    # updates, lr 1e-3: the settings of the authors' DSAA options (their Arm2D config.json), which this
    # project's soft Q shares, with a longer discount on the arms (for_task); the authors' own soft Q
    # baseline used others (`authors_config`)
    learner: SoftQConfig = field(default_factory=SoftQConfig)
    updates_per_step: float = 1  # this project (the arms: 0.1, for_task; a fraction: one every 1/x steps)
    updates_per_episode: int = field(default=0, metadata=OMIT)  # updates after each episode (authors: 1)
    random_action_prob: float = field(default=0.0, metadata=OMIT)  # forced uniform actions (authors: 0.3)
    reward_scale: float = field(default=1.0, metadata=OMIT)  # the learner's reward is the task's x this (authors: 100)

    def __post_init__(self):
        check_ranges(self, non_negative=("updates_per_step",), non_negative_count=("updates_per_episode",),
                     probability=("random_action_prob",), positive=("reward_scale",))

    @classmethod
    def for_task(cls, task: str) -> "SoftQAgentConfig":
        """FourRooms: the learner DSAA uses inside the goal's abstract state (agents.dsaa.agent), so that every
        goal-reaching method learns the task with the same learner; the arms: the paper's baseline with a
        discount that reaches the reward (ARM_GAMMA)."""
        if suite.is_goal_task(task):
            return cls(learner=goal_learner_config())
        # one update every 10 steps: the rate of DSAA's option network while it acts (the authors' every 10
        # steps), so both learn online from the same number of gradient steps; CleanRL's dqn.py trains every
        # 10 steps too. One a step would cost about 1M updates (many hours on 2 cores) per fair-protocol seed.
        return cls(learner=replace(SoftQConfig(), gamma=ARM_GAMMA), updates_per_step=0.1)


#: the arms' flat discount. The appendix's 0.95 cannot credit a first reward at least 668 steps after the
#: reset (0.95^668 = 1e-15). 0.999 (versions 0.2.1 and 0.2.2) diverged under the fair protocol: its soft values
#: rose past (1 + alpha log 6) / (1 - gamma), the largest any policy can have, its policy turned greedy on them
#: and lost the reward; 0.99 kept its values near that bound and the reward (eval.probe_soft_q; the report's
#: "Why soft Q loses the reward it found" has the numbers). The reward comes on every step below the line, so
#: bootstrapping carries it back from the line whatever the reset's distance. DSAA's options keep 0.95: their
#: targets are abstract states a few hundred steps away, and its planner carries the reward between them.
ARM_GAMMA = 0.99


def authors_config(task: str) -> SoftQAgentConfig:
    """The authors' soft Q baseline, the same on every task (amnonattali/dsaa experiments/baseline.py):
    batch 512, target copy every 20 updates, gamma 0.95, lr 0.01, entropy coefficient 0.01, a 1M-transition
    replay, one update per episode once the replay holds more than a batch, 30% forced random actions, the
    reward x 100."""
    learner = SoftQConfig(gamma=0.95, alpha=0.01, lr=0.01, batch_size=512, target_every=20, buffer_size=1_000_000,
                          learning_starts=513)
    return SoftQAgentConfig(learner=learner, updates_per_step=0, updates_per_episode=1, random_action_prob=0.3,
                            reward_scale=100.0)


class SoftQAgent(Method):
    name = "soft_q"
    learner_class = SoftQLearner  # eval.probe_soft_q swaps in a learner that logs what it holds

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

    def solve(self, env, n_episodes: int, reset_options: dict | None, seed: int, stop=None) -> list[EpisodeRecord]:
        config = self.config
        learner = self.learner = self.learner_class(self.obs_space, self.n_actions, config.learner, seed=seed)
        forced = np.random.default_rng([seed, 1])  # the forced random actions' own stream (drawn only if used)

        def act(obs) -> int:
            if config.random_action_prob > 0 and forced.random() < config.random_action_prob:
                return int(forced.integers(self.n_actions))
            return learner.act(obs)

        credit = [0.0]  # fractional updates carried from step to step

        def updates() -> int:
            credit[0] += config.updates_per_step
            whole = int(credit[0])
            credit[0] -= whole
            return whole

        def episode(obs, info) -> EpisodeRecord:
            self.begin_task(info)
            total, length, done = 0.0, 0, False
            while not done:
                action = act(obs)
                next_obs, reward, terminated, truncated, info = env.step(action)
                shaped = self.shaped_reward(obs, float(reward), next_obs, terminated) * config.reward_scale
                learner.observe(obs, action, shaped, next_obs, terminated, updates=updates())
                obs, total, length, done = next_obs, total + float(reward), length + 1, terminated or truncated
            if len(learner.buffer) >= config.learner.learning_starts:
                for _ in range(config.updates_per_episode):
                    learner.update()
            return EpisodeRecord(bool(info["success"]), total, length)

        return run_episodes(env, n_episodes, reset_options, seed, episode, stop)


class AuthorsSoftQAgent(SoftQAgent):
    """Soft Q as the authors ran it for Figure 7e: `SoftQAgent` on `authors_config` (its default)."""

    name = "soft_q_authors"

    def __init__(self, obs_space, n_actions: int, seed: int, config: SoftQAgentConfig | None = None):
        super().__init__(obs_space, n_actions, seed, config or authors_config(""))

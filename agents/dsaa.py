"""DSAA on goal-reaching tasks (the FourRooms tasks): abstraction, graph, options, planning.

Pretraining (reward-free): train M(phi, psi) on the dataset, build the abstract graph from the
dataset's abstract transitions, train the options off-policy on the same transitions.

Solving one task (a start and a goal, episode after episode, learning throughout):
- the goal's abstract state is phi(goal_obs), from the observation the env reports for the goal;
  nothing privileged (no grid, no cells) reaches the agent;
- outside it: plan the most probable path on the graph, run the option for its first edge, record
  whether it reached its target (the edge success rate), and plan again from wherever it stopped;
- inside it: a low-level soft Q-learner restricted to the goal's abstract state explores and learns
  from the sparse task reward (leaving the abstract state ends its sub-episode without reward);
- with no path to the goal's abstract state, a uniformly random primitive action.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from agents.abstraction import AbstractionConfig, AbstractionModel, train_abstraction
from agents.graph import AbstractGraph
from agents.options import OptionConfig, Options
from agents.smdp import run_option
from agents.soft_q import SoftQConfig, SoftQLearner


@dataclass(frozen=True)
class DSAAConfig:
    abstraction: AbstractionConfig = field(default_factory=AbstractionConfig)
    options: OptionConfig = field(default_factory=OptionConfig)
    # The learner inside the goal's abstract state (the paper does not specify it; this project's choice):
    # a small net learning from its first transitions, with alpha scaled to the sparse reward of 1
    # (options get 200 with alpha 0.1) so that it turns greedy once the goal's value has spread.
    goal_learner: SoftQConfig = field(
        default_factory=lambda: SoftQConfig(hidden=(128, 128), alpha=0.01, batch_size=64, learning_starts=32,
                                            buffer_size=20_000)
    )

    @classmethod
    def for_task(cls, task: str) -> "DSAAConfig":
        if task.startswith("fourrooms"):
            # FourRooms options: the Arm2D option settings with 6000 updates, which the learned options need to
            # reach their targets from most starts (2000, the Arm2D value, gives about 40%; tests check it).
            return cls(abstraction=AbstractionConfig.for_task(task), options=OptionConfig(n_updates=6000))
        return cls(abstraction=AbstractionConfig.for_task(task))


@dataclass
class EpisodeRecord:
    success: bool
    episode_return: float
    length: int
    options_run: int
    option_successes: int


class DSAAGoalAgent:
    def __init__(self, obs_space, n_actions: int, config: DSAAConfig, seed: int):
        self.obs_space, self.n_actions, self.config, self.seed = obs_space, n_actions, config, seed
        self.abstraction: AbstractionModel | None = None
        self.graph: AbstractGraph | None = None
        self.options: Options | None = None
        self.rng = np.random.default_rng(seed)

    # -- reward-free pretraining ----------------------------------------------------
    def pretrain(self, dataset) -> dict:
        result = train_abstraction(dataset.obs, dataset.next_obs, dataset.terminated, self.obs_space,
                                   self.config.abstraction, seed=self.seed)
        self.abstraction = result.model
        states = self.abstraction.assign(dataset.obs)
        next_states = self.abstraction.assign(dataset.next_obs)
        n = self.config.abstraction.n_states
        self.graph = AbstractGraph.from_transitions(states, next_states, n)
        self.options = Options(self.obs_space, n, self.n_actions, self.config.options, seed=self.seed + 1)
        self.options.add(dataset.obs, dataset.actions, dataset.next_obs, states, next_states,
                         np.zeros(len(dataset), np.float32), dataset.terminated)
        option_losses = self.options.train()
        return {"abstraction_seconds": result.seconds, "abstraction_history": result.history,
                "option_loss": option_losses[-1], "edges": self.graph.edges()}

    def assign(self, obs) -> int:
        return int(self.abstraction.assign(obs))

    # -- solving a goal, episode after episode --------------------------------------------
    def solve(self, env, n_episodes: int, reset_options: dict, seed: int) -> list[EpisodeRecord]:
        """Runs `n_episodes` episodes of one task (the same reset options), learning throughout.

        All episodes run: diffusion time is the index of the first success, return curves need the rest.
        """
        if self.abstraction is None:
            raise RuntimeError("call pretrain(dataset) before solve()")
        learner = SoftQLearner(self.obs_space, self.n_actions, self.config.goal_learner, seed=seed)
        records = []
        obs, info = env.reset(seed=seed, options=reset_options)
        for _ in range(n_episodes):
            if records:
                obs, info = env.reset(options=reset_options)
            records.append(self._episode(env, obs, info, learner))
        return records

    def _episode(self, env, obs, info, learner: SoftQLearner) -> EpisodeRecord:
        goal_state = self.assign(info["goal_obs"])
        total, length, options_run, option_successes = 0.0, 0, 0, 0
        done = False
        while not done:
            state = self.assign(obs)
            if state == goal_state:
                action = learner.act(obs)
                next_obs, reward, terminated, truncated, info = env.step(action)
                left = self.assign(next_obs) != goal_state
                learner.observe(obs, action, reward, next_obs, terminated or left)
                obs, done = next_obs, terminated or truncated
                total, length = total + reward, length + 1
                continue
            path = self.graph.plan(state, goal_state)
            if path is None:  # no known way: a random step
                obs, reward, terminated, truncated, info = env.step(int(self.rng.integers(self.n_actions)))
                total, length, done = total + reward, length + 1, terminated or truncated
                continue
            target = path[1]
            run = run_option(
                env, obs, info,
                policy=lambda o, s=state, t=target: self.options.act(o, s, t),
                stop=lambda o, s=state: self.assign(o) != s,
                max_steps=self.config.options.max_steps,
            )
            reached = self.assign(run.obs) == target
            if not run.episode_over or reached:  # an option cut short by the time limit is no verdict
                self.graph.record(state, target, reached)
            options_run += 1
            option_successes += int(reached)
            obs, info = run.obs, run.info
            total, length, done = total + sum(run.rewards), length + run.steps, run.episode_over
        return EpisodeRecord(bool(info["success"]), total, length, options_run, option_successes)

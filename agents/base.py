"""The protocol every method implements, DSAA and the baselines alike, and the episode loop they share.

A method sees a task in two phases:

1. `pretrain(dataset)`: reward-free. The dataset is a `TransitionDataset` (`agents.common.explore`); its length
   is the method's budget in environment steps. `explore(task, n_steps, seed)` collects the default one
   (the uniform random walk of the paper's Table 1), so that every method can get the same data.
2. `solve(env, n_episodes, reset_options, seed, stop=None)`: online, on one task (one start and goal, or
   one reward). The method learns from the task reward episode after episode and returns one
   `EpisodeRecord` per episode; every episode runs, so records serve diffusion time and return curves
   alike, unless `stop(records)` (a protocol's stopping rule, e.g. the authors' Arm2D rule in
   `eval.metrics.threshold_met`) holds after an episode. Each call starts a fresh task learner and keeps
   what pretraining learned.

Where a protocol gives no reward-free data (the arms: every method learns from the reward from its first
step, `eval.presets`), `pretrain` is not called and `solve` is the method's whole run.

`agents.registry.make_method(name, ...)` builds a method by name.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import Callable

from agents.common.explore import TransitionDataset, collect


@dataclass
class EpisodeRecord:
    # the episode earned task reward at some step (the authors' `episode_reward > 0`; on the goal tasks reward
    # comes only at the goal, which ends the episode): `run_episodes` sets it from the return
    success: bool
    episode_return: float  # undiscounted sum of task rewards
    length: int  # environment steps in this episode
    options_run: int = 0  # temporally extended actions started (0 for flat methods)
    option_successes: int = 0  # of those, the ones that reached what they aimed for
    env_steps: int = 0  # environment steps since the start of `solve`, this episode included


class Method(abc.ABC):
    """A method: reward-free pretraining, then online solving of tasks."""

    #: the name `agents.registry.make_method` knows it by
    name: str = ""

    def __init__(self, obs_space, n_actions: int, seed: int):
        self.obs_space, self.n_actions, self.seed = obs_space, n_actions, seed

    @staticmethod
    def explore(task: str, n_steps: int, seed: int, obs_type: str = "proprio") -> TransitionDataset:
        """The default reward-free data: `n_steps` uniform random steps (from (2, 2) on FourRooms)."""
        return collect(task, "uniform", n_steps=n_steps, seed=seed, obs_type=obs_type)

    @abc.abstractmethod
    def pretrain(self, dataset: TransitionDataset) -> dict:
        """Learns from reward-free transitions; returns a summary (JSON-friendly values)."""

    @abc.abstractmethod
    def solve(self, env, n_episodes: int, reset_options: dict | None, seed: int, stop=None) -> list[EpisodeRecord]:
        """Runs `n_episodes` episodes of one task (the same reset options), learning from its reward, and
        fewer where `stop(records so far)` holds after an episode (`run_episodes` does both)."""

    def tabular_walk(self, dataset: TransitionDataset):
        """Optional: (the data's empirical transition model [cells, actions, cells], each option's paths or
        None) for Machado's exact diffusion time of a random walk over the primitives plus the options,
        where both are tables (`eval.metrics.exact_diffusion_time`); None where they are not (the default)."""
        return None


def succeeded(record: EpisodeRecord) -> bool:
    """An episode succeeded where it reached its goal or earned any reward (the authors' criterion on the arms),
    also where the ball was back above the line at its last step (info["success"] there is that step's only)."""
    return bool(record.success or record.episode_return > 0)


def run_episodes(env, n_episodes: int, reset_options: dict | None, seed: int,
                 episode: Callable[[object, dict], EpisodeRecord],
                 stop: Callable[[list[EpisodeRecord]], bool] | None = None) -> list[EpisodeRecord]:
    """Resets `env` (seeded once, at the first episode) and runs `episode(obs, info)` `n_episodes` times,
    or until `stop(records)` holds after an episode.

    `episode` plays one episode to its end and returns its record; this fills in the running env_steps
    and the success (`succeeded`).
    """
    records: list[EpisodeRecord] = []
    steps = 0
    for index in range(n_episodes):
        obs, info = env.reset(seed=seed if index == 0 else None, options=reset_options)
        record = episode(obs, info)
        steps += record.length
        record.env_steps = steps
        record.success = succeeded(record)
        records.append(record)
        if stop is not None and stop(records):
            break
    return records

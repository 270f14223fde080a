"""Random: uniform random primitive actions, nothing learned (the floor every method must beat)."""

from __future__ import annotations

import numpy as np

from agents.base import EpisodeRecord, Method, run_episodes
from agents.baselines.tabular import StateIndex, fits_tabular, transition_model


class RandomAgent(Method):
    name = "random"

    def pretrain(self, dataset) -> dict:
        return {}

    def tabular_walk(self, dataset):
        """The primitives alone, on the data's empirical model (tabular data only)."""
        if not fits_tabular(dataset):
            return None
        index = StateIndex.from_dataset(dataset)
        model = transition_model(index.many(dataset.obs), dataset.actions, index.many(dataset.next_obs), len(index),
                                 self.n_actions)
        return model, None

    def solve(self, env, n_episodes: int, reset_options: dict | None, seed: int, stop=None) -> list[EpisodeRecord]:
        rng = np.random.default_rng(seed)

        def episode(obs, info) -> EpisodeRecord:
            total, length, done = 0.0, 0, False
            while not done:
                _obs, reward, terminated, truncated, info = env.step(int(rng.integers(self.n_actions)))
                total, length, done = total + float(reward), length + 1, terminated or truncated
            return EpisodeRecord(bool(info["success"]), total, length)

        return run_episodes(env, n_episodes, reset_options, seed, episode, stop)

"""A method of your own, scored and compared by dsaa-bench (the README's "Evaluate your own method").

From the folder that holds this file (the module is found on the working directory):

    python -m eval.run --task fourrooms_grid --preset paper --methods my_method:StickyRandom --out runs/mine
    python -m eval.run --task arm2d_hard --preset paper --methods my_method:StickyRandom --out runs/mine_arm
    python -m eval.leaderboard --runs runs/mine --reference --focus my_method:StickyRandom --out runs/compared
"""

from dataclasses import dataclass

import numpy as np

from agents.base import EpisodeRecord, Method, run_episodes


@dataclass(frozen=True)
class StickyRandomConfig:
    repeat: int = 8  # each uniformly drawn action is held for this many steps


class StickyRandom(Method):
    """Uniform random actions, each held for `repeat` steps: random actions that travel further."""

    config_class = StickyRandomConfig  # its config: part of the run's identity (config hash), and --set-able
    version = "1"  # bump it when the code changes: a rerun then makes new runs instead of resuming old ones

    def __init__(self, obs_space, n_actions: int, seed: int, config: StickyRandomConfig = StickyRandomConfig()):
        super().__init__(obs_space, n_actions, seed)
        self.config = config

    def pretrain(self, dataset) -> dict:
        return {}  # nothing to learn from the reward-free data

    def solve(self, env, n_episodes: int, reset_options, seed: int, stop=None) -> list[EpisodeRecord]:
        rng = np.random.default_rng(seed)

        def episode(obs, info) -> EpisodeRecord:
            total, length, done, action = 0.0, 0, False, 0
            while not done:
                if length % self.config.repeat == 0:
                    action = int(rng.integers(self.n_actions))
                obs, reward, terminated, truncated, info = env.step(action)
                total, length, done = total + float(reward), length + 1, terminated or truncated
            return EpisodeRecord(bool(info["success"]), total, length)

        return run_episodes(env, n_episodes, reset_options, seed, episode, stop)  # stop: --protocol paper's rule

"""dm_env.Environment view of a suite task (dm_control style: TimeSteps and specs)."""

from __future__ import annotations

import dm_env
import numpy as np
from dm_env import specs
from gymnasium import spaces


def spec_from_space(space: spaces.Space, name: str):
    """The dm_env spec of a Gymnasium space (Discrete, Box, or a Dict of those)."""
    if isinstance(space, spaces.Discrete):
        if int(space.start) != 0:
            raise ValueError(f"Discrete spaces must start at 0 for dm_env, got start={space.start}")
        return specs.DiscreteArray(num_values=int(space.n), dtype=np.int64, name=name)
    if isinstance(space, spaces.Box):
        return specs.BoundedArray(space.shape, space.dtype, space.low, space.high, name=name)
    if isinstance(space, spaces.Dict):
        return {key: spec_from_space(sub, key) for key, sub in space.spaces.items()}
    raise ValueError(f"no dm_env spec for space {space!r}; supported: Discrete, Box, Dict")


class DmEnvAdapter(dm_env.Environment):
    """Runs a suite gymnasium.Env under the dm_env protocol.

    Termination gives discount 0, truncation (the time limit) discount 1. The
    first `reset()` uses `seed`; later resets continue the env's generator, as
    `gymnasium.Env.reset(seed=...)` followed by unseeded resets. The latest
    Gymnasium `info` (e.g. `goal_obs` after a reset) is `adapter.info`; the
    wrapped env (with `model`, `data`, `layout`, ...) is `adapter.gym_env`.
    """

    def __init__(self, env, seed: int | None = None):
        self.gym_env = env
        self._seed = seed
        self._needs_reset = True
        self.info: dict = {}
        self._action_spec = spec_from_space(env.action_space, "action")
        self._observation_spec = spec_from_space(env.observation_space, "observation")

    def reset(self) -> dm_env.TimeStep:
        observation, self.info = self.gym_env.reset(seed=self._seed)
        self._seed = None
        self._needs_reset = False
        return dm_env.restart(observation)

    def step(self, action) -> dm_env.TimeStep:
        if self._needs_reset:
            return self.reset()
        observation, reward, terminated, truncated, self.info = self.gym_env.step(action)
        if terminated:
            self._needs_reset = True
            return dm_env.termination(reward, observation)
        if truncated:
            self._needs_reset = True
            return dm_env.truncation(reward, observation)
        return dm_env.transition(reward, observation)

    def action_spec(self):
        return self._action_spec

    def observation_spec(self):
        return self._observation_spec

    def close(self):
        self.gym_env.close()

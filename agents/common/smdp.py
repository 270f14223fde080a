"""Running a temporally extended action (an option) in a Gymnasium env: the SMDP step every method shares."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable


@dataclass
class OptionRun:
    obs: object  # the observation where the option stopped
    info: dict
    steps: int = 0
    rewards: list[float] = field(default_factory=list)
    transitions: list[tuple] = field(default_factory=list)  # (obs, action, reward, next_obs, terminated)
    terminated: bool = False  # the episode ended by termination...
    truncated: bool = False  # ...or by the time limit

    @property
    def episode_over(self) -> bool:
        return self.terminated or self.truncated

    def discounted_return(self, gamma: float) -> float:
        """sum_k gamma^k r_k over the option's steps (the SMDP reward)."""
        return sum(gamma**k * r for k, r in enumerate(self.rewards))


def run_option(env, obs, info, policy: Callable, stop: Callable, max_steps: int) -> OptionRun:
    """Steps `policy(obs)` until `stop(obs)` holds, `max_steps` steps have passed, or the episode ends."""
    run = OptionRun(obs, info)
    while run.steps < max_steps:
        action = policy(run.obs)
        next_obs, reward, terminated, truncated, run.info = env.step(action)
        run.transitions.append((run.obs, action, reward, next_obs, terminated))
        run.rewards.append(float(reward))
        run.obs, run.steps = next_obs, run.steps + 1
        run.terminated, run.truncated = terminated, truncated
        if terminated or truncated or stop(next_obs):
            break
    return run

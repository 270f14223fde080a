"""The method table: `make_method("eigenoptions", task, obs_space, n_actions, seed)`.

Every method implements `agents.base.Method`: `pretrain(dataset)` then `solve(env, n_episodes,
reset_options, seed)`, and is built as `Class(obs_space, n_actions, seed, config)` (a method without a
config, random, as `Class(obs_space, n_actions, seed)`). Configs default to the paper's values for the
task (`for_task`); pass `config` to override.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import suite
from agents.base import Method
from agents.baselines.contrastive import Contrastive, ContrastiveConfig
from agents.baselines.eigenoptions import Eigenoptions, EigenoptionsConfig
from agents.baselines.flat_soft_q import SoftQAgent, SoftQAgentConfig
from agents.baselines.random import RandomAgent
from agents.baselines.successor_options import SuccessorOptions, SuccessorOptionsConfig
from agents.dsaa.agent import DSAAConfig, DSAAGoalAgent, DSAARewardAgent


@dataclass(frozen=True)
class MethodEntry:
    """One row of the table: the class for a task, and the paper's config for it (None: no config)."""
    method_class: Callable[[str], type[Method]]
    default_config: Callable[[str], object]


def _no_config(task: str) -> None:
    return None


_TABLE: dict[str, MethodEntry] = {  # in the order tables list them
    "random": MethodEntry(lambda task: RandomAgent, _no_config),
    "eigenoptions": MethodEntry(lambda task: Eigenoptions, lambda task: EigenoptionsConfig()),
    "successor_options": MethodEntry(lambda task: SuccessorOptions, lambda task: SuccessorOptionsConfig()),
    # contrastive's online learner is the flat soft-Q agent's for the task, with its shaping on top
    "contrastive": MethodEntry(lambda task: Contrastive,
                               lambda task: replace(ContrastiveConfig(), agent=SoftQAgentConfig.for_task(task))),
    "soft_q": MethodEntry(lambda task: SoftQAgent, SoftQAgentConfig.for_task),
    # goal reaching plans to the goal's abstract state; reward maximization learns SMDP values over the graph
    "dsaa": MethodEntry(lambda task: DSAAGoalAgent if suite.is_goal_task(task) else DSAARewardAgent,
                        DSAAConfig.for_task),
}

#: every method name, in the order tables list them
METHODS: tuple[str, ...] = tuple(_TABLE)


def check_method(name: str) -> str:
    if name not in _TABLE:
        raise ValueError(f"unknown method {name!r}; valid methods: {', '.join(METHODS)}")
    return name


def default_config(name: str, task: str):
    """The config `make_method` uses when none is given (None for methods without one)."""
    return _TABLE[check_method(name)].default_config(task)


def make_method(name: str, task: str, obs_space, n_actions: int, seed: int, config=None) -> Method:
    """A fresh, untrained method for `task`."""
    entry = _TABLE[check_method(name)]
    config = entry.default_config(task) if config is None else config
    method_class = entry.method_class(task)
    if config is None:
        return method_class(obs_space, n_actions, seed)
    return method_class(obs_space, n_actions, seed, config)

"""Methods by name: `make_method("eigenoptions", task, obs_space, n_actions, seed)`.

Every method implements `agents.base.Method`: `pretrain(dataset)` then `solve(env, n_episodes,
reset_options, seed)`. Configs default to the paper's values for the task (`for_task`); pass `config`
to override.
"""

from __future__ import annotations

from dataclasses import replace

from agents.base import Method
from agents.contrastive import Contrastive, ContrastiveConfig
from agents.dsaa import DSAAConfig, DSAAGoalAgent, DSAARewardAgent
from agents.eigenoptions import Eigenoptions, EigenoptionsConfig
from agents.random_agent import RandomAgent
from agents.soft_q_agent import SoftQAgent, SoftQAgentConfig
from agents.successor_options import SuccessorOptions, SuccessorOptionsConfig

#: every method name, in the order tables list them
METHODS: tuple[str, ...] = ("random", "eigenoptions", "successor_options", "contrastive", "soft_q", "dsaa")


def default_config(name: str, task: str):
    """The config `make_method` uses when none is given (None for methods without one)."""
    check_method(name)
    if name == "dsaa":
        return DSAAConfig.for_task(task)
    if name == "soft_q":
        return SoftQAgentConfig.for_task(task)
    if name == "contrastive":
        return replace(ContrastiveConfig(), agent=SoftQAgentConfig.for_task(task))
    if name == "eigenoptions":
        return EigenoptionsConfig()
    if name == "successor_options":
        return SuccessorOptionsConfig()
    return None


def check_method(name: str) -> str:
    if name not in METHODS:
        raise ValueError(f"unknown method {name!r}; valid methods: {', '.join(METHODS)}")
    return name


def make_method(name: str, task: str, obs_space, n_actions: int, seed: int, config=None) -> Method:
    """A fresh, untrained method for `task`."""
    config = default_config(name, task) if config is None else config
    if name == "random":
        return RandomAgent(obs_space, n_actions, seed)
    if name == "dsaa":
        agent_class = DSAAGoalAgent if task.startswith("fourrooms") else DSAARewardAgent
        return agent_class(obs_space, n_actions, config, seed)
    classes = {"eigenoptions": Eigenoptions, "successor_options": SuccessorOptions, "contrastive": Contrastive,
               "soft_q": SoftQAgent}
    return classes[name](obs_space, n_actions, seed, config)

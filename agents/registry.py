"""The method table: `make_method("eigenoptions", task, obs_space, n_actions, seed)`.

Every method implements `agents.base.Method`: `pretrain(dataset)` then `solve(env, n_episodes,
reset_options, seed)`, and is built as `Class(obs_space, n_actions, seed, config)` (a method without a
config, random, as `Class(obs_space, n_actions, seed)`). Configs default to the paper's values for the
task (`for_task`); pass `config` to override.

Your own method joins the table in one of three ways, and is then run, stored and compared like the
built-in ones (`python -m eval.run --methods NAME`):

- `package.module:Class` as its name: the module is imported (from the working directory too) and the
  class is the method; its config is `Class.config_class.for_task(task)` (or `Class.config_class()`)
  where it declares a `config_class`, else none.
- an entry point in the group `dsaa_bench.methods` of an installed package, `name = "pkg.mod:Class"`.
- `register_method(name, method_class, default_config)` from a script, at module level, so that the
  worker processes (which re-import the script) register it too.

A method's identity in the results store is its config hash: for a method of your own that hash also
covers its `version` attribute or, where it has none, the source of the file that defines it, so that
changed code never resumes (and silently reuses) runs of the old code (`method_identity`).
"""

from __future__ import annotations

import hashlib
import importlib
import inspect
from dataclasses import dataclass, replace
from importlib import metadata
from typing import Callable

import suite
from agents.base import Method
from agents.baselines.contrastive import Contrastive, ContrastiveConfig
from agents.baselines.eigenoptions import Eigenoptions, EigenoptionsConfig
from agents.baselines.flat_soft_q import AuthorsSoftQAgent, SoftQAgent, SoftQAgentConfig, authors_config
from agents.baselines.random import RandomAgent
from agents.baselines.successor_options import SuccessorOptions, SuccessorOptionsConfig
from agents.dsaa.agent import DSAAConfig, DSAAGoalAgent
from agents.dsaa.reward_agent import DSAARewardAgent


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
    # the authors' Figure 7e baseline: one update per episode (agents.baselines.flat_soft_q.authors_config)
    "soft_q_authors": MethodEntry(lambda task: AuthorsSoftQAgent, authors_config),
    # goal reaching plans to the goal's abstract state; reward maximization learns SMDP values over the graph
    "dsaa": MethodEntry(lambda task: DSAAGoalAgent if suite.is_goal_task(task) else DSAARewardAgent,
                        DSAAConfig.for_task),
}

#: the built-in methods, in the order tables list them (methods of your own come after them)
METHODS: tuple[str, ...] = tuple(_TABLE)
ENTRY_POINT_GROUP = "dsaa_bench.methods"


def _declared_config(method_class: type) -> Callable[[str], object]:
    """A plug-in's config: its `config_class`'s `for_task(task)` (or its defaults), or none."""
    config_class = getattr(method_class, "config_class", None)
    if config_class is None:
        return _no_config
    if hasattr(config_class, "for_task"):
        return config_class.for_task
    return lambda task: config_class()


def register_method(name: str, method_class: type[Method] | Callable[[str], type[Method]],
                    default_config: Callable[[str], object] | None = None) -> str:
    """Adds a method to the table: `method_class` is a `Method` subclass (or a function of the task that
    returns one); `default_config(task)` its config (default: its `config_class`, see above)."""
    if name in METHODS:
        raise ValueError(f"{name!r} is a built-in method; register yours under another name")
    if inspect.isclass(method_class):
        if not issubclass(method_class, Method):
            raise ValueError(f"{name}: {method_class.__qualname__} is not an agents.base.Method subclass")
        classes, config = (lambda task: method_class), default_config or _declared_config(method_class)
    elif callable(method_class):
        classes, config = method_class, default_config or _no_config
    else:
        raise ValueError(f"{name}: expected a Method subclass or a function of the task, got {method_class!r}")
    _TABLE[name] = MethodEntry(classes, config)
    return name


def _import_class(name: str, target: str) -> type:
    module_name, _, attribute = target.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as error:
        raise ValueError(f"method {name!r}: cannot import {module_name!r} ({error}); a method of your own is "
                         "package.module:Class, importable from the working directory") from error
    if not hasattr(module, attribute):
        raise ValueError(f"method {name!r}: {module_name} has no {attribute!r}")
    return getattr(module, attribute)


def _entry_points() -> dict[str, str]:
    return {point.name: point.value for point in metadata.entry_points(group=ENTRY_POINT_GROUP)}


def check_method(name: str) -> str:
    """The name, once its method is in the table (a `module:Class` or an entry point is loaded here)."""
    if name in _TABLE:
        return name
    points = _entry_points()
    if name in points:
        register_method(name, _import_class(name, points[name]))
        return name
    if ":" in name:
        register_method(name, _import_class(name, name))
        return name
    plugins = sorted(set(_TABLE) - set(METHODS)) + sorted(set(points) - set(_TABLE))
    raise ValueError(f"unknown method {name!r}; valid methods: {', '.join(METHODS + tuple(plugins))}, or a method "
                     "of your own as package.module:Class")


def method_identity(name: str, task: str) -> dict:
    """What, beyond its config, identifies a method's code in the store: nothing for the built-in methods
    (their configs and the package's version do), a plug-in's `version` or else its source file's hash."""
    if name in METHODS:
        return {}
    method_class = _TABLE[check_method(name)].method_class(task)
    version = getattr(method_class, "version", None)
    if version is not None:
        return {"version": str(version)}
    try:
        source = inspect.getsource(inspect.getmodule(method_class))
    except (OSError, TypeError):  # defined in an interactive session: no file to hash
        return {"version": None}
    return {"source_sha256": hashlib.sha256(source.encode()).hexdigest()[:16]}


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

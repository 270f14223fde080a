"""The task table, `make` (Gymnasium), `load` (dm_env) and Gymnasium registration."""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field

import gymnasium

from suite.arm import AUTHORS_CODE_LINES, Arm2DEnv, Arm10Env
from suite.fourrooms import FourRoomsEnv
from suite.fourrooms_grid import FourRoomsGridEnv


DOMAINS = ("maze", "arm")
OBJECTIVES = ("goal", "reward")


@dataclass(frozen=True)
class TaskSpec:
    env_class: type
    gym_id: str
    domain: str  # "maze": FourRooms' cells and rooms; "arm": joint angles and a ball
    objective: str  # "goal": reach a goal given at reset (diffusion time); "reward": maximize the task reward
    fixed: dict = field(default_factory=dict)  # arguments the task name decides


_SPECS: dict[str, TaskSpec] = {
    "fourrooms_grid": TaskSpec(FourRoomsGridEnv, "dsaa/FourRoomsGrid-v0", "maze", "goal"),
    "fourrooms": TaskSpec(FourRoomsEnv, "dsaa/FourRooms-v0", "maze", "goal"),
    "arm2d_easy": TaskSpec(Arm2DEnv, "dsaa/Arm2D-Easy-v0", "arm", "reward", {"difficulty": "easy"}),
    "arm2d_hard": TaskSpec(Arm2DEnv, "dsaa/Arm2D-Hard-v0", "arm", "reward", {"difficulty": "hard"}),
    # the lines of the authors' configs, which made the paper's Figure 7e (suite.arm.AUTHORS_CODE_LINES)
    "arm2d_easy_code": TaskSpec(Arm2DEnv, "dsaa/Arm2D-EasyCode-v0", "arm", "reward",
                                {"difficulty": "easy", "line": AUTHORS_CODE_LINES["easy"]}),
    "arm2d_hard_code": TaskSpec(Arm2DEnv, "dsaa/Arm2D-HardCode-v0", "arm", "reward",
                                {"difficulty": "hard", "line": AUTHORS_CODE_LINES["hard"]}),
    "arm10_easy": TaskSpec(Arm10Env, "dsaa/Arm10-Easy-v0", "arm", "reward", {"difficulty": "easy"}),
    "arm10_hard": TaskSpec(Arm10Env, "dsaa/Arm10-Hard-v0", "arm", "reward", {"difficulty": "hard"}),
}

#: Every task name, in a fixed order.
TASKS: tuple[str, ...] = tuple(_SPECS)


def _spec(task: str) -> TaskSpec:
    if task not in _SPECS:
        raise ValueError(f"unknown task {task!r}; valid tasks: {', '.join(TASKS)}")
    return _SPECS[task]


def gym_id(task: str) -> str:
    """The Gymnasium id of a task, e.g. 'dsaa/Arm2D-Hard-v0'."""
    return _spec(task).gym_id


def domain(task: str) -> str:
    """'maze' (FourRooms: cells, rooms) or 'arm' (joint angles and a ball)."""
    return _spec(task).domain


def is_goal_task(task: str) -> bool:
    """Goal reaching (a goal given at reset, scored by diffusion time), not reward maximization."""
    return _spec(task).objective == "goal"


def valid_kwargs(task: str) -> tuple[str, ...]:
    """The keyword arguments `make(task, ...)` accepts."""
    spec = _spec(task)
    names = inspect.signature(spec.env_class.__init__).parameters
    return tuple(name for name in names if name != "self" and name not in spec.fixed)


def make(task: str, **kwargs) -> gymnasium.Env:
    """A new gymnasium.Env for `task`; kwargs as in the env class's Arguments table."""
    spec = _spec(task)
    unknown = sorted(set(kwargs) - set(valid_kwargs(task)))
    if unknown:
        fixed = [name for name in unknown if name in spec.fixed]
        detail = f" ({', '.join(fixed)} is fixed by the task name)" if fixed else ""
        raise ValueError(
            f"unknown argument(s) {', '.join(map(repr, unknown))} for task {task!r}{detail}; "
            f"valid arguments: {', '.join(valid_kwargs(task))}"
        )
    return spec.env_class(**spec.fixed, **kwargs)


def load(task: str, seed: int | None = None, **kwargs):
    """A dm_env.Environment for `task`: the first reset is seeded with `seed`, later ones go on from it."""
    from suite.dm_env_adapter import DmEnvAdapter

    return DmEnvAdapter(make(task, **kwargs), seed=seed)


def _register() -> None:
    for task, spec in _SPECS.items():
        if spec.gym_id not in gymnasium.registry:
            # No max_episode_steps here: every env enforces its own time limit
            # (max_episode_steps argument), so all three routes truncate alike.
            gymnasium.register(id=spec.gym_id, entry_point="suite.registry:make", kwargs={"task": task})


_register()

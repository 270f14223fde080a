"""Budgets (`--preset quick|paper`), protocols (`--protocol fair|paper`) and default methods per task.

`paper` is the paper's budgets; `quick` shrinks data, training, seeds, tasks and episodes so that any task
finishes within 10 minutes on 2 CPU cores (bench/eval_quick.py measures it). A quick result is a smoke
test of the pipeline, not a result: `eval.run` says so in its output and the leaderboard records the preset.
"""

from __future__ import annotations

import functools
from dataclasses import asdict, dataclass, field, replace

import numpy as np

import suite
from agents.common.explore import collect
from agents.registry import default_config

PRESETS = ("quick", "paper")
PROTOCOLS = ("fair", "paper")


@dataclass(frozen=True)
class Budget:
    reward_free_steps: int  # the reward-free data every method gets (the same data)
    n_seeds: int  # pretraining seeds
    n_tasks: int  # goal-reaching tasks (start, goal) per seed; 1 for reward maximization
    n_episodes: int  # online episodes per task (goal reaching: the diffusion-time cap)
    episode_steps: int  # the time limit of an online episode
    training_scale: float = 1.0  # quick: the fraction of every method's training updates
    # iterative DSAA (the paper's Arm2D): after the uniform data, each iteration's options explore for the
    # next `reward_free_steps`; 1 = no iteration. Other methods get the uniform data of the first iteration.
    exploration_iterations: int = 1
    # the authors' stopping rule (eval.metrics.threshold_met): a run ends once more than 10 episodes ran and
    # the success rate of the last 10 is above this; n_episodes is then the cap. None: every episode runs.
    # (Added after results were stored: a budget without it hashes as before, eval.runner.config_json.)
    stop_threshold: float | None = field(default=None, metadata={"omit_at_default": True})
    # quick on the arms: the fraction of the online update rates (soft Q's updates per step, DSAA's options'
    # online updates per step), which `training_scale` leaves alone (an added field, like stop_threshold)
    online_update_scale: float = field(default=1.0, metadata={"omit_at_default": True})

    @property
    def online_steps(self) -> int:
        """The most environment steps a run takes online (its episodes at their time limit)."""
        return self.n_episodes * self.episode_steps


def is_goal_task(task: str) -> bool:
    return suite.is_goal_task(task)


def default_methods(task: str, protocol: str = "fair") -> tuple[str, ...]:
    if is_goal_task(task):
        return ("random", "eigenoptions", "successor_options", "contrastive", "dsaa")
    # the paper compares DSAA with soft Q only; random actions are the floor both must beat. The paper
    # protocol adds soft Q as the authors ran it (one update per episode) beside this project's
    if protocol == "paper":
        return ("random", "soft_q_authors", "soft_q", "dsaa")
    return ("random", "soft_q", "dsaa")


#: the quick preset runs the paper-text Arm2D tasks on the authors' lines (suite.arm.AUTHORS_CODE_LINES): at the
#: text's lines a quick run's 20 episodes rarely reach the reward, so it showed no learning (the quickstart
#: archive of 0.2.3 holds such a run); `eval.run` says which task ran. `--preset paper` runs the task as named.
QUICK_TASKS = {"arm2d_easy": "arm2d_easy_code", "arm2d_hard": "arm2d_hard_code"}


def task_run(task: str, preset: str) -> str:
    """The task a run of `task` under `preset` uses: the quick preset's QUICK_TASKS, else `task` itself."""
    return QUICK_TASKS.get(task, task) if preset == "quick" else task


def task_line(task: str) -> float:
    """An arm task's line (the height the ball must go below), as its env sets it."""
    env = suite.make(task)
    try:
        return env.unwrapped.task_line
    finally:
        env.close()


def budget(task: str, preset: str, protocol: str) -> Budget:
    if is_goal_task(task):
        if preset == "paper":
            # 200k reward-free steps, 30 goals, up to 100 episodes of 200 steps (the paper's Table 1); the
            # authors used one pretraining seed, the fair protocol uses 5
            return Budget(200_000, 1 if protocol == "paper" else 5, 30, 100, 200)
        return Budget(50_000 if task == "fourrooms_grid" else 20_000, 2, 4, 20, 200, training_scale=0.3)
    # the arms: no reward-free data; every method learns from the reward from its first step, for the same
    # number of 5000-step episodes (the paper's Arm2D episode). DSAA's own iterations (100k steps each, its
    # first of uniform random actions) run inside those episodes, as in the authors' loop.
    if preset == "paper":
        # 200 episodes (1M steps): the authors' DSAA ran 10 iterations of 20 episodes at most. The paper
        # protocol stops a run by the authors' rule (success rate of the last 10 episodes above 0.7), so
        # 200 is its cap; the fair protocol runs every episode, no early stop.
        return Budget(0, 10, 1, 200, 5000, stop_threshold=AUTHORS_STOP if protocol == "paper" else None)
    # quick: 2 seeds of 20 episodes on a 10% training schedule and half the online update rates, DSAA
    # retraining every 5 episodes (QUICK_ITERATION_STEPS); a pipeline check, not a result (eval.run says so).
    # The online updates are most of an arm run's time: at the methods' own rates the main command took over
    # its 10 minutes on the slower of this VM's two CPU kinds (docs/performance.md, 2026-12-23)
    return Budget(0, 2, 1, QUICK_EPISODES, 5000, training_scale=0.1, online_update_scale=QUICK_ONLINE_UPDATES,
                  stop_threshold=AUTHORS_STOP if protocol == "paper" else None)


#: the authors' stopping threshold for DSAA (their config's success_threshold; their soft Q used 0.75)
AUTHORS_STOP = 0.7
QUICK_EPISODES = 20
QUICK_ITERATION_STEPS = 25_000
QUICK_ONLINE_UPDATES = 0.5  # the quick arms' fraction of the online update rates (Budget.online_update_scale)
ONLINE_RATES = ("updates_per_step", "option_updates_per_step")  # the config fields online_update_scale scales

#: the arms' budget before 2026-12-19: 10 iterations of 100k reward-free exploration steps, then 20
#: online episodes; the legacy arm archives were made with it (eval/check_iterations.py retrains them)
PRETRAINED_ARMS = Budget(100_000, 10, 1, 20, 5000, exploration_iterations=10)


def scaled_config(name: str, task: str, scale: float, online_scale: float = 1.0):
    """The method's default config with every training-update count multiplied by `scale` (and DSAA's
    online iterations shortened to QUICK_ITERATION_STEPS, so that a quick run retrains more than once), and
    its online update rates (soft Q's updates per step, DSAA's options' online updates per step) multiplied
    by `online_scale`. The quick arms halve those rates rather than cut them to `scale`: an online learner at
    a tenth of its rate found no reward in the quick preset's episodes on the arms; at half it still learns
    within them on some seeds (the README's quickstart table shows which)."""
    return scaled(default_config(name, task), scale, online_scale)


def scaled(config, scale: float, online_scale: float = 1.0):
    """`config` (a config dataclass or None) with its training-update counts and online update rates scaled
    (see scaled_config)."""
    if config is None or (scale == 1.0 and online_scale == 1.0):
        return config

    def shrink(obj):
        changes = {}
        for key, value in asdict(obj).items():
            field_value = getattr(obj, key)
            if key in ("n_updates", "sf_updates") and isinstance(value, int):
                changes[key] = max(50, int(value * scale)) if scale != 1.0 else value
            elif key == "iteration_steps" and value and scale != 1.0:
                changes[key] = min(value, QUICK_ITERATION_STEPS)
            elif key in ONLINE_RATES:
                changes[key] = value * online_scale
            elif hasattr(field_value, "__dataclass_fields__"):
                changes[key] = shrink(field_value)
        return replace(obj, **changes)

    return shrink(config)


def goal_tasks(task: str, protocol: str, n_tasks: int) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """(start, goal) cells, the same for every method and seed (computed once per arguments: the authors'
    protocol walks 200k steps to draw its goals).

    paper: start (2, 2), goals drawn from the cells of a 200k-step reward-free walk (seed 0, as the
    authors: a goal is the cell of a uniformly drawn step of the walk, never the start).
    fair: start and goal drawn uniformly from all free cells (distinct), from a fixed generator.
    """
    return list(_goal_tasks(task, protocol, n_tasks))


@functools.lru_cache(maxsize=None)
def _goal_tasks(task: str, protocol: str, n_tasks: int) -> tuple[tuple[tuple[int, int], tuple[int, int]], ...]:
    """goal_tasks, as a tuple (cached, so immutable)."""
    env_layout = suite.make(task).unwrapped.layout
    rng = np.random.default_rng(20_231_214)  # fixed: every method and seed sees the same tasks
    if protocol == "paper":
        walk = collect("fourrooms_grid", "uniform", n_steps=200_000, seed=0).next_cells
        walk = walk[np.any(walk != (2, 2), axis=1)]
        picks = walk[rng.integers(len(walk), size=n_tasks)]
        return tuple(((2, 2), (int(r), int(c))) for r, c in picks)
    cells = env_layout.free_cells
    pairs = []
    for _ in range(n_tasks):
        start, goal = rng.choice(len(cells), size=2, replace=False)
        pairs.append((tuple(cells[int(start)]), tuple(cells[int(goal)])))
    return tuple(pairs)

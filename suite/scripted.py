"""Hand-written policies: a uniform random one, and scripted ones that solve each task.

The scripted policies show that the tasks can be solved as specified (tests and
the demo use them); they read the env's state, so they are no baselines.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from suite.arm import _ArmEnv
from suite.fourrooms import FourRoomsEnv
from suite.fourrooms_grid import FourRoomsGridEnv
from suite.layout import MOVES, Cell, Layout


class RandomPolicy:
    """Uniform random actions from the env's action space, seeded."""

    def __init__(self, env, seed: int | None = None):
        self.action_space = env.action_space
        self.action_space.seed(seed)

    def __call__(self, obs, info) -> object:
        return self.action_space.sample()


def distances_to(layout: Layout, goal: Cell) -> np.ndarray:
    """Grid distance from every cell to `goal` (inf on walls and unreachable cells), by breadth-first search."""
    distance = np.full(layout.shape, np.inf)
    distance[goal] = 0
    queue = deque([goal])
    while queue:
        cell = queue.popleft()
        for action in range(len(MOVES)):  # moves are reversible, so neighbours of cell are one step nearer to it
            nxt = layout.step(cell, action)
            if distance[nxt] == np.inf:
                distance[nxt] = distance[cell] + 1
                queue.append(nxt)
    return distance


def greedy_action(layout: Layout, distance: np.ndarray, cell: Cell) -> int:
    """The first action that brings `cell` one step nearer (on `distance` from distances_to)."""
    return int(np.argmin([distance[layout.step(cell, action)] for action in range(len(MOVES))]))


def shortest_path_actions(layout: Layout, start: Cell, goal: Cell) -> list[int]:
    """The actions of a shortest grid path from start to goal."""
    distance = distances_to(layout, goal)
    if distance[start] == np.inf:
        raise ValueError(f"goal {goal} is unreachable from {start}")
    actions, cell = [], start
    while cell != goal:
        actions.append(greedy_action(layout, distance, cell))
        cell = layout.step(cell, actions[-1])
    return actions


class MazeShortestPathPolicy:
    """Walks a shortest path to the goal on either FourRooms task (from the cell the agent is in)."""

    def __init__(self, env):
        self.env = env.unwrapped
        self._distance: dict[Cell, np.ndarray] = {}

    def __call__(self, obs, info) -> int:
        env = self.env
        if env.goal is None or env.cell == env.goal:
            return 0
        if env.goal not in self._distance:
            self._distance[env.goal] = distances_to(env.layout, env.goal)
        return greedy_action(env.layout, self._distance[env.goal], env.cell)


class ArmSweepPolicy:
    """Folds the arm, swings it past the ball, stretches it out above the ball and sweeps it down.

    Stages of joint targets (degrees), each reached one degree per step:
    1. joint 1 to -90 (the stretched arm points down, away from the ball);
    2. fold joints a and b to +90 (a U shape that fits inside the ball's distance);
    3. joint 1 to +90, swinging the folded arm past the ball on its inner side;
    4. unfold b, then a (the arm stretches straight up, left of the ball);
    5. joint 1 back to -90: the arm sweeps clockwise and pushes the ball down.
    a and b split the arm in thirds: joints 2 and 3 of Arm2D, 4 and 8 of Arm10.
    """

    def __init__(self, env):
        arm = env.unwrapped
        if not isinstance(arm, _ArmEnv):
            raise ValueError(f"ArmSweepPolicy needs an arm task, got {type(arm).__name__}")
        self.env = arm
        n = arm.n_joints
        a, b = n // 3, n - n // 3
        self.stages = [[(0, -90)], [(a, 90), (b, 90)], [(0, 90)], [(b, 0)], [(a, 0)], [(0, -90)]]
        self._stage = 0

    def __call__(self, obs, info) -> int:
        if self.env.elapsed_steps == 0:  # a new episode starts from the first stage
            self._stage = 0
        targets = self.env.targets
        while self._stage < len(self.stages):
            for joint, target in self.stages[self._stage]:
                if targets[joint] != target:
                    return 2 * joint + (0 if target > targets[joint] else 1)
            self._stage += 1
        return 1  # sweep finished; keep pressing joint 1 down (refused at its limit)


def scripted_policy(env):
    """The scripted policy that solves `env`'s task."""
    base = env.unwrapped
    if isinstance(base, _ArmEnv):
        return ArmSweepPolicy(env)
    if isinstance(base, (FourRoomsGridEnv, FourRoomsEnv)) and not getattr(base, "continuous", False):
        return MazeShortestPathPolicy(env)
    raise ValueError(f"no scripted policy for {type(base).__name__} (continuous control has none)")


POLICIES = ("random", "scripted")


def make_policy(name: str, env, seed: int | None = None):
    if name == "random":
        return RandomPolicy(env, seed)
    if name == "scripted":
        return scripted_policy(env)
    raise ValueError(f"unknown policy {name!r}; valid policies: {', '.join(POLICIES)}")

"""Exploration datasets: reward-free transitions from the exploration policies of the paper's Figure 5.

- `uniform`: uniform random actions (the paper's Table 1 data: one walk from (2, 2), no resets).
- `expert`: on FourRooms, walks a shortest path to the bottom-right corner (17, 17), with probability
  `EXPERT_EPSILON` of a random action; on arriving, it restarts from a uniformly drawn free cell.
- `options`: on FourRooms, random actions plus two options that leave the first room (top-left),
  one through each of its doors; in that room an option starts with probability `OPTION_PROBABILITY`
  per step and runs until the agent is through its door.
- `noisy`: uniform random actions on `fourrooms_grid`, with one random bit per visit appended to the
  observation (so that two visits of a cell look different).

Saved as `.npz` with JSON metadata (task, env id, versions, seed, policy) and loaded back with checks.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path

import mujoco
import numpy as np
from gymnasium import spaces

import suite
from suite.scripted import distances_to, greedy_action

DATASETS = ("uniform", "expert", "options", "noisy")
MAZE_ONLY = ("expert", "options")
EXPERT_CORNER = (17, 17)
EXPERT_EPSILON = 0.1
OPTION_PROBABILITY = 0.1
# The first room's two doors, and the cell just beyond each: an option ends there.
FIRST_ROOM_EXITS = (((4, 9), (4, 10)), ((9, 4), (10, 4)))
_ARRAYS = ("obs", "actions", "next_obs", "terminated", "cells", "next_cells")


@dataclass
class TransitionDataset:
    """Transitions (x, a, x', terminated) with the agent's cell before and after ((-1, -1) without cells)."""

    obs: np.ndarray
    actions: np.ndarray
    next_obs: np.ndarray
    terminated: np.ndarray
    cells: np.ndarray
    next_cells: np.ndarray
    meta: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.obs)

    @property
    def obs_space(self) -> spaces.Box:
        space = self.meta["obs_space"]
        dtype = np.dtype(space["dtype"])
        return spaces.Box(np.array(space["low"], dtype), np.array(space["high"], dtype), dtype=dtype)

    def save(self, path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(path, meta=np.array(json.dumps(self.meta)), **{k: getattr(self, k) for k in _ARRAYS})
        return path

    @classmethod
    def load(cls, path) -> "TransitionDataset":
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as archive:
                missing = [k for k in (*_ARRAYS, "meta") if k not in archive.files]
                if missing:
                    raise ValueError(f"{path} is not a dsaa-bench dataset: missing {', '.join(missing)}")
                arrays = {k: archive[k] for k in _ARRAYS}
                meta = json.loads(str(archive["meta"]))
        except (OSError, EOFError, json.JSONDecodeError) as error:
            raise ValueError(f"cannot read dataset {path}: {error}") from error
        except Exception as error:  # zipfile/numpy errors of a truncated file
            if isinstance(error, ValueError) and "dsaa-bench" in str(error):
                raise
            raise ValueError(f"cannot read dataset {path} (corrupt or truncated?): {error}") from error
        lengths = {k: len(v) for k, v in arrays.items()}
        if len(set(lengths.values())) != 1:
            raise ValueError(f"dataset {path} is inconsistent: array lengths {lengths}")
        return cls(**arrays, meta=meta)


def _space_json(space: spaces.Box) -> dict:
    return {"low": space.low.tolist(), "high": space.high.tolist(), "dtype": str(space.dtype),
            "shape": list(space.shape)}


def dataset_meta(task: str, policy: str, n_steps: int, seed: int, obs_type: str, obs_space: spaces.Box) -> dict:
    """The metadata every dataset carries: what made it, with which versions."""
    return {
        "task": task,
        "env_id": suite.gym_id(task),
        "dsaa_bench_version": metadata.version("dsaa-bench"),
        "mujoco_version": mujoco.__version__,
        "seed": seed,
        "policy": policy,
        "obs_type": obs_type,
        "n_steps": n_steps,
        "obs_space": _space_json(obs_space),
    }


def collect(
    task: str,
    dataset: str = "uniform",
    n_steps: int = 200_000,
    seed: int = 0,
    obs_type: str = "proprio",
    start: tuple[int, int] | None = (2, 2),
    episode_steps: int | None = None,
) -> TransitionDataset:
    """Runs an exploration policy for `n_steps` reward-free steps and returns its transitions.

    FourRooms tasks start at `start` ((2, 2) as the paper; None draws it from the seed) and, unless
    `episode_steps` says otherwise, never reset; arms reset every 5000 steps (their episode length).
    """
    if dataset not in DATASETS:
        raise ValueError(f"unknown dataset {dataset!r}; valid datasets: {', '.join(DATASETS)}")
    maze = suite.domain(task) == "maze"
    if dataset in MAZE_ONLY and not maze:
        raise ValueError(f"dataset {dataset!r} needs a FourRooms task, got {task!r}")
    if dataset == "noisy" and (task != "fourrooms_grid" or obs_type != "proprio"):
        raise ValueError("dataset 'noisy' is defined for task 'fourrooms_grid' with obs_type 'proprio'")
    if obs_type not in ("proprio", "pixels"):
        raise ValueError(f"datasets hold 'proprio' or 'pixels' observations, got obs_type {obs_type!r}")
    if episode_steps is None:
        episode_steps = n_steps if maze else 5000
    env = suite.make(task, obs_type=obs_type, max_episode_steps=episode_steps, terminate_on_success=False)
    base = env.unwrapped
    rng = np.random.default_rng(seed)
    n_actions = int(env.action_space.n)
    reset_options = {"goal": None, **({"start": start} if start is not None else {})} if maze else None
    corner = distances_to(base.layout, EXPERT_CORNER) if dataset == "expert" else None
    exits = [distances_to(base.layout, beyond) for _door, beyond in FIRST_ROOM_EXITS] if dataset == "options" else []

    obs_list, next_list, actions, terminated, cells, next_cells = [], [], [], [], [], []
    obs, _ = env.reset(seed=seed, options=reset_options)
    option = None  # the running option's distance field (dataset "options")
    for _ in range(n_steps):
        cell = base.cell if maze else (-1, -1)
        if dataset == "expert" and rng.random() >= EXPERT_EPSILON:
            action = greedy_action(base.layout, corner, cell)
        elif dataset == "options":
            if option is None and base.room_of(cell) == 0 and rng.random() < OPTION_PROBABILITY:
                option = exits[int(rng.integers(len(exits)))]
            action = greedy_action(base.layout, option, cell) if option is not None else int(rng.integers(n_actions))
        else:
            action = int(rng.integers(n_actions))
        next_obs, _, term, trunc, _ = env.step(action)
        next_cell = base.cell if maze else (-1, -1)
        if option is not None and option[next_cell] == 0:
            option = None
        obs_list.append(obs)
        next_list.append(next_obs)
        actions.append(action)
        terminated.append(term)
        cells.append(cell)
        next_cells.append(next_cell)
        obs = next_obs
        if dataset == "expert" and next_cell == EXPERT_CORNER:  # arrived: restart from anywhere
            options = {"goal": None, "start": base.layout.free_cells[int(rng.integers(len(base.layout.free_cells)))]}
            obs, _ = env.reset(options=options)
        elif term or trunc:
            obs, _ = env.reset(options=reset_options)

    obs_array, next_array = np.asarray(obs_list), np.asarray(next_list)
    space = env.observation_space
    if dataset == "noisy":
        # A fresh bit on every visit: step t sees bit t, and its next observation (the visit at t + 1) bit t + 1.
        bits = rng.integers(2, size=(n_steps + 1, 1)).astype(np.float32)
        obs_array = np.concatenate([obs_array, bits[:-1]], axis=1)
        next_array = np.concatenate([next_array, bits[1:]], axis=1)
        space = spaces.Box(np.append(space.low, 0.0).astype(np.float32), np.append(space.high, 1.0).astype(np.float32))
    meta = dataset_meta(task, dataset, n_steps, seed, obs_type, space)
    meta.update(start=start, episode_steps=episode_steps,
                policy_params={"expert": {"corner": EXPERT_CORNER, "epsilon": EXPERT_EPSILON},
                               "options": {"probability": OPTION_PROBABILITY}}.get(dataset, {}))
    return TransitionDataset(
        obs=obs_array, actions=np.asarray(actions, np.int64), next_obs=next_array,
        terminated=np.asarray(terminated, bool), cells=np.asarray(cells, np.int64),
        next_cells=np.asarray(next_cells, np.int64), meta=meta,
    )

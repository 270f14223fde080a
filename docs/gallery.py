"""Draws docs/img/tasks.png, the README's picture of the tasks.

    python docs/gallery.py

Left to right: fourrooms_grid (agent red, goal green), fourrooms (the point mass
halfway along a scripted shortest path), arm2d_hard and arm10_hard at the step
the scripted sweep pushes the ball below the line (green: easy line y = 11,
red: hard line y = 9). Offscreen renders at 240x240, seed 0.
"""

from __future__ import annotations

from pathlib import Path

import imageio.v3 as iio
import numpy as np

import suite
from suite.scripted import scripted_policy

SIZE = 240
OUT = Path(__file__).parent / "img" / "tasks.png"


def frame_after(task: str, steps: int | None, options=None, **kwargs) -> np.ndarray:
    """The render after `steps` scripted steps, or at the first success when steps is None."""
    env = suite.make(task, render_mode="rgb_array", **kwargs)
    policy = scripted_policy(env)
    obs, info = env.reset(seed=0, options=options)
    for _ in range(steps if steps is not None else 10_000):
        obs, _, terminated, _, info = env.step(policy(obs, info))
        if terminated:
            break
    return env.render()


def main() -> None:
    maze = {"start": (2, 2), "goal": (15, 14)}
    grid = frame_after("fourrooms_grid", 0, maze)
    nearest = np.arange(SIZE) * grid.shape[0] // SIZE  # nearest-neighbour resize to SIZE
    grid = grid[nearest][:, nearest]
    panels = [
        grid,
        frame_after("fourrooms", 12, maze, render_size=SIZE),
        frame_after("arm2d_hard", None, render_size=SIZE),
        frame_after("arm10_hard", None, render_size=SIZE),
    ]
    gap = np.full((SIZE, 6, 3), 255, np.uint8)
    row = np.concatenate([part for panel in panels for part in (panel, gap)][:-1], axis=1)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    iio.imwrite(OUT, row)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()

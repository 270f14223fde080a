"""FourRoomsGrid: the DSAA paper's discrete 19x19 FourRooms (no physics)."""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from suite._base import TaskEnv, check_choice
from suite._maze import MazeMixin, draw_start_and_goal
from suite.layout import ACTION_NAMES, LAYOUTS, Cell, get_layout

_CELL_PX = 16  # render(): pixels per grid cell
_COLORS = {  # render() palette, RGB
    "floor": (235, 235, 225),
    "wall": (60, 60, 70),
    "goal": (60, 170, 80),
    "agent": (210, 50, 40),
}


class FourRoomsGridEnv(MazeMixin, TaskEnv):
    """
    ## Description
    The discrete FourRooms of the DSAA paper (Sutton, Precup and Singh's layout
    at 19x19 cells including the outer walls): inner walls on row 9 and column
    9, doors at (9, 4), (9, 14), (4, 9) and (14, 9), four 8x8 rooms and 260 free
    cells. The agent moves one cell per action; a goal cell gives the sparse
    reward. `layout="tworooms"` gives the two-room grid of the paper's Figure 1
    (two 8x8 rooms side by side, one door at (4, 9)). There is no physics; the
    point-mass version of the same maze is `FourRoomsEnv`.

    ## Action Space
    `Discrete(4)`:

    | Num | Action | Move (d_row, d_col) |
    |-----|--------|---------------------|
    | 0   | up     | (-1, 0)             |
    | 1   | right  | (0, +1)             |
    | 2   | down   | (+1, 0)             |
    | 3   | left   | (0, -1)             |

    Bumping a wall leaves the agent in place (the authors' code).

    ## Observation Space
    `obs_type="proprio"`: `Box(0, 18, (2,), float32)`, integer valued:

    | Num | Observation | Unit | Min | Max |
    |-----|-------------|------|-----|-----|
    | 0   | row of the agent's cell (0 = top)    | cell | 0 | 18 |
    | 1   | column of the agent's cell (0 = left) | cell | 0 | 18 |

    `obs_type="pixels"`: `Box(0, 255, (19, 19, 1), uint8)`, one pixel (255) on the
    agent and 0 elsewhere (the paper's image input). `obs_type="both"`:
    `Dict(proprio=..., pixels=...)`. With `layout="tworooms"` the grid is 10x19
    (rows 0-9).

    ## Rewards
    1 on reaching the goal cell, else 0. With `terminate_on_success=False` the
    episode goes on and every step spent on the goal earns 1 (the paper's variant).
    A reward-free episode (`goal=None`) always gives 0.

    ## Starting State
    `reset(options={"start": (row, col), "goal": (row, col)})` places both;
    either left out is drawn uniformly from the free cells with the env's seeded
    generator (start first, then a goal different from the start);
    `"goal": None` gives a reward-free episode. The reset `info` holds
    `goal_obs`, the observation the agent would see on the goal (None without a
    goal), and `start` and `goal` cells.

    ## Episode End
    Terminates on reaching the goal (unless `terminate_on_success=False`);
    truncates after `max_episode_steps` steps. `info["success"]` on every step.

    ## Arguments
    | Parameter | Type | Default | Description |
    |-----------|------|---------|-------------|
    | `obs_type` | str | `"proprio"` | `"proprio"`, `"pixels"` or `"both"` |
    | `max_episode_steps` | int | `200` | time limit (the paper's 200) |
    | `terminate_on_success` | bool | `True` | end the episode on the goal |
    | `layout` | str | `"fourrooms"` | `"fourrooms"` or `"tworooms"` |
    | `render_mode` | str or None | `None` | `"rgb_array"`: 16 px per cell |

    ## Version History
    - v0: initial release.
    """

    def __init__(
        self,
        obs_type: str = "proprio",
        max_episode_steps: int = 200,
        terminate_on_success: bool = True,
        layout: str = "fourrooms",
        render_mode: str | None = None,
    ):
        self.layout = get_layout(check_choice("layout", layout, LAYOUTS))
        self.action_space = spaces.Discrete(len(ACTION_NAMES))
        self._cell: Cell = self.layout.free_cells[0]
        self._start: Cell = self._cell
        self._goal: Cell | None = None
        super().__init__(
            obs_type=obs_type,
            max_episode_steps=max_episode_steps,
            terminate_on_success=terminate_on_success,
            render_mode=render_mode,
        )

    # -- observations -------------------------------------------------------------
    def _proprio_space(self):
        rows, cols = self.layout.shape
        return spaces.Box(np.zeros(2, np.float32), np.array([rows - 1, cols - 1], np.float32))

    def _pixels_space(self):
        return spaces.Box(0, 255, (*self.layout.shape, 1), np.uint8)

    def _proprio_at(self, cell: Cell) -> np.ndarray:
        return np.array(cell, dtype=np.float32)

    def _pixels_at(self, cell: Cell) -> np.ndarray:
        image = np.zeros((*self.layout.shape, 1), dtype=np.uint8)
        image[cell[0], cell[1], 0] = 255
        return image

    def observation_at(self, cell) -> object:
        """The observation the agent sees in `cell` (any obs_type)."""
        cell = self.layout.check_free(cell, "cell")
        if self.obs_type == "proprio":
            return self._proprio_at(cell)
        if self.obs_type == "pixels":
            return self._pixels_at(cell)
        return {"proprio": self._proprio_at(cell), "pixels": self._pixels_at(cell)}

    def _proprio(self):
        return self._proprio_at(self._cell)

    def _pixels(self):
        return self._pixels_at(self._cell)

    # -- dynamics -----------------------------------------------------------------
    def _reset_task(self, options):
        self._start, self._goal = draw_start_and_goal(self.layout, self.np_random, options)
        self._cell = self._start
        goal_obs = None if self._goal is None else self.observation_at(self._goal)
        return {"start": self._start, "goal": self._goal, "goal_obs": goal_obs}

    def _apply_action(self, action: int) -> dict:
        self._cell = self.layout.step(self._cell, action)
        return {}

    def _is_success(self) -> bool:
        return self._cell == self._goal

    # -- analysis helpers ---------------------------------------------------------
    @property
    def cell(self) -> Cell:
        """The agent's current cell."""
        return self._cell

    @property
    def goal(self) -> Cell | None:
        return self._goal

    def _cell_of_proprio(self, proprio) -> Cell:
        return (int(round(float(proprio[0]))), int(round(float(proprio[1]))))

    def _cell_of_pixels(self, pixels) -> Cell:
        row, col = np.unravel_index(int(np.argmax(pixels[..., 0])), self.layout.shape)
        return (int(row), int(col))

    def _render_frame(self):
        colors = np.array([_COLORS["floor"], _COLORS["wall"]], dtype=np.uint8)
        image = colors[self.layout.walls.astype(np.int64)]
        if self._goal is not None:
            image[self._goal] = _COLORS["goal"]
        image[self._cell] = _COLORS["agent"]
        return np.kron(image, np.ones((_CELL_PX, _CELL_PX, 1), dtype=np.uint8))

"""What the two FourRooms tasks share: start/goal placement and cell look-ups."""

from __future__ import annotations

import numpy as np

from suite._base import check_options
from suite.layout import Cell, Layout

RESET_OPTIONS = ("start", "goal")


def draw_start_and_goal(layout: Layout, rng: np.random.Generator, options: dict | None) -> tuple[Cell, Cell | None]:
    """Start and goal from reset options; those left out are drawn from `rng`.

    The draw order is fixed (start, then goal) so that a seed gives the same
    pair however the options are combined. `"goal": None` means no goal.
    """
    options = check_options(options, RESET_OPTIONS)
    cells = layout.free_cells
    if "start" in options:
        start = layout.check_free(options["start"], "start")
    else:
        start = cells[int(rng.integers(len(cells)))]
    if "goal" in options:
        goal = None if options["goal"] is None else layout.check_free(options["goal"], "goal")
        if goal == start:
            raise ValueError(f"goal {goal!r} equals start {start!r}; the episode would be solved before it starts")
    else:
        index = int(rng.integers(len(cells) - 1))
        goal = cells[index + (index >= layout.cell_index[start])]  # uniform over cells other than start
    return start, goal


class MazeMixin:
    """`cell_of`, `room_of` and the current goal for the envs built on a `Layout`."""

    layout: Layout
    obs_type: str

    def cell_of(self, obs) -> Cell:
        """The (row, col) cell an observation of this env shows (a Dict uses its proprio part)."""
        if isinstance(obs, dict):
            if "proprio" not in obs:
                raise ValueError(f"cell_of needs a proprio entry in a Dict observation, got keys {sorted(obs)}")
            return self._cell_of_proprio(np.asarray(obs["proprio"]))
        obs = np.asarray(obs)
        if self.obs_type == "pixels":
            return self._cell_of_pixels(obs)
        return self._cell_of_proprio(obs)

    def _cell_of_proprio(self, proprio: np.ndarray) -> Cell:
        raise ValueError(f"{type(self).__name__} cannot locate a cell from this observation")

    def _cell_of_pixels(self, pixels: np.ndarray) -> Cell:
        raise ValueError(
            f"{type(self).__name__}.cell_of cannot read a cell from pixels; "
            "create the env with obs_type='both' and pass the Dict observation"
        )

    def room_of(self, cell) -> int:
        """Room 0-3 (top-left, top-right, bottom-left, bottom-right), or -1 on a door."""
        return self.layout.room_of(cell)

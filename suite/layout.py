"""The FourRooms maze shared by `fourrooms_grid` and the point-mass `fourrooms`.

The layout is the one of the DSAA paper and its authors' code (Sutton, Precup
and Singh's FourRooms at 19x19): outer walls, an inner wall along row 9 and
column 9, and one door in each inner wall segment. Four 8x8 rooms plus four
doors make 260 free cells. Unlike Minigrid's FourRooms the doors never move.

Cells are (row, col) with row 0 at the top. Rooms are numbered
0 = top-left, 1 = top-right, 2 = bottom-left, 3 = bottom-right; doors are -1.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

Cell = tuple[int, int]

SIZE = 19  # source: paper Sec. 5 / reference-facts.md (19x19 including outer walls)
WALL_INDEX = 9  # inner walls on row 9 and column 9
DOORS: tuple[Cell, ...] = ((9, 4), (9, 14), (4, 9), (14, 9))  # source: reference-facts.md

# Actions 0..3 = up, right, down, left (the authors' order), as (d_row, d_col).
MOVES: tuple[Cell, ...] = ((-1, 0), (0, 1), (1, 0), (0, -1))
ACTION_NAMES: tuple[str, ...] = ("up", "right", "down", "left")

LAYOUTS = ("fourrooms", "tworooms")


@dataclass(frozen=True)
class Layout:
    """A wall grid (True = wall) with room labels; the arrays are read-only."""

    name: str
    walls: np.ndarray  # bool [rows, cols]
    doors: tuple[Cell, ...]
    rooms: np.ndarray  # int [rows, cols]: room id, -1 on doors, -2 on walls

    @property
    def shape(self) -> tuple[int, int]:
        return self.walls.shape

    @cached_property
    def free_cells(self) -> tuple[Cell, ...]:
        """Free cells in row-major order (the order every index into them uses)."""
        rows, cols = np.nonzero(~self.walls)
        return tuple((int(r), int(c)) for r, c in zip(rows, cols))

    @cached_property
    def cell_index(self) -> dict[Cell, int]:
        return {cell: i for i, cell in enumerate(self.free_cells)}

    def is_free(self, cell: Cell) -> bool:
        r, c = cell
        return 0 <= r < self.shape[0] and 0 <= c < self.shape[1] and not self.walls[r, c]

    def room_of(self, cell: Cell) -> int:
        """Room id 0-3 (see module docstring), -1 on a door; ValueError on a wall or off-grid."""
        self.check_free(cell, "cell")
        return int(self.rooms[cell])

    def check_free(self, cell, what: str) -> Cell:
        """Validates a user-given (row, col) and returns it as a tuple of ints."""
        try:
            r, c = cell
            if isinstance(r, bool) or isinstance(c, bool) or int(r) != r or int(c) != c:
                raise TypeError
            r, c = int(r), int(c)
        except (TypeError, ValueError):
            raise ValueError(f"{what} must be a (row, col) pair of integers, got {cell!r}") from None
        if not (0 <= r < self.shape[0] and 0 <= c < self.shape[1]):
            raise ValueError(
                f"{what} {cell!r} is outside the {self.shape[0]}x{self.shape[1]} grid; "
                f"rows and cols must be in [0, {self.shape[0] - 1}]"
            )
        if self.walls[r, c]:
            raise ValueError(
                f"{what} {cell!r} is a wall cell of layout {self.name!r}; "
                f"valid cells are the {len(self.free_cells)} free cells (see env.layout.free_cells)"
            )
        return (r, c)

    def step(self, cell: Cell, action: int) -> Cell:
        """Grid move: bumping a wall leaves the agent in place."""
        dr, dc = MOVES[action]
        nxt = (cell[0] + dr, cell[1] + dc)
        return nxt if not self.walls[nxt] else cell


def _build(name: str) -> Layout:
    walls = np.zeros((SIZE, SIZE), dtype=bool)
    walls[[0, -1], :] = True
    walls[:, [0, -1]] = True
    rooms = np.full((SIZE, SIZE), -2, dtype=np.int64)
    if name == "fourrooms":
        walls[WALL_INDEX, :] = True
        walls[:, WALL_INDEX] = True
        doors = DOORS
        top, left = slice(1, WALL_INDEX), slice(1, WALL_INDEX)
        bottom, right = slice(WALL_INDEX + 1, SIZE - 1), slice(WALL_INDEX + 1, SIZE - 1)
        rooms[top, left], rooms[top, right] = 0, 1
        rooms[bottom, left], rooms[bottom, right] = 2, 3
    elif name == "tworooms":
        # Two 8x8 rooms side by side with one door: the paper's Figure 1 grid
        # (10 rows x 19 cols including walls).
        walls = walls[: WALL_INDEX + 1].copy()
        walls[-1, :] = True
        walls[:, WALL_INDEX] = True
        doors = ((4, WALL_INDEX),)
        rooms = rooms[: WALL_INDEX + 1].copy()
        rooms[1:WALL_INDEX, 1:WALL_INDEX] = 0
        rooms[1:WALL_INDEX, WALL_INDEX + 1 : SIZE - 1] = 1
    else:
        raise ValueError(f"unknown layout {name!r}; valid layouts: {', '.join(LAYOUTS)}")
    for door in doors:
        walls[door] = False
        rooms[door] = -1
    walls.setflags(write=False)
    rooms.setflags(write=False)
    return Layout(name=name, walls=walls, doors=doors, rooms=rooms)


_CACHE: dict[str, Layout] = {}


def get_layout(name: str = "fourrooms") -> Layout:
    if name not in _CACHE:
        _CACHE[name] = _build(name)
    return _CACHE[name]

import numpy as np
import pytest

import suite
from suite.layout import DOORS, get_layout


def test_fourrooms_layout_matches_the_paper():
    layout = get_layout("fourrooms")
    assert layout.shape == (19, 19)
    assert len(layout.free_cells) == 260
    assert layout.doors == DOORS == ((9, 4), (9, 14), (4, 9), (14, 9))
    assert layout.walls[0].all() and layout.walls[-1].all() and layout.walls[:, 0].all() and layout.walls[:, -1].all()
    inner = [(9, c) for c in range(19)] + [(r, 9) for r in range(19)]
    assert {cell for cell in inner if not layout.walls[cell]} == set(DOORS)


def test_four_rooms_of_8x8():
    layout = get_layout("fourrooms")
    for room, (rows, cols) in enumerate([(range(1, 9), range(1, 9)), (range(1, 9), range(10, 18)),
                                         (range(10, 18), range(1, 9)), (range(10, 18), range(10, 18))]):
        cells = [c for c in layout.free_cells if layout.room_of(c) == room]
        assert len(cells) == 64
        assert {r for r, _ in cells} == set(rows) and {c for _, c in cells} == set(cols)
    assert [layout.room_of(d) for d in DOORS] == [-1] * 4


def test_env_room_of_agrees_with_layout():
    env = suite.make("fourrooms_grid")
    point_mass = suite.make("fourrooms")
    for cell in env.layout.free_cells:
        assert env.room_of(cell) == point_mass.room_of(cell) == env.layout.rooms[cell]
        for neighbour in (env.layout.step(cell, a) for a in range(4)):  # rooms meet only at doors
            rooms = (env.room_of(cell), env.room_of(neighbour))
            assert rooms[0] == rooms[1] or -1 in rooms


def test_room_of_rejects_walls_and_off_grid():
    env = suite.make("fourrooms_grid")
    with pytest.raises(ValueError, match=r"\(0, 0\) is a wall"):
        env.room_of((0, 0))
    with pytest.raises(ValueError, match="outside the 19x19 grid"):
        env.room_of((19, 3))


def test_two_rooms_layout():
    layout = get_layout("tworooms")
    assert layout.shape == (10, 19) and layout.doors == ((4, 9),)
    assert len(layout.free_cells) == 129
    counts = np.unique(layout.rooms, return_counts=True)
    assert dict(zip(*counts))[0] == dict(zip(*counts))[1] == 64

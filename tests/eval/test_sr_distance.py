"""Figure 1's exact successor representation (eval.sr_distance)."""

import numpy as np
import pytest

from eval.sr_distance import (
    cell_successor_representation,
    distances,
    figure,
    transition_matrix,
    wall_hugging_moves,
    wall_sides,
)
from suite.layout import MOVES, get_layout

TWO_ROOMS = get_layout("tworooms")


def test_wall_hugging_option_keeps_the_wall_on_its_right_and_ends_beside_the_door():
    moves = wall_hugging_moves(TWO_ROOMS)
    assert set(moves) == {cell for cell in TWO_ROOMS.free_cells if wall_sides(TWO_ROOMS, cell)}
    assert moves[(3, 1)] == 2 and moves[(8, 3)] == 1 and moves[(5, 8)] == 0 and moves[(1, 5)] == 3  # W, S, E, N walls
    assert moves[(8, 1)] == 1  # south-west corner: along the bottom wall
    ends = set()
    for start in moves:
        cell = start
        while cell in moves:
            cell = TWO_ROOMS.step(cell, moves[cell])
        ends.add(cell)
    assert ends == {(4, 8), (4, 10)}  # beside the door (4, 9), the only border cells with no wall next to them


def test_exact_sr_without_the_option_is_the_inverse_of_the_grid_random_walk():
    gamma = 0.9
    cells = TWO_ROOMS.free_cells
    P = np.zeros((len(cells), len(cells)))
    for i, cell in enumerate(cells):
        for action in range(len(MOVES)):
            P[i, TWO_ROOMS.cell_index[TWO_ROOMS.step(cell, action)]] += 0.25
    expected = np.linalg.inv(np.eye(len(cells)) - gamma * P)
    np.testing.assert_allclose(cell_successor_representation(TWO_ROOMS, False, gamma), expected, atol=1e-10)


@pytest.mark.parametrize("with_option", [False, True])
def test_exact_sr_is_a_discounted_occupancy(with_option):
    P, states = transition_matrix(TWO_ROOMS, with_option)
    np.testing.assert_allclose(P.sum(axis=1), 1.0)
    psi = cell_successor_representation(TWO_ROOMS, with_option, 0.95)
    np.testing.assert_allclose(psi.sum(axis=1), 1 / (1 - 0.95))  # every step is spent in some cell
    assert (psi >= 0).all() and np.all(np.diag(psi) >= 1)


def test_the_option_shrinks_sr_distances_as_in_figure_1(tmp_path):
    """The paper's caption: distances are significantly smaller with the wall-hugging option."""
    for reference in ((4, 4), (4, 13), (6, 6)):
        plain = distances(TWO_ROOMS, cell_successor_representation(TWO_ROOMS, False), reference)
        hugging = distances(TWO_ROOMS, cell_successor_representation(TWO_ROOMS, True), reference)
        assert hugging.max() < 0.9 * plain.max() and hugging.mean() < 0.9 * plain.mean()
    summary = figure(tmp_path / "figure1.png")
    assert (tmp_path / "figure1.png").stat().st_size > 10_000
    assert set(summary["rows"]) == {"uniform random", "uniform random + wall-hugging option"}

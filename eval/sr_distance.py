"""The paper's Figure 1: the successor representation as a distance, computed exactly.

On the two-room grid (two 8x8 rooms and one door, `suite.make("fourrooms_grid", layout="tworooms")`), the
SR of a policy is Psi = (I - gamma P)^-1 over the chain the policy induces, and the figure shows the
distance ||Psi(s) - Psi(s_ref)|| from a reference cell to every cell, for two policies:

- uniform random over the four primitive actions;
- uniform random over the primitives plus a wall-hugging option (the caption: it "initiates next to any
  wall, and follows it counterclockwise until there are no walls adjacent"). The option is a Markov
  chain of its own, so the chain runs over (cell, option running?) and every step is one primitive step;
  the SR of a cell sums the occupancy of both modes.

Counterclockwise (row 0 at the top) keeps the wall on the agent's right: a wall to the west sends it
south, to the south east, to the east north, to the north west. In both rooms the loop along the walls
passes the cell beside the door, the only border cell with no wall next to it, so the option always ends
there (checked by `wall_hugging_moves`).

    python -m eval.sr_distance --out docs/img/results/figure1_sr_distance.png
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from suite.layout import MOVES, Layout, get_layout

GAMMA = 0.95  # the paper does not give Figure 1's discount; 0.95 is its Arm2D SR discount
REFERENCE_CELLS = ((4, 4), (4, 8), (4, 13))  # the paper's reference cell is unnamed: one per kind of place
# the move that keeps a wall on the right, for a wall on each side: north -> west, east -> north, ...
_HUG_MOVE_FOR_WALL = {0: 3, 1: 0, 2: 1, 3: 2}  # wall side (as an action index) -> action


def wall_sides(layout: Layout, cell) -> list[int]:
    """The directions (action indices) in which `cell` touches a wall."""
    return [a for a, (dr, dc) in enumerate(MOVES) if layout.walls[cell[0] + dr, cell[1] + dc]]


def wall_hugging_moves(layout: Layout) -> dict:
    """The option's move at every cell next to a wall, after checking it ends from every such cell."""
    moves = {}
    for cell in layout.free_cells:
        for side in wall_sides(layout, cell):
            action = _HUG_MOVE_FOR_WALL[side]
            if layout.step(cell, action) != cell:  # the first hugging move that is not into a wall
                moves[cell] = action
                break
    for start in moves:
        cell, seen = start, set()
        while cell in moves:
            if cell in seen:
                raise ValueError(f"the wall-hugging option loops forever from {start} in layout {layout.name!r}")
            seen.add(cell)
            cell = layout.step(cell, moves[cell])
    return moves


def transition_matrix(layout: Layout, with_option: bool) -> tuple[np.ndarray, list]:
    """P over (cell, mode) states, mode 0 = choosing uniformly, 1 = the option running; and the states."""
    cells = list(layout.free_cells)
    moves = wall_hugging_moves(layout) if with_option else {}
    states = [(cell, 0) for cell in cells] + [(cell, 1) for cell in moves]
    index = {state: i for i, state in enumerate(states)}

    def after_option_step(cell):
        nxt = layout.step(cell, moves[cell])
        return index[(nxt, 1 if nxt in moves else 0)]  # the option ends on a cell with no wall beside it

    P = np.zeros((len(states), len(states)))
    for (cell, mode), i in index.items():
        if mode == 1:
            P[i, after_option_step(cell)] = 1.0
            continue
        choices = len(MOVES) + (cell in moves)
        for action in range(len(MOVES)):
            P[i, index[(layout.step(cell, action), 0)]] += 1.0 / choices
        if cell in moves:
            P[i, after_option_step(cell)] += 1.0 / choices
    return P, states


def cell_successor_representation(layout: Layout, with_option: bool, gamma: float = GAMMA) -> np.ndarray:
    """Psi[u, v] = E[sum_t gamma^t 1(cell_t = v) | cell_0 = u, choosing], for free cells in layout order."""
    P, states = transition_matrix(layout, with_option)
    psi = np.linalg.solve(np.eye(len(P)) - gamma * P, np.eye(len(P)))
    n_cells = len(layout.free_cells)
    cell_of_state = np.array([layout.cell_index[cell] for cell, _mode in states])
    by_cell = np.zeros((len(P), n_cells))
    np.add.at(by_cell.T, cell_of_state, psi.T)  # sum the two modes' occupancy of each cell
    return by_cell[:n_cells]  # rows: start in mode 0 (choosing), i.e. the first n_cells states


def distances(layout: Layout, psi: np.ndarray, reference) -> np.ndarray:
    """||Psi(s) - Psi(reference)|| for every free cell s."""
    return np.linalg.norm(psi - psi[layout.cell_index[tuple(reference)]], axis=1)


def room_contrast(layout: Layout, distance: np.ndarray, reference) -> float:
    """Mean distance to the cells of the other room over the mean distance to the reference's own room."""
    rooms = np.array([layout.room_of(c) for c in layout.free_cells])
    own = layout.room_of(tuple(reference))
    same = (rooms == own) & (distance > 0)
    return float(distance[(rooms >= 0) & (rooms != own)].mean() / distance[same].mean())


def figure(out: Path, gamma: float = GAMMA, references=REFERENCE_CELLS) -> dict:
    from agents.common.plots import headless_pyplot

    plt = headless_pyplot()
    layout = get_layout("tworooms")
    rows = {"uniform random": False, "uniform random + wall-hugging option": True}
    fig, axes = plt.subplots(len(rows), len(references), figsize=(3.3 * len(references), 4.2), squeeze=False)
    summary = {"gamma": gamma, "layout": "tworooms", "rows": {}}
    psis = {name: cell_successor_representation(layout, with_option, gamma) for name, with_option in rows.items()}
    vmax = max(distances(layout, psi, ref).max() for psi in psis.values() for ref in references)
    for r, (name, psi) in enumerate(psis.items()):
        summary["rows"][name] = []
        for c, reference in enumerate(references):
            d = distances(layout, psi, reference)
            image = np.full(layout.shape, np.nan)
            for cell, value in zip(layout.free_cells, d):
                image[cell] = value
            ax = axes[r, c]
            shown = ax.imshow(np.ma.masked_invalid(image), cmap="viridis", vmin=0, vmax=vmax)  # one scale
            ax.add_patch(plt.Rectangle((reference[1] - 0.5, reference[0] - 0.5), 1, 1, color="tab:blue"))
            ax.set_facecolor("black")
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_title(f"{name}\nreference {reference}", fontsize=8)
            summary["rows"][name].append({
                "reference": list(reference), "max_distance": float(d.max()), "mean_distance": float(d.mean()),
                "other_room_over_own_room": room_contrast(layout, d, reference),
            })
    fig.colorbar(shown, ax=axes, fraction=0.02, label="distance")  # one scale for every panel
    fig.suptitle(f"||psi(s) - psi(s_ref)||, exact SR, gamma {gamma} (reference in blue, walls black)", fontsize=9)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return summary


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m eval.sr_distance", description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="runs/figure1_sr_distance.png", help="the PNG to write")
    parser.add_argument("--gamma", type=float, default=GAMMA)
    args = parser.parse_args(argv)
    if not 0 < args.gamma < 1:
        parser.error(f"--gamma must be in (0, 1), got {args.gamma}")
    summary = figure(Path(args.out), args.gamma)
    Path(args.out).with_suffix(".json").write_text(json.dumps(summary, indent=2))
    print(json.dumps(summary, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

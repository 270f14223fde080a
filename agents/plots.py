"""Pictures of an abstraction: cells (or an arm's joint-angle slice) coloured by abstract state, and the graph."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")  # headless: files only
import matplotlib.pyplot as plt  # noqa: E402
import networkx as nx  # noqa: E402
import numpy as np  # noqa: E402

from agents.graph import AbstractGraph  # noqa: E402

def _cmap(n_states: int):
    """The first N colours of tab10 (tab20 beyond 10 states): resampling would pick look-alike shades."""
    from matplotlib.colors import ListedColormap

    palette = plt.get_cmap("tab10" if n_states <= 10 else "tab20").colors
    return ListedColormap(palette[: max(n_states, 2)])


def plot_cells(labels_by_cell: dict, shape: tuple[int, int], n_states: int, title: str, path) -> None:
    """Every free cell coloured by its abstract state; walls black."""
    image = np.full(shape, np.nan)
    for (row, col), label in labels_by_cell.items():
        image[row, col] = label
    fig, ax = plt.subplots(figsize=(4, 4 * shape[0] / shape[1]))
    cmap = _cmap(n_states).with_extremes(bad="black")
    ax.imshow(np.ma.masked_invalid(image), cmap=cmap, vmin=-0.5, vmax=n_states - 0.5)
    for (row, col), label in labels_by_cell.items():
        ax.text(col, row, str(label), ha="center", va="center", fontsize=6, color="white")
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_slice(labels: np.ndarray, angles: np.ndarray, n_states: int, title: str, path) -> None:
    """An arm's abstraction over joint 1 (x axis) and joint 2 (y axis), other joints at 0, ball at its start."""
    fig, ax = plt.subplots(figsize=(4.4, 4))
    extent = [angles[0], angles[-1], angles[0], angles[-1]]
    im = ax.imshow(labels.T, origin="lower", extent=extent, cmap=_cmap(n_states),
                   vmin=-0.5, vmax=n_states - 0.5, interpolation="nearest")
    ax.set_xlabel("joint 1 (degrees)")
    ax.set_ylabel("joint 2 (degrees)")
    ax.set_title(title, fontsize=9)
    fig.colorbar(im, ax=ax, ticks=range(n_states), label="abstract state")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_graph(graph: AbstractGraph, title: str, path) -> None:
    """The abstract graph; edge labels are transition counts in the data."""
    g = nx.DiGraph([(s, t, d) for s, t, d in graph.graph.edges(data=True) if s != t])
    g.add_nodes_from(range(graph.n_states))
    fig, ax = plt.subplots(figsize=(4, 4))
    layout = nx.circular_layout(g)
    colours = [_cmap(graph.n_states)(n) for n in g.nodes]
    nx.draw_networkx(g, layout, ax=ax, node_color=colours, edgecolors="black", arrows=True,
                     connectionstyle="arc3,rad=0.15", font_size=9)
    nx.draw_networkx_edge_labels(g, layout, ax=ax, font_size=6, connectionstyle="arc3,rad=0.15",
                                 edge_labels={(s, t): d["count"] for s, t, d in g.edges(data=True)})
    ax.set_title(title, fontsize=9)
    ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)

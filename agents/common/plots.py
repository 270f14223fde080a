"""Pictures of an abstraction: cells (or an arm's joint-angle slice) coloured by abstract state, and the graph."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")  # headless: files only
import matplotlib.pyplot as plt  # noqa: E402
import networkx as nx  # noqa: E402
import numpy as np  # noqa: E402

from agents.dsaa.graph import AbstractGraph  # noqa: E402


def headless_pyplot():
    """matplotlib.pyplot on the Agg backend (files only, no display), for every module that draws."""
    return plt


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


def plot_poses(env, obs: np.ndarray, labels: np.ndarray, next_labels: np.ndarray, n_states: int, title: str, path,
               per_state: int = 5) -> None:
    """One panel per abstract state: arm poses from the data in that state (thin), and the poses where the
    data crossed from it into each neighbour (thick, in the neighbour's colour): the paper's Figure 7.

    `obs` are proprio observations (joint angles, then the ball); `labels` / `next_labels` the abstract
    states of a dataset's observations and next observations. Picks are evenly spaced through the data.
    """
    cmap = _cmap(n_states)
    n_joints = env.n_joints
    cols = min(n_states, 4)
    rows = -(-n_states // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(2.6 * cols, 2.6 * rows), squeeze=False)
    for s in range(n_states):
        ax = axes[s // cols, s % cols]
        inside = np.flatnonzero(labels == s)
        picks = np.linspace(0, len(inside) - 1, min(per_state, len(inside))).astype(int) if len(inside) else []
        for i in inside[picks]:
            _draw_arm(ax, env.arm_points(obs[i, :n_joints]), obs[i, n_joints:], cmap(s), width=1.0, alpha=0.5)
        for t in range(n_states):
            crossings = np.flatnonzero((labels == s) & (next_labels == t)) if t != s else []
            if len(crossings):
                i = crossings[len(crossings) // 2]
                _draw_arm(ax, env.arm_points(obs[i, :n_joints]), obs[i, n_joints:], cmap(t), width=2.5, alpha=1.0)
        for height, style in ((11.0, "--"), (9.0, ":")):  # the easy and hard lines
            ax.axhline(height, color="grey", lw=0.8, ls=style)
        ax.set_xlim(-32, 32)
        ax.set_ylim(-32, 32)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"state {s}: {len(inside)} samples", fontsize=8, color=cmap(s))
    for k in range(n_states, rows * cols):
        axes[k // cols, k % cols].axis("off")
    fig.suptitle(title + "\nthin: poses in the state; thick: where the data crossed into a neighbour (its colour)",
                 fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _draw_arm(ax, points: np.ndarray, ball: np.ndarray, colour, width: float, alpha: float) -> None:
    ax.plot(points[:, 0], points[:, 1], "-o", color=colour, lw=width, ms=width, alpha=alpha)
    ax.add_patch(plt.Circle(tuple(ball), 2.0, fill=False, color=colour, lw=width * 0.6, alpha=alpha))

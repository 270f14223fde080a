"""Eigenoptions (Machado, Bellemare and Bowling 2017): options that climb the eigenvectors of the Laplacian.

Tabular (`fourrooms_grid`):
1. the state graph of the reward-free data: an undirected edge for every observed move s -> s' with
   s != s'. Wall bumps are not edges: the authors' code counted them as self-loops, which gave every
   cell degree 4 and made the first eigenvector constant (reference-facts.md);
2. the normalized Laplacian L = I - D^-1/2 A D^-1/2 (networkx), eigenvectors from the smallest
   eigenvalue up, skipping the trivial ones (eigenvalue 0: D^1/2 1 on each connected component) and any
   constant vector;
3. `n_eigenvectors` of them with both signs: eigenpurpose r(s, s') = e[s'] - e[s], option policy by
   value iteration with a terminate action (agents.baselines.tabular).

Continuous (`fourrooms`, arms): the Laplacian eigenfunctions are learned from the reward-free data
with the generalized graph-drawing objective (Wu et al. 2019; the ordered form of Wang et al. 2021),

    sum_k  E_(x, x')[ ||f_1:k(x) - f_1:k(x')||^2 ]
         + beta E_(x, y)[ (f_1:k(x) . f_1:k(y))^2 - ||f_1:k(x)||^2 - ||f_1:k(y)||^2 + k ],

(x, x') consecutive, x and y independent draws from the data) whose minimizer's coordinates are the
eigenfunctions in order; the first (constant) one is dropped. Options: `agents.baselines.learned_options`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import networkx as nx
import numpy as np
import torch

from agents.common.config_checks import check_ranges
from agents.common.networks import make_encoder, predict, seeded
from agents.baselines.option_methods import OptionAgentConfig, PotentialOptionsMethod

TRIVIAL_EIGENVALUE = 1e-8


@dataclass(frozen=True)
class LaplacianConfig:
    beta: float = 5.0  # weight of the orthonormality term (this project)
    n_updates: int = 3000  # this project: the loss flattens within ~2k updates on FourRooms (measured)
    batch_size: int = 512
    lr: float = 1e-3
    hidden: tuple[int, ...] = (256, 256)

    def __post_init__(self):
        check_ranges(self, non_negative=("beta",), non_negative_count=("n_updates",), count=("batch_size",),
                     positive=("lr",), layers=("hidden",))


@dataclass(frozen=True)
class EigenoptionsConfig:
    n_eigenvectors: int = 4  # 4 eigenvectors, both signs: 8 options (the paper's Figure 9)
    agent: OptionAgentConfig = field(default_factory=OptionAgentConfig)
    laplacian: LaplacianConfig = field(default_factory=LaplacianConfig)

    def __post_init__(self):
        check_ranges(self, count=("n_eigenvectors",))


def state_graph(states, next_states, n_states: int) -> nx.Graph:
    """Undirected graph of the observed moves; a transition to the same state (a wall bump) is no edge."""
    graph = nx.Graph()
    graph.add_nodes_from(range(n_states))
    moves = np.unique(np.sort(np.stack([states, next_states], axis=1), axis=1), axis=0)
    graph.add_edges_from((int(a), int(b)) for a, b in moves if a != b)
    return graph


def laplacian_eigenvectors(graph: nx.Graph, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The `n` non-trivial eigenvectors of the normalized Laplacian with the smallest eigenvalues.

    Returns (eigenvalues [n], eigenvectors [n, S]); trivial ones (eigenvalue ~0) and constant vectors
    are skipped.
    """
    laplacian = nx.normalized_laplacian_matrix(graph, nodelist=sorted(graph.nodes)).toarray()
    values, vectors = np.linalg.eigh(laplacian)
    keep = [i for i in range(len(values))
            if values[i] > TRIVIAL_EIGENVALUE and np.ptp(vectors[:, i]) > TRIVIAL_EIGENVALUE][:n]
    if len(keep) < n:
        raise ValueError(f"the state graph has only {len(keep)} non-trivial eigenvectors, {n} were asked for")
    return values[keep], vectors[:, keep].T


def with_both_signs(vectors: np.ndarray) -> np.ndarray:
    """[e1, -e1, e2, -e2, ...]: every eigenvector gives an option and its opposite."""
    return np.stack([sign * v for v in vectors for sign in (1.0, -1.0)])


def graph_drawing_loss(f_x: torch.Tensor, f_next: torch.Tensor, f_u: torch.Tensor, f_v: torch.Tensor,
                       beta: float) -> torch.Tensor:
    """The ordered graph-drawing objective (module docstring), summed over the prefixes k = 1..d."""
    attract = torch.cumsum((f_x - f_next) ** 2, dim=1)  # [B, d]: ||f_1:k(x) - f_1:k(x')||^2 for each k
    dot = torch.cumsum(f_u * f_v, dim=1)
    norm_u, norm_v = torch.cumsum(f_u**2, dim=1), torch.cumsum(f_v**2, dim=1)
    k = torch.arange(1, f_x.shape[1] + 1, dtype=f_x.dtype)
    repel = dot**2 - norm_u - norm_v + k
    return attract.sum(1).mean() + beta * repel.sum(1).mean()


def learn_laplacian(dataset, obs_space, dimension: int, config: LaplacianConfig, seed: int):
    """Trains f: obs -> R^dimension on the graph-drawing objective; returns f (a torch module, eval mode)."""
    rng = np.random.default_rng(seed)
    with seeded(seed):
        net = make_encoder(obs_space, config.hidden, dimension)
    optimizer = torch.optim.Adam(net.parameters(), lr=config.lr)
    obs, next_obs = torch.as_tensor(dataset.obs), torch.as_tensor(dataset.next_obs)
    for _ in range(config.n_updates):
        pair = torch.as_tensor(rng.integers(len(dataset), size=config.batch_size))
        u, v = (torch.as_tensor(rng.integers(len(dataset), size=config.batch_size)) for _ in range(2))
        loss = graph_drawing_loss(net(obs[pair]), net(next_obs[pair]), net(obs[u]), net(obs[v]), config.beta)
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        optimizer.step()
    return net.eval()


class Eigenoptions(PotentialOptionsMethod):
    name = "eigenoptions"

    def __init__(self, obs_space, n_actions: int, seed: int, config: EigenoptionsConfig | None = None):
        self.method_config = config or EigenoptionsConfig()
        super().__init__(obs_space, n_actions, seed, self.method_config.agent)
        self.eigenvalues: np.ndarray | None = None

    def tabular_potentials(self, dataset, index, states, next_states) -> np.ndarray:
        graph = state_graph(states, next_states, len(index))
        self.eigenvalues, vectors = laplacian_eigenvectors(graph, self.method_config.n_eigenvectors)
        return with_both_signs(vectors)

    def learned_potentials(self, dataset):
        n = self.method_config.n_eigenvectors
        net = learn_laplacian(dataset, self.obs_space, n + 1, self.method_config.laplacian, seed=self.seed)

        def potential(observations) -> np.ndarray:
            f = predict(net, observations)[:, 1:]  # drop the constant first one
            return np.concatenate([np.stack([f[:, i], -f[:, i]], axis=1) for i in range(n)], axis=1)

        return potential

"""The abstract graph: abstract states as nodes, observed abstract transitions as edges.

Built from a dataset's abstract transitions (phi(x), phi(x')) with their counts. A rarely seen edge is
pruned: an edge s -> s' (s != s') is kept only if it was seen at least `min_count` times and makes up at
least `min_fraction` of the transitions that leave s (defaults 3 and 1%: a crossing that a random walk
makes once in a hundred exits is noise in phi, not a passage). Self-loops are kept (they stand for
exploring inside an abstract state). With `min_count` 1 and `min_fraction` 0 every transition seen is an
edge, and `add` makes one seen while acting an edge (the authors' graph: `WalkConfig.graph_edges`).
Option executions record their outcome on their edge ("reached" the target, ended in an "other" abstract
state, or "timeout" in the source); planning minimises -log of the edge success rates (a Beta(1, 1) prior,
so untried edges cost log 2 each).
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np

MIN_COUNT = 3
MIN_FRACTION = 0.01
OUTCOMES = ("reached", "other", "timeout")


class AbstractGraph:
    def __init__(self, n_states: int):
        self.n_states = n_states
        self.graph = nx.DiGraph()
        self.graph.add_nodes_from(range(n_states))
        self.counts = np.zeros((n_states, n_states), dtype=np.int64)  # abstract transitions in the data

    @classmethod
    def from_transitions(
        cls, states: np.ndarray, next_states: np.ndarray, n_states: int,
        min_count: int = MIN_COUNT, min_fraction: float = MIN_FRACTION,
    ) -> "AbstractGraph":
        graph = cls(n_states)
        counts = np.zeros((n_states, n_states), dtype=np.int64)
        np.add.at(counts, (np.asarray(states), np.asarray(next_states)), 1)
        leaving = counts.sum(axis=1) - np.diag(counts)
        for s in range(n_states):
            for t in range(n_states):
                kept = counts[s, t] > 0 if t == s else counts[s, t] >= max(min_count, min_fraction * leaving[s])
                if kept:
                    graph.graph.add_edge(s, t, count=int(counts[s, t]), **{outcome: 0 for outcome in OUTCOMES})
        graph.counts = counts
        return graph

    def add(self, s: int, t: int) -> None:
        """Makes s -> t an edge (a transition seen while acting), its outcomes untried; an edge stays as it is."""
        for state in (s, t):
            if not 0 <= state < self.n_states:
                raise ValueError(f"abstract state {state} out of range: the graph has states 0-{self.n_states - 1}")
        if not self.graph.has_edge(s, t):
            self.graph.add_edge(s, t, count=0, **{outcome: 0 for outcome in OUTCOMES})

    def edges(self, self_loops: bool = False) -> list[tuple[int, int]]:
        return [(s, t) for s, t in self.graph.edges if self_loops or s != t]

    def neighbours(self, s: int) -> list[int]:
        """Abstract states one option away from s (not s itself)."""
        return [t for t in self.graph.successors(s) if t != s]

    def success_rate(self, s: int, t: int) -> float:
        edge = self.graph.edges[s, t]
        return (edge["reached"] + 1) / (sum(edge[o] for o in OUTCOMES) + 2)

    def record(self, s: int, t: int, outcome: str) -> None:
        """The outcome of an execution of option (s -> t): "reached", "other" or "timeout"."""
        if outcome not in OUTCOMES:
            raise ValueError(f"unknown outcome {outcome!r}; valid outcomes: {', '.join(OUTCOMES)}")
        if not self.graph.has_edge(s, t):
            raise ValueError(f"no edge {s} -> {t} in the abstract graph; edges: {self.edges()}")
        self.graph.edges[s, t][outcome] += 1

    def to_json(self) -> dict:
        return {"n_states": self.n_states, "counts": self.counts.tolist(),
                "edges": [[s, t, d] for s, t, d in self.graph.edges(data=True)]}

    @classmethod
    def from_json(cls, data: dict) -> "AbstractGraph":
        graph = cls(int(data["n_states"]))
        graph.counts = np.array(data["counts"], dtype=np.int64)
        for s, t, attributes in data["edges"]:
            graph.graph.add_edge(int(s), int(t), **attributes)
        return graph

    def plan(self, source: int, target: int) -> list[int] | None:
        """The most probable path of abstract states from source to target, or None if there is none."""
        if source == target:
            return [source]
        try:
            # most probable = least total -log(success rate); a self-loop is no step of a path
            return nx.shortest_path(self.graph, source, target,
                                    weight=lambda s, t, _: -math.log(self.success_rate(s, t)) if s != t else None)
        except nx.NetworkXNoPath:
            return None
